"""Presets, the study calibration, and the study's directional checks."""

import dataclasses

import numpy as np
import pytest

from optim import TAGUCHI_RUN1, Design, InfeasibleDesignError, find_peaks, get_preset, value_at
from optim.errors import InvalidInputError
from optim.physics.calibrate import STUDY_BOUNDS, STUDY_TARGETS, calibrate_to_study
from optim.physics.presets import STUDY_CALIBRATED_FIT


def test_literature_preset_uses_run1_components(literature):
    p = literature.parameters
    assert p.m2 == 36.0 and p.k2 == 49_340.0 and p.c5 == 250.0
    k1, c1 = TAGUCHI_RUN1.isolator(literature).seat_stiffness_damping(120.0)
    assert (p.k1, p.c1) == (k1, c1)
    assert p.k2c == TAGUCHI_RUN1.cushion(literature).properties().stiffness


def test_study_calibrated_meets_the_study_peaks(calibrated):
    """Study Fig. 3: head/road peaks 1.39 Hz and 3.98 Hz, levels differ by 2.65 dB."""
    peaks = find_peaks(calibrated.parameters, "head", band_hz=(0.5, 20.0))
    assert len(peaks) == 2
    p1, p2 = peaks
    assert p1.frequency_hz == pytest.approx(1.39, abs=0.02)
    assert p2.frequency_hz == pytest.approx(3.98, abs=0.02)
    assert p2.level_db - p1.level_db == pytest.approx(-14.1768 - -16.8276, abs=0.1)


def test_calibrated_values_within_bounds(calibrated):
    for name, (lo, hi) in STUDY_BOUNDS.items():
        assert lo <= STUDY_CALIBRATED_FIT[name] <= hi
    assert calibrated.isolator.horizontal_damping == STUDY_CALIBRATED_FIT["horizontal_damping"]
    assert calibrated.parameters.k6 == STUDY_CALIBRATED_FIT["k6"]


def test_regeneration_reproduces_committed_fit(literature):
    res = calibrate_to_study(literature)
    assert res.success, res.message
    assert np.all(np.abs(res.residuals[:3]) < 1e-5)
    # The fit's Jacobian is by finite differences (diff_step 1e-7), so its
    # flattest direction (the isolator damper c_h) is determined to about
    # 1e-5 relative: reordering the arithmetic of c1 moved it by 3e-6.
    for k, v in STUDY_CALIBRATED_FIT.items():
        assert res.values[k] == pytest.approx(v, rel=1e-4), k
    assert set(res.bounds) == set(STUDY_BOUNDS)
    assert STUDY_TARGETS["level_difference_db"] == pytest.approx(2.6508)


def test_unknown_preset():
    with pytest.raises(InvalidInputError, match="preset: expected one of"):
        get_preset("truck")


def test_design_that_cannot_carry_the_driver(calibrated):
    with pytest.raises(InfeasibleDesignError, match="snaps through"):
        TAGUCHI_RUN1.replace(spring_stiffness=20_000.0).parameters(calibrated)


def test_design_validation():
    with pytest.raises(InvalidInputError) as info:
        dataclasses.replace(TAGUCHI_RUN1, theta_deg=0.0)
    assert info.value.field == "theta_deg"
    with pytest.raises(InvalidInputError):
        Design(**(TAGUCHI_RUN1.as_dict() | {"wall_thickness": -1.0}))


def _at4(design, preset):
    return value_at(design.parameters(preset), 4.0).magnitude


# Directional checks of study-model.md sec. 5 (study: lowering k, l_d or theta
# lowers the 4 Hz peak; thickening t lowers it). The calibrated 4 Hz target
# sits on the 3.98 Hz resonance, so the value is locally maximal and the sign
# of a small step depends on its size: these checks use a 10 % reduction (5 %
# for theta, since 90 deg snaps through) and docs/fidelity.md tabulates the rest.
@pytest.mark.parametrize(
    "name,factor",
    [
        ("spring_stiffness", 0.9),
        ("bar_length", 0.9),
        ("theta_deg", 0.95),
    ],
)
def test_lowering_isolator_parameters_lowers_4hz(calibrated, name, factor):
    base = _at4(TAGUCHI_RUN1, calibrated)
    lowered = TAGUCHI_RUN1.replace(**{name: getattr(TAGUCHI_RUN1, name) * factor})
    assert _at4(lowered, calibrated) < base


def test_thickening_cushion_walls_lowers_4hz(calibrated):
    base = _at4(TAGUCHI_RUN1, calibrated)
    thick = TAGUCHI_RUN1.replace(wall_thickness=TAGUCHI_RUN1.wall_thickness * 1.1)
    assert _at4(thick, calibrated) < base


def test_small_wall_thickness_step_goes_the_other_way(calibrated):
    # Documented in docs/fidelity.md: the 4 Hz value is locally maximal, so a 5 %
    # thinner wall (softer cushion, human mode moves towards 4 Hz) raises it.
    base = _at4(TAGUCHI_RUN1, calibrated)
    thin = TAGUCHI_RUN1.replace(wall_thickness=0.0019)
    assert _at4(thin, calibrated) > base


def test_raising_isolator_parameters_also_lowers_4hz(calibrated):
    # The study's positive Taguchi effects (level 2 above level 1 raises the
    # response) are not reproduced: above run 1 the resonance moves off 4 Hz.
    base = _at4(TAGUCHI_RUN1, calibrated)
    for name in ("spring_stiffness", "bar_length", "theta_deg"):
        up = TAGUCHI_RUN1.replace(**{name: getattr(TAGUCHI_RUN1, name) * 1.1})
        assert _at4(up, calibrated) < base, name


def test_offset_against_study_levels(calibrated):
    """docs/fidelity.md: the displacement ratio sits ~21.9 dB above the study's dB."""
    p1, p2 = find_peaks(calibrated.parameters, "head", band_hz=(0.5, 20.0))
    np.testing.assert_allclose([p1.level_db + 16.8276, p2.level_db + 14.1768], 21.92, atol=0.01)

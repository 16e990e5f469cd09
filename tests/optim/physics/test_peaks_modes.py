import numpy as np
import pytest

from optim import band_peak, find_peaks, frequency_response, modes, value_at
from optim.errors import InvalidInputError
from optim.physics.response import frequency_grid


def test_peaks_refined_to_better_than_a_millihertz(run1_params):
    peaks = find_peaks(run1_params, "head", band_hz=(0.5, 20.0), points=300)
    for pk in peaks:
        f = np.linspace(pk.frequency_hz - 0.05, pk.frequency_hz + 0.05, 200001)
        m = frequency_response(run1_params, f).magnitude("head")
        assert abs(f[np.argmax(m)] - pk.frequency_hz) < 1e-3
        assert pk.magnitude == pytest.approx(m.max(), rel=1e-9)
        assert pk.level_db == pytest.approx(20 * np.log10(pk.magnitude))


def test_band_peak_is_the_largest_value_in_band(run1_params):
    bp = band_peak(run1_params, band_hz=(0.5, 20.0))
    f = np.geomspace(0.5, 20.0, 20001)
    assert bp.magnitude >= frequency_response(run1_params, f).magnitude("head").max() - 1e-12
    # a band excluding every interior peak returns its edge
    edge = band_peak(run1_params, band_hz=(12.0, 20.0))
    assert edge.frequency_hz in (12.0, 20.0)


def test_value_at_four_hz(run1_params):
    v = value_at(run1_params, 4.0)
    assert v.magnitude == pytest.approx(
        frequency_response(run1_params, [4.0]).magnitude("head")[0], rel=1e-14
    )


def test_modes_of_a_lightly_damped_system_match_response_peaks(literature):
    # With damping scaled down 100x the head peaks sit at the damped modes.
    light = literature.parameters
    light = light.replace(
        **{c: getattr(light, c) * 0.01 for c in ("c1", "c2", "c2c", "c3", "c4", "c5", "c6")}
    )
    m = modes(light)
    assert m.natural_frequencies_hz.size == 7
    assert np.all(np.diff(m.natural_frequencies_hz) >= 0)
    assert np.all((m.damping_ratios > 0) & (m.damping_ratios < 0.05))
    peaks = [p.frequency_hz for p in find_peaks(light, "vehicle_body", band_hz=(0.3, 60))]
    for fp in peaks:
        assert np.min(np.abs(m.damped_frequencies_hz - fp)) < 0.02 * fp
    np.testing.assert_allclose(np.abs(m.shapes).max(axis=0), 1.0)
    assert m.real_poles.size == 1 and m.real_poles[0] < 0  # the interface node


def test_mode_shape_is_an_eigenvector(run1_params):
    from optim.physics.model import state_space

    A = state_space(run1_params).A
    lam, vec = np.linalg.eig(A)
    m = modes(run1_params)
    i = np.argmin(
        np.abs(
            lam
            - (
                -m.damping_ratios[0] * 2 * np.pi * m.natural_frequencies_hz[0]
                + 2j * np.pi * m.damped_frequencies_hz[0]
            )
        )
    )
    v = vec[:7, i] / vec[:7, i][np.argmax(np.abs(vec[:7, i]))]
    np.testing.assert_allclose(m.shapes[:, 0], v, atol=1e-9)


@pytest.mark.parametrize(
    "args,field",
    [
        ((1.0, 10.0, 0), "points"),
        ((1.0, 10.0, 10**7), "points"),
        ((10.0, 1.0, 10), "stop_hz"),
        ((0.0, 1.0, 10), "start_hz"),
        ((float("nan"), 1.0, 10), "start_hz"),
    ],
)
def test_frequency_grid_rejects_bad_grids(args, field):
    with pytest.raises(InvalidInputError) as info:
        frequency_grid(*args)
    assert info.value.field == field

"""Isolator and cushion mechanics."""

import math

import numpy as np
import pytest

from optim import (
    TAGUCHI_RUN1,
    DoubleDiamondIsolator,
    HoneycombCushion,
    InfeasibleDesignError,
    InvalidInputError,
)
from optim.physics.isolator import STANDARD_GRAVITY

ISO = DoubleDiamondIsolator(bar_length=0.02, spring_stiffness=50_000.0, theta_deg=100.0)


def test_isolator_reference_check():
    """study-model.md sec. 4 reconstruction: F_max ~258 N, x ~4.47 mm, k1 ~73 kN/m."""
    eq = ISO.equilibrium(20 * STANDARD_GRAVITY)
    assert eq.stable
    assert eq.force_max == pytest.approx(258.0, rel=2e-3)
    assert eq.compression == pytest.approx(4.47e-3, rel=5e-3)
    k1, _ = ISO.seat_stiffness_damping(120.0)
    assert k1 == pytest.approx(73_000.0, rel=0.02)


def test_isolator_force_is_consistent_with_stiffness():
    # K = dF/dx by central differences at the equilibrium.
    eq = ISO.equilibrium(150.0)
    h = 1e-7
    dF = (ISO.force(eq.compression + h) - ISO.force(eq.compression - h)) / (2 * h)
    assert 2 * eq.stiffness == pytest.approx(dF, rel=1e-6)
    assert ISO.force(eq.compression) == pytest.approx(150.0, rel=1e-10)


def test_isolator_initial_stiffness_closed_form():
    # K(0) = k tan^2(alpha0) for one rhombus.
    h = 1e-9
    k0 = ISO.force(h) / h
    assert k0 == pytest.approx(50_000.0 * math.tan(math.radians(50.0)) ** 2, rel=1e-5)


def test_isolator_qzs_point_has_zero_stiffness_and_max_force():
    eq = ISO.equilibrium(1.0)
    x = eq.compression_qzs
    assert ISO.force(x) == pytest.approx(eq.force_max, rel=1e-12)
    assert ISO.force(x * 0.99) < eq.force_max and ISO.force(min(x * 1.01, 0.0306)) < eq.force_max


def test_isolator_snap_through_is_explicit():
    eq = ISO.equilibrium(300.0)
    assert eq.status == "snap-through" and not eq.stable and math.isnan(eq.stiffness)
    with pytest.raises(InfeasibleDesignError, match="snaps through"):
        ISO.seat_stiffness_damping(200.0)


def test_isolator_stiffness_falls_towards_qzs():
    loads = np.linspace(20.0, 250.0, 12)
    k = [ISO.equilibrium(w).stiffness for w in loads]
    assert np.all(np.diff(k) < 0)


@pytest.mark.parametrize(
    "kw,field",
    [
        (dict(bar_length=-0.02), "bar_length"),
        (dict(theta_deg=180.0), "theta_deg"),
        (dict(spring_stiffness=float("nan")), "spring_stiffness"),
    ],
)
def test_isolator_validation(kw, field):
    args = dict(bar_length=0.02, spring_stiffness=5e4, theta_deg=100.0) | kw
    with pytest.raises(InvalidInputError) as info:
        DoubleDiamondIsolator(**args)
    assert info.value.field == field


def _cell(**kw):
    d = TAGUCHI_RUN1
    args = (
        dict(
            beam_length=d.beam_length,
            vertical_length=d.vertical_length,
            horizontal_length=d.horizontal_length,
            wall_thickness=d.wall_thickness,
        )
        | kw
    )
    return HoneycombCushion(**args)


def test_cushion_reduces_to_gibson_ashby_without_connectors():
    """Gibson & Ashby (1997) eq. 4.7: E2/Es = (t/l)^3 (h/l + sin th) / cos^3 th."""
    c = _cell(horizontal_length=0.0, vertical_length=0.003, reentrant_angle_deg=-10.0)
    th = math.radians(-10.0)
    t_l, h_l = c.wall_thickness / c.beam_length, c.vertical_length / c.beam_length
    props = c.properties()
    assert props.modulus / c.solid_modulus == pytest.approx(
        t_l**3 * (h_l + math.sin(th)) / math.cos(th) ** 3, rel=1e-12
    )
    assert props.poisson_ratio == pytest.approx(
        (h_l + math.sin(th)) * math.sin(th) / math.cos(th) ** 2, rel=1e-12
    )


def test_cushion_is_auxetic_when_reentrant_and_stiffness_scales():
    p = _cell().properties()
    assert p.poisson_ratio < 0
    assert _cell(reentrant_angle_deg=10.0).properties().poisson_ratio > 0
    assert p.stiffness == pytest.approx(p.modulus * 0.04 / 0.05)
    assert p.damping == pytest.approx(0.1 * p.stiffness / (2 * math.pi * 4.0))
    # thicker walls are stiffer, as (t/l)^3
    assert _cell(wall_thickness=0.004).properties().stiffness == pytest.approx(8 * p.stiffness)


def test_cushion_intersecting_walls_raise():
    with pytest.raises(InfeasibleDesignError, match="intersect"):
        _cell(vertical_length=0.0005, reentrant_angle_deg=-20.0)


def test_study_design_space_is_free_of_intersections():
    for l in (0.004, 0.0117):
        for d in (0.00254359, 0.00744):
            assert _cell(beam_length=l, vertical_length=d).wall_gap_ratio > 0

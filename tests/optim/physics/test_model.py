"""Properties of the 7-DOF assembly and frequency response."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optim import (
    InvalidInputError,
    SystemParameters,
    assemble,
    frequency_response,
    frequency_response_direct,
    get_preset,
)
from optim.physics.model import dof_index

BASE = get_preset("literature").parameters


def _scaled(scales: list[float], coupling: str) -> SystemParameters:
    names = SystemParameters.numeric_fields()
    vals = {n: getattr(BASE, n) * s for n, s in zip(names, scales, strict=True)}
    vals["c7"] = 50.0 * scales[-1]  # exercise the tyre-damper input term too
    return SystemParameters(**vals, coupling=coupling)


params_strategy = st.builds(
    _scaled,
    st.lists(st.floats(0.2, 5.0), min_size=23, max_size=23),
    st.sampled_from(["series", "parallel"]),
)


@settings(max_examples=40, deadline=None)
@given(params_strategy)
def test_matrices_symmetric_definite(p):
    m = assemble(p)
    for A in (m.M, m.C, m.K):
        np.testing.assert_array_equal(A, A.T)
    assert np.all(np.linalg.eigvalsh(m.K) > 0)
    assert np.all(np.linalg.eigvalsh(m.C) > -1e-9 * np.abs(m.C).max())
    # M is positive definite on the seven masses; the series interface is massless.
    assert np.all(np.diag(m.M)[:7] > 0)
    assert m.M.shape[0] == (8 if p.coupling == "series" else 7)
    if p.coupling == "series":
        assert m.M[7, 7] == 0.0


@settings(max_examples=40, deadline=None)
@given(params_strategy)
def test_static_limit_is_unity_and_paths_agree(p):
    f = np.array([0.0, 1e-6, 0.7, 4.0, 11.0, 60.0])
    fr = frequency_response(p, f)
    np.testing.assert_allclose(fr.road[0, :, 0], 1.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.abs(fr.road[0, :, 1]), 1.0, rtol=1e-9)
    ref = frequency_response_direct(p, f)
    np.testing.assert_allclose(fr.road, ref.road, rtol=1e-11, atol=1e-14)


def test_series_cushion_tends_to_tissue_alone():
    f = np.geomspace(0.5, 30, 60)
    tissue_only = BASE.replace(coupling="parallel", k2c=1e-6, c2c=0.0)
    stiff = BASE.replace(k2c=1e12, c2c=0.0)
    np.testing.assert_allclose(
        frequency_response(stiff, f).road, frequency_response(tissue_only, f).road, rtol=1e-6
    )


def test_parallel_adds_cushion_to_tissue():
    p = BASE.replace(coupling="parallel")
    m = assemble(p)
    assert m.K[0, 1] == -(p.k2 + p.k2c)
    assert m.C[0, 1] == -(p.c2 + p.c2c)


def test_batch_equals_one_at_a_time():
    rng = np.random.default_rng(3)
    batch = [_scaled(list(rng.uniform(0.5, 2, 23)), "series") for _ in range(6)]
    f = np.geomspace(0.2, 40, 80)
    fb = frequency_response(batch, f)
    assert fb.road.shape == (6, 7, 80)
    for i, p in enumerate(batch):
        np.testing.assert_array_equal(fb.road[i], frequency_response(p, f).road[0])
        np.testing.assert_allclose(fb.floor[i], frequency_response(p, f).floor[0])


def test_floor_reference_divides_by_vehicle_body():
    f = np.geomspace(0.5, 20, 30)
    fr = frequency_response(BASE, f)
    np.testing.assert_allclose(
        fr.complex("head", "floor") * fr.complex(6), fr.complex("head"), rtol=1e-12
    )
    np.testing.assert_allclose(fr.magnitude("vehicle_body", "floor"), 1.0)


def test_db_and_phase_are_consistent():
    fr = frequency_response(BASE, [2.0, 5.0])
    h = fr.complex("head")
    np.testing.assert_allclose(fr.db("head"), 20 * np.log10(np.abs(h)))
    np.testing.assert_allclose(np.radians(fr.phase_deg("head")), np.angle(h))


@pytest.mark.parametrize(
    "field,value,needle",
    [
        ("m1", 0.0, "m1: expected > 0, got 0.0"),
        ("k5", -3.0, "k5: expected > 0, got -3.0"),
        ("c2", -1.0, "c2: expected >= 0, got -1.0"),
        ("m3", float("nan"), "m3: expected a finite number, got nan"),
        ("k7", float("inf"), "k7: expected a finite number, got inf"),
        ("coupling", "serial", "coupling: expected 'series' or 'parallel'"),
    ],
)
def test_invalid_parameters_name_field_bound_and_value(field, value, needle):
    with pytest.raises(InvalidInputError, match=needle.replace("(", r"\(")) as info:
        dataclasses.replace(BASE, **{field: value})
    assert info.value.field == field


def test_dof_index_accepts_numbers_and_names():
    assert dof_index(5) == dof_index("head") == 4
    with pytest.raises(InvalidInputError, match="dof"):
        dof_index(8)
    with pytest.raises(InvalidInputError, match="dof"):
        dof_index("neck")


@pytest.mark.parametrize("field,value", [("m7", 1e-308), ("k3", 1e300), ("c4", 1e20)])
def test_values_outside_the_physical_ranges_are_refused(field, value):
    with pytest.raises(InvalidInputError, match=field):
        dataclasses.replace(BASE, **{field: value})

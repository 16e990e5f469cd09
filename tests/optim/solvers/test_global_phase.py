"""The NLP's global phase and the one definition of the physics."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from optim import get_preset
from optim.physics.design import DESIGN_VARIABLES, Design, component_parameters
from optim.physics.isolator import equilibrium_angles
from optim.physics.model import DOF_NAMES, SystemParameters
from optim.physics.tree import Cx, ratios
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective, objective_values
from optim.solvers.nlp import DEFAULT_SEPARATION, DesignNLP, solve_nlp

PRE = get_preset("study-calibrated")
# numpy functions that accept complex arguments, for the complex-step derivative
COMPLEX_NP = SimpleNamespace(
    sin=np.sin,
    cos=np.cos,
    tan=np.tan,
    acos=np.arccos,
    asin=np.arcsin,
    sqrt=np.sqrt,
    cbrt=lambda x: x ** (1 / 3),
)


def _numpy_mag2(pb, u, alpha, f_hz, dof="head"):
    """|Z_dof/Z0|^2 by the numpy path (component_parameters + tree recursion),
    complex-step capable: u and alpha may carry an imaginary perturbation."""
    x = pb.lower + np.asarray(u) * (pb.upper - pb.lower)
    xd = pb.fixed.as_dict() | dict(zip(pb.free, x, strict=True))
    P = {n: getattr(pb.preset.parameters, n) for n in SystemParameters.numeric_fields()}
    P.update(component_parameters(xd, alpha, pb.preset, COMPLEX_NP))
    z = ratios(P, 2 * math.pi * f_hz, pb.preset.parameters.coupling, Cx)
    return z[DOF_NAMES.index(dof)].abs2()


@pytest.mark.parametrize("preset", ["study-calibrated", "literature"])
def test_casadi_and_numpy_physics_agree_to_1e12(preset):
    pb = DesignProblem(preset=get_preset(preset))
    nlp = DesignNLP(pb)
    rng = np.random.default_rng(11)
    h = 1e-30
    for _ in range(5):
        u = rng.uniform(0.05, 0.95, 7)
        alpha = nlp.start_alpha(u)
        val, gu, ga = nlp.gradient(u, alpha)
        ref = float(np.real(_numpy_mag2(pb, u, alpha, 4.0)))
        assert val == pytest.approx(ref, rel=1e-12)
        # complex step: exact derivatives of the numpy path (no subtraction)
        for i in range(7):
            e = np.zeros(7, complex)
            e[i] = 1j * h
            d = float(np.imag(_numpy_mag2(pb, u + e, alpha, 4.0)) / h)
            assert gu[i] == pytest.approx(d, rel=1e-12, abs=1e-15 * abs(ref))
        d = float(np.imag(_numpy_mag2(pb, u, alpha + 1j * h, 4.0)) / h)
        assert ga == pytest.approx(d, rel=1e-12)


def test_vectorised_designs_equal_design_parameters():
    pb = DesignProblem(preset=PRE)
    U = np.random.default_rng(3).random((300, 7))
    X, alpha, P, ok = pb.arrays(U)
    assert 0 < ok.sum() < len(U)  # some snap through in the default bounds
    for i in range(len(U)):
        x = pb.values(U[i])
        try:
            p = Design(**x).parameters(PRE)
        except ValueError:
            assert not ok[i]
            continue
        assert ok[i]
        assert alpha[i] == pytest.approx(pb.equilibrium_angle(x), rel=1e-14)
        for k in ("c1", "k2c", "c2c"):
            assert P[k][i] == pytest.approx(getattr(p, k), rel=1e-13)
        # k1 = k (cos a0 - cos^3 a) / cos^3 a cancels near the QZS point, so
        # the bisection's and brentq's last-bit difference in alpha shows there
        assert P["k1"][i] == pytest.approx(p.k1, rel=1e-9)


def test_equilibrium_angles_nan_beyond_the_peak_force():
    a = equilibrium_angles([100.0, 257.0, 258.0], math.radians(50), 0.02, 5e4)
    assert np.isfinite(a[:2]).all() and np.isnan(a[2])  # F_max = 257.8 N


@pytest.mark.parametrize("kind", ["at_frequency", "a8", "band_peak"])
def test_screen_matches_the_exact_objective(kind):
    pb = DesignProblem(preset=PRE, objective=Objective(kind=kind))
    U = np.random.default_rng(5).random((64, 7))
    f, G = pb.screen(U)
    fe, Ge = pb.evaluate(U)
    G_loop = np.array([pb.constraint_values(pb.values(u)) for u in U])
    np.testing.assert_allclose(G, G_loop, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(G, Ge)
    ok = fe < 1e3
    if kind == "band_peak":  # the grid maximum is a lower bound of the refined peak
        assert np.all(f[ok] <= fe[ok] * (1 + 1e-12)) and np.all(f[ok] >= 0.98 * fe[ok])
    else:
        idx = np.flatnonzero(ok)
        ref = objective_values(
            [Design(**pb.values(U[i])).parameters(PRE) for i in idx], pb.objective
        )
        np.testing.assert_allclose(f[idx], ref, rtol=1e-12)


def test_screened_starts_are_distinct_feasible_and_reproducible():
    pb = DesignProblem(preset=PRE)
    nlp = DesignNLP(pb)
    U, info = nlp.screened_starts(2048, 4, seed=0)
    U2, _ = nlp.screened_starts(2048, 4, seed=0)
    np.testing.assert_array_equal(U, U2)
    assert info["size"] == 2048 and info["selected"] == 4 and info["feasible"] > 0
    f, G = pb.screen(U)
    assert np.all(G <= 0) and np.all(np.diff(f) >= 0)  # feasible, best first
    assert info["best"] == pytest.approx(f[0])
    for i in range(4):
        for j in range(i):
            assert np.sqrt(np.mean((U[i] - U[j]) ** 2)) >= DEFAULT_SEPARATION


def test_result_reports_screening_origins_and_distinct_optima():
    res = solve_nlp(DesignProblem(preset=PRE))
    st = res.stats
    assert st["screening"]["size"] == 2048
    assert st["starts_planned"] == {"initial": 0, "screening": 4, "hypercube": 2}
    assert [s["origin"] for s in st["starts"]] == ["screening"] * 4 + ["hypercube"] * 2
    assert sum(d["count"] for d in st["distinct_optima"]) == st["feasible_starts"]
    assert st["distinct_optima"][0]["objective"] == pytest.approx(res.objective)
    assert res.evaluations > 2048  # the screened designs count as evaluations


def test_no_feasible_screened_design_falls_back_to_least_violating():
    import dataclasses

    heavy = DesignProblem(preset=dataclasses.replace(PRE, supported_mass=2000.0))
    U, info = DesignNLP(heavy).screened_starts(256, 3, seed=0)
    assert info["feasible"] == 0 and len(U) == 3 and info["best"] is None


def test_design_variables_are_in_the_study_order():
    assert DESIGN_VARIABLES[0] == "beam_length" and DESIGN_VARIABLES[-1] == "theta_deg"


def test_bounds_only_soft_basin_falls_with_the_load_margin():
    """The quasi-zero-stiffness basin of the 4 Hz bounds-only problem (docs/fidelity.md,
    methods): 0.097 at a 1 % margin, 0.037 at 0.1 %. (With no margin the
    optimum sits on the singular QZS point itself and is not reproducible.)"""
    import dataclasses

    from optim.problem.constraints import ConstraintSettings

    values = {}
    for margin in (0.01, 0.001):
        cs = dataclasses.replace(ConstraintSettings.model_validity_only(), min_load_margin=margin)
        res = solve_nlp(DesignProblem(preset=PRE, settings=cs), basins=8, starts=8)
        values[margin] = [d["objective"] for d in res.stats["distinct_optima"]]
    assert any(v == pytest.approx(0.0971, abs=5e-4) for v in values[0.01])
    assert min(values[0.01]) == pytest.approx(0.05844, abs=1e-4)  # the stiff basin
    assert min(values[0.001]) == pytest.approx(0.0372, abs=5e-4)

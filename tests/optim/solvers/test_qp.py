"""RSM quadratic programs: convex (Clarabel) and nonconvex (KKT enumeration)."""

import itertools

import numpy as np
import pytest

from optim.doe.designs import DesignSpace, Factor, central_composite
from optim.doe.rsm import ResponseSurface
from optim.solvers.qp import QuadraticProgram, optimise_surface, solve_quadratic

G = np.linspace(-1, 1, 161)
GRID3 = np.array(list(itertools.product(G, G, G)))


def _grid_min(qp):
    v = qp.b0 + GRID3 @ qp.b + np.einsum("ij,jk,ik->i", GRID3, qp.B, GRID3)
    v = -v if qp.maximise else v
    return v.min(), GRID3[v.argmin()]


def test_convex_matches_dense_grid_with_duality_certificate():
    rng = np.random.default_rng(0)
    M = rng.normal(size=(3, 3))
    qp = QuadraticProgram(
        b0=1.0, b=3 * rng.normal(size=3), B=M @ M.T, lo=-np.ones(3), hi=np.ones(3)
    )
    sol = solve_quadratic(qp)
    assert sol.path == "convex: cvxpy/Clarabel" and "positive semi-definite" in sol.reason
    assert sol.duality_gap < 1e-8
    vmin, _ = _grid_min(qp)
    assert sol.value <= vmin + 1e-12
    assert sol.value >= vmin - 1e-3  # the grid spacing bounds how much lower it can be
    # KKT: projected gradient vanishes at the optimum
    g = qp.b + 2 * qp.B @ sol.x
    free = (sol.x > -1 + 1e-7) & (sol.x < 1 - 1e-7)
    np.testing.assert_allclose(g[free], 0, atol=1e-7)
    assert np.all(g[sol.x >= 1 - 1e-7] <= 1e-7) and np.all(g[sol.x <= -1 + 1e-7] >= -1e-7)


def test_saddle_matches_enumeration_and_grid():
    B = np.array([[1.0, 0.3, 0.0], [0.3, -2.0, 0.0], [0.0, 0.0, 0.5]])
    qp = QuadraticProgram(b0=0.0, b=np.array([0.2, 0.1, -0.4]), B=B, lo=-np.ones(3), hi=np.ones(3))
    sol = solve_quadratic(qp)
    assert sol.path == "nonconvex: KKT enumeration" and "nonconvex" in sol.reason
    vmin, xmin = _grid_min(qp)
    assert sol.value == pytest.approx(vmin, abs=1e-9)
    # exhaustive enumeration of the 27 faces' KKT points includes the optimum
    assert sol.kkt_points >= 8


def test_maximise_and_linear_constraints():
    B = -np.eye(2)
    qp = QuadraticProgram(
        b0=0.0,
        b=np.array([1.0, 1.0]),
        B=B,
        lo=-np.ones(2),
        hi=np.ones(2),
        A=np.array([[1.0, 1.0]]),
        c=np.array([0.5]),
        maximise=True,
    )
    sol = solve_quadratic(qp)  # -y = x'x - b.x is convex
    assert sol.path.startswith("convex")
    np.testing.assert_allclose(sol.x, [0.25, 0.25], atol=1e-7)
    qp2 = QuadraticProgram(
        b0=0.0,
        b=np.array([0.0, 0.1]),
        B=np.diag([-1.0, -1.0]),
        lo=-np.ones(2),
        hi=np.ones(2),
        A=np.array([[1.0, 1.0]]),
        c=np.array([0.0]),
    )
    sol2 = solve_quadratic(qp2)  # nonconvex with a cut: optimum on a vertex of the polygon
    g = np.linspace(-1, 1, 2001)
    X = np.array(list(itertools.product(g, g)))
    X = X[X.sum(1) <= 0]
    v = X @ qp2.b - (X**2).sum(1)
    assert sol2.value == pytest.approx(v.min(), abs=1e-6)


def test_contradictory_bounds_are_infeasible():
    sol = solve_quadratic(
        QuadraticProgram(
            b0=0, b=np.zeros(2), B=np.eye(2), lo=np.array([0.5, 0]), hi=np.array([0.0, 1])
        )
    )
    assert sol.status == "infeasible" and sol.x is None


def test_optimise_surface_reports_actual_units_and_confirmation():
    space = DesignSpace(
        (Factor(name="a", low=0.0, high=10.0), Factor(name="b", low=100.0, high=200.0))
    )
    X, _ = central_composite(2, center=3)
    y = 5 + X[:, 0] + 0.5 * X[:, 1] + 2 * X[:, 0] ** 2 + X[:, 1] ** 2
    rs = ResponseSurface("quadratic", space=space).fit(X, y)
    res = optimise_surface(rs, confirm=lambda d: 5.0)
    assert res.status == "optimal" and res.stats["path"].startswith("convex")
    np.testing.assert_allclose(list(res.stats["coded"].values()), [-0.25, -0.25], atol=1e-7)
    assert res.design["a"] == pytest.approx(5 - 0.25 * 5, abs=1e-6)
    assert res.stats["surrogate_error"] == pytest.approx(res.stats["predicted"] - 5.0)
    assert res.stats["canonical"]["nature"] == "minimum"

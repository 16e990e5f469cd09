"""The comfort-travel Pareto front: hypervolume, epsilon-constraint NLP against NSGA-II."""

import numpy as np
import pytest

from optim import get_preset
from optim.robust.pareto import DOMINANCE_TOL, compare_fronts, hypervolume
from optim.robust.population import Population
from optim.robust.problem import robust_problem
from optim.robust.scenarios import Scenario, ScenarioMix

PRE = get_preset("study-calibrated")


def test_hypervolume_closed_forms():
    assert hypervolume(np.array([[1.0, 1.0]]), (2.0, 3.0)) == pytest.approx(2.0)
    # a staircase: 1 x 2 + 1 x 1 (dominated and outside points ignored)
    F = np.array([[1.0, 2.0], [2.0, 1.0], [2.5, 2.5], [5.0, 0.5]])
    assert hypervolume(F, (3.0, 4.0)) == pytest.approx(1 * 2 + 1 * 3)
    assert hypervolume(np.zeros((0, 2)), (1.0, 1.0)) == 0.0


@pytest.fixture(scope="module")
def fronts():
    rp = robust_problem(
        PRE,
        population=Population(body_masses=(49.6, 80.0, 128.6), weights=(0.25, 0.5, 0.25)),
        scenarios=ScenarioMix((Scenario(road_class="C", speed=15.0),)),
        free=("bar_length", "spring_stiffness", "theta_deg"),
    )
    return compare_fronts(
        rp, points=5, min_ratio=0.05, screening=64, basins=2, pop_size=24, generations=25, seed=0
    )


def test_no_nsga2_point_beats_an_epsilon_constraint_optimum(fronts):
    assert fronts.violations == [], fronts.violations
    assert len(fronts.nsga2.F) > 0 and len(fronts.front.F) >= 3
    assert DOMINANCE_TOL == 1e-3


def test_front_is_monotone_and_meets_its_limits(fronts):
    F, eps = fronts.front.F, fronts.front.epsilon
    assert np.all(np.diff(F[:, 1]) < 0) and np.all(np.diff(F[:, 0]) >= -1e-9)
    assert np.all(F[1:, 1] <= eps[1:] * (1 + 1e-7))
    assert all(s in ("optimal", "acceptable") for s in fronts.front.statuses)


def test_hypervolumes_on_a_common_reference(fronts):
    ref = fronts.reference
    allF = np.vstack([fronts.front.F, fronts.nsga2.F])
    assert ref == pytest.approx((allF[:, 0].max() * 1.05, allF[:, 1].max() * 1.05))
    assert fronts.hv_nlp == pytest.approx(hypervolume(fronts.front.F, ref))
    assert fronts.hv_nlp > 0 and fronts.hv_nsga2 > 0

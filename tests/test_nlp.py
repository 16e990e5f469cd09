"""The design NLP: gradients, constraints, DE reference, statuses."""

import numpy as np
import pytest

from optim import get_preset
from optim.baseline import solve_differential_evolution
from optim.constraints import ConstraintSettings
from optim.ga import solve_ga
from optim.nlp import DesignNLP, solve_nlp
from optim.objectives import Objective
from optim.problem import DesignProblem

PRE = get_preset("study-calibrated")


@pytest.fixture(scope="module")
def band_problem():
    return DesignProblem(preset=PRE, objective=Objective(kind="band_peak"))


@pytest.fixture(scope="module")
def band_nlp(band_problem):
    return solve_nlp(band_problem, starts=8, seed=0)


def test_gradients_match_finite_differences():
    nlp = DesignNLP(DesignProblem(preset=PRE))
    rng = np.random.default_rng(4)
    for _ in range(3):
        u = rng.uniform(0.2, 0.8, 7)
        alpha = nlp._start_alpha(u)
        _, gu, ga = nlp.gradient(u, alpha)
        for i in range(7):
            h = 1e-6
            e = np.zeros(7)
            e[i] = h
            fd = (nlp.objective_squared(u + e, alpha)
                  - nlp.objective_squared(u - e, alpha)) / (2 * h)
            assert gu[i] == pytest.approx(fd, rel=1e-6, abs=1e-10)
        fd = (nlp.objective_squared(u, alpha + 1e-7)
              - nlp.objective_squared(u, alpha - 1e-7)) / 2e-7
        assert ga == pytest.approx(fd, rel=1e-6)


def test_band_peak_nlp_succeeds_and_satisfies_constraints(band_nlp, band_problem):
    assert band_nlp.status == "optimal" and band_nlp.success
    assert max(c.violation for c in band_nlp.constraints) <= 1e-8
    # the objective is the true (refined) band peak of the returned design
    assert band_nlp.objective == pytest.approx(band_problem.design_objective(band_nlp.design),
                                               rel=1e-12)
    assert band_nlp.stats["feasible_starts"] >= 1
    assert band_nlp.stats["spread"]["best"] <= band_nlp.stats["spread"]["worst"]


def test_band_peak_nlp_no_worse_than_differential_evolution(band_nlp, band_problem):
    de = solve_differential_evolution(band_problem, seed=1, maxiter=300, popsize=20)
    assert de.success
    assert band_nlp.objective <= de.objective * 1.001


def test_nlp_beats_ga_on_the_4hz_problem():
    pb = DesignProblem(preset=PRE)
    nlp = solve_nlp(pb, starts=8, seed=0)
    ga = solve_ga(pb, seed=0)
    assert nlp.success and ga.success
    assert nlp.objective <= ga.objective
    assert nlp.evaluations * 2 < ga.evaluations


def test_multipliers_reported_for_active_constraints():
    res = solve_nlp(DesignProblem(preset=PRE), starts=4, seed=0)
    active = [c for c in res.constraints if c.active and not c.name.startswith("bound:")]
    assert active and all(c.multiplier is not None for c in active)
    assert {c.name for c in active} >= {"isolator_load_margin"}


def test_contradictory_bounds_are_infeasible_with_names():
    pb = DesignProblem(preset=PRE, bounds={"spring_stiffness": (90_000.0, 30_000.0)})
    res = solve_nlp(pb, starts=2)
    assert res.status == "infeasible" and not res.success
    assert "bound:spring_stiffness" in res.message
    assert solve_ga(pb).status == "infeasible"


def test_impossible_load_is_infeasible_with_violated_constraints():
    import dataclasses
    heavy = dataclasses.replace(PRE, supported_mass=2000.0)
    pb = DesignProblem(preset=heavy)
    res = solve_nlp(pb, starts=3)
    assert res.status == "infeasible" and not res.success
    assert "isolator_load_margin" in res.violated
    ga = solve_ga(pb, generations=5)
    assert ga.status == "infeasible" and "isolator_load_margin" in ga.violated


def test_settings_and_subsets():
    pb = DesignProblem(preset=PRE, free=("spring_stiffness", "theta_deg"),
                       settings=ConstraintSettings(min_load_margin=0.3))
    res = solve_nlp(pb, starts=3)
    assert res.success
    margin = next(c for c in res.constraints if c.name == "isolator_load_margin")
    assert margin.value >= 0.3 - 1e-9
    assert res.design["beam_length"] == PRE.design.beam_length  # fixed at run 1


def test_time_limits_stop_the_solvers():
    pb = DesignProblem(preset=PRE, objective=Objective(kind="band_peak"))
    ga = solve_ga(pb, generations=500, time_limit=0.5)
    assert ga.stats["stopped_by"] == "time_limit" and ga.stats["generations_run"] < 500
    nlp = solve_nlp(pb, starts=40, time_limit=0.3)
    assert nlp.stats["stopped_by"] == "time_limit" and len(nlp.stats["starts"]) < 40

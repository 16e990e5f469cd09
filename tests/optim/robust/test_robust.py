"""Robust problems: properties of the measures, the robust NLP against references."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from optim import TAGUCHI_RUN1, get_preset
from optim.problem.objectives import Objective, objective_values
from optim.robust.nlp import RobustNLP, solve_robust_nlp
from optim.robust.population import Population, default_population
from optim.robust.problem import assess, robust_problem
from optim.robust.scenarios import DEFAULT_MIX, Scenario, ScenarioMix
from optim.solvers.baseline import solve_differential_evolution
from optim.solvers.ga import solve_ga

PRE = get_preset("study-calibrated")
ISO = ("bar_length", "spring_stiffness", "theta_deg")
ONE_ROAD = ScenarioMix((Scenario(road_class="C", speed=20.0, daily_duration=4 * 3600),))


@pytest.mark.parametrize("kind", ["a8", "vdv", "weighted_rms", "at_frequency", "band_peak"])
def test_one_point_population_and_one_scenario_equal_the_nominal_objective(kind):
    obj = Objective(kind=kind, road_class="C", speed=20.0, daily_duration=4 * 3600)
    nominal = default_population(3).nominal(PRE)
    for measure in ("worst", "expected"):
        rp = robust_problem(
            PRE, objective=obj, population=nominal, scenarios=ONE_ROAD, measure=measure
        )
        for design in (TAGUCHI_RUN1, TAGUCHI_RUN1.replace(spring_stiffness=40_000.0)):
            ref = objective_values([design.parameters(PRE)], obj)[0]
            assert rp.design_objective(design.as_dict()) == pytest.approx(ref, rel=1e-12)


def test_worst_case_bounds_every_member_and_expectation_is_the_weighted_mean():
    rp = robust_problem(PRE)
    U = np.random.default_rng(5).random((40, 7))
    r = rp.responses(U)
    ok = r["ok"].all(axis=1)
    J = r["J"][ok]
    worst = robust_problem(PRE, measure="worst").combine(J)
    exp = robust_problem(PRE, measure="expected").combine(J)
    assert ok.sum() > 10
    assert np.all(worst[:, None, None] >= J)
    w = np.outer(rp.population.weights, DEFAULT_MIX.weights)
    np.testing.assert_allclose(exp, (J * w).sum(axis=(1, 2)), rtol=1e-13)
    assert np.all(exp <= worst)


def test_each_occupant_is_a_preset_variant_evaluated_by_the_existing_machinery():
    rp = robust_problem(PRE, scenarios=ONE_ROAD)
    a = assess(rp, TAGUCHI_RUN1)
    obj = Objective(kind="a8", road_class="C", speed=20.0, daily_duration=4 * 3600)
    for o, pb in enumerate(rp.problems):
        ref = objective_values([TAGUCHI_RUN1.parameters(pb.preset)], obj)[0]
        assert a.objective[o, 0] == pytest.approx(ref, rel=1e-12)
    # the run-1 isolators carry everyone, but not the heaviest with the 10 % margin
    assert all(a.buildable)
    assert "isolator_load_margin" in a.violated[-1] and a.feasible[0]


def test_merged_road_grid_of_a_mix_matches_each_scenarios_own_integral():
    rp = robust_problem(PRE)  # A 30, B 20, C 15 m/s on one grid over 0.165-80 Hz
    a = assess(rp, TAGUCHI_RUN1)
    for o, pb in enumerate(rp.problems):
        p = TAGUCHI_RUN1.parameters(pb.preset)
        for s, sc in enumerate(rp.scenarios.scenarios):
            ref = objective_values([p], sc.objective(Objective(kind="a8")))[0]
            assert a.objective[o, s] == pytest.approx(ref, rel=1e-4)


def small_problem(measure="worst", **kw):
    pop = Population(body_masses=(49.6, 80.0, 128.6), weights=(0.25, 0.5, 0.25))
    mix = ScenarioMix(
        (
            Scenario(road_class="B", speed=20.0, weight=0.6),
            Scenario(road_class="C", speed=15.0, weight=0.4),
        )
    )
    return robust_problem(PRE, population=pop, scenarios=mix, measure=measure, free=ISO, **kw)


@pytest.mark.golden
@pytest.mark.parametrize("measure", ["worst", "expected"])
def test_robust_nlp_is_at_least_as_good_as_differential_evolution_and_the_ga(measure):
    rp = small_problem(measure)
    nlp = solve_robust_nlp(rp, screening=128, basins=2, starts=1, seed=0)
    assert nlp.status == "optimal" and nlp.success
    assert all(c.satisfied for c in nlp.constraints)
    # independent references on the same objective and feasible set
    de = solve_differential_evolution(rp, seed=1, maxiter=150, popsize=15)
    ga = solve_ga(rp, pop_size=30, generations=30, seed=0)
    assert de.success and ga.success
    assert nlp.objective <= de.objective * (1 + 1e-4)
    assert nlp.objective <= ga.objective * (1 + 1e-9)
    if measure == "worst":
        # the epigraph is tight: some occupant x scenario attains the worst case
        a = assess(rp, nlp.design)
        assert np.max(a.objective) == pytest.approx(nlp.objective, rel=1e-9)


def test_robust_design_carries_the_heaviest_occupant_and_the_nominal_one_does_not():
    rp = small_problem()
    nominal_rp = dataclasses.replace(rp, population=rp.population.nominal(PRE))
    nominal = RobustNLP(nominal_rp).solve(screening=64, basins=1, starts=1)
    robust = RobustNLP(rp).solve(screening=64, basins=1, starts=1)
    an, ar = assess(rp, nominal.design), assess(rp, robust.design)
    assert all(ar.feasible)
    assert not an.feasible[-1]  # near the QZS point for 80.9 kg: the 128.6 kg man fails
    # robustness costs comfort at the nominal occupant
    assert ar.nominal.max() >= an.nominal.max()


def test_cancel_and_time_limit():
    nlp = RobustNLP(small_problem())
    r = nlp.solve(screening=16, basins=1, starts=0, should_stop=lambda: True)
    assert r.status == "cancelled" and not r.success
    r = nlp.solve(screening=16, basins=1, starts=1, time_limit=1e-6)
    assert r.status == "time_limit"


def test_band_peak_robust_nlp_refines_every_occupants_peak():
    rp = robust_problem(
        PRE,
        objective=Objective(kind="band_peak", grid_points=60),
        population=Population(body_masses=(60.0, 100.0), weights=(0.5, 0.5)),
        scenarios=ONE_ROAD,
        free=("spring_stiffness", "theta_deg"),
    )
    r = solve_robust_nlp(rp, screening=32, basins=1, starts=1)
    assert r.success
    a = assess(rp, r.design)  # refined peaks on the exact model
    assert r.objective == pytest.approx(np.max(a.objective), rel=1e-12)
    grid_f, _ = rp.screen(rp.scaled(r.design)[None, :])
    assert grid_f[0] <= r.objective * (1 + 1e-12)


@settings(max_examples=15, deadline=None)
@given(
    st.lists(st.tuples(st.floats(49.6, 128.6), st.floats(0.01, 1.0)), min_size=1, max_size=5),
    st.lists(st.floats(0.05, 1.0), min_size=1, max_size=3),
)
def test_worst_case_dominates_every_member_and_the_expectation(occupants, road_weights):
    masses = tuple(m for m, _ in occupants)
    w = np.array([v for _, v in occupants])
    rw = np.array(road_weights) / np.sum(road_weights)
    mix = ScenarioMix(
        tuple(
            Scenario(road_class=c, speed=v, weight=float(x))
            for (c, v), x in zip((("A", 30.0), ("B", 20.0), ("C", 15.0)), rw, strict=False)
        )
    )
    pop = Population(body_masses=masses, weights=tuple(w / w.sum()))
    worst = robust_problem(PRE, population=pop, scenarios=mix, free=ISO)
    mean = dataclasses.replace(worst, measure="expected")
    design = TAGUCHI_RUN1.replace(spring_stiffness=90_000.0).as_dict()  # carries everyone
    a = assess(worst, design)
    assert all(a.buildable)
    jw, je = worst.design_objective(design), mean.design_objective(design)
    assert np.all(jw >= a.objective - 1e-15) and jw >= je
    assert je == pytest.approx(
        float(np.einsum("os,o,s->", a.objective, w / w.sum(), rw)), rel=1e-12
    )

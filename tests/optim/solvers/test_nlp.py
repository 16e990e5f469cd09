"""The design NLP: gradients, constraints, DE reference, statuses."""

import dataclasses

import numpy as np
import pytest

import optim
from optim import get_preset
from optim.problem.constraints import ConstraintSettings
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective
from optim.solvers.ga import solve_ga
from optim.solvers.nlp import DesignNLP, solve_nlp

PRE = get_preset("study-calibrated")


@pytest.fixture(scope="module")
def band_problem():
    return DesignProblem(preset=PRE, objective=Objective(kind="band_peak"))


@pytest.fixture(scope="module")
def band_nlp(band_problem):
    return solve_nlp(band_problem)  # the default request


def test_gradients_match_finite_differences():
    nlp = DesignNLP(DesignProblem(preset=PRE))
    rng = np.random.default_rng(4)
    for _ in range(3):
        u = rng.uniform(0.2, 0.8, 7)
        alpha = nlp.start_alpha(u)
        _, gu, ga = nlp.gradient(u, alpha)
        for i in range(7):
            h = 1e-6
            e = np.zeros(7)
            e[i] = h
            fd = (nlp.objective_squared(u + e, alpha) - nlp.objective_squared(u - e, alpha)) / (
                2 * h
            )
            assert gu[i] == pytest.approx(fd, rel=1e-6, abs=1e-10)
        fd = (
            nlp.objective_squared(u, alpha + 1e-7) - nlp.objective_squared(u, alpha - 1e-7)
        ) / 2e-7
        assert ga == pytest.approx(fd, rel=1e-6)


def test_band_peak_nlp_succeeds_and_satisfies_constraints(band_nlp, band_problem):
    assert band_nlp.status == "optimal" and band_nlp.success
    assert max(c.violation for c in band_nlp.constraints) <= 1e-8
    # the objective is the true (refined) band peak of the returned design
    assert band_nlp.objective == pytest.approx(
        band_problem.design_objective(band_nlp.design), rel=1e-12
    )
    assert band_nlp.stats["feasible_starts"] >= 1
    assert band_nlp.stats["spread"]["best"] <= band_nlp.stats["spread"]["worst"]


def test_nlp_beats_ga_on_the_4hz_problem():
    pb = DesignProblem(preset=PRE)
    nlp = solve_nlp(pb)
    ga = solve_ga(pb, seed=0)
    assert nlp.success and ga.success
    assert nlp.objective <= ga.objective
    # the local phase; the screened designs are counted in evaluations too
    local = nlp.evaluations - nlp.stats["screening"]["size"]
    assert local * 4 < ga.evaluations


def test_multipliers_reported_for_active_constraints():
    res = solve_nlp(DesignProblem(preset=PRE))
    active = [c for c in res.constraints if c.active and not c.name.startswith("bound:")]
    assert active and all(c.multiplier is not None for c in active)
    assert {c.name for c in active} >= {"isolator_load_margin"}


def test_contradictory_bounds_are_infeasible_with_names():
    pb = DesignProblem(preset=PRE, bounds={"spring_stiffness": (90_000.0, 30_000.0)})
    res = solve_nlp(pb)
    assert res.status == "infeasible" and not res.success
    assert "bound:spring_stiffness" in res.message
    assert solve_ga(pb).status == "infeasible"


def test_impossible_load_is_infeasible_with_violated_constraints():
    import dataclasses

    heavy = dataclasses.replace(PRE, supported_mass=2000.0)
    pb = DesignProblem(preset=heavy)
    res = solve_nlp(pb)
    assert res.status == "infeasible" and not res.success
    assert "isolator_load_margin" in res.violated
    ga = solve_ga(pb, generations=5)
    assert ga.status == "infeasible" and "isolator_load_margin" in ga.violated


def test_settings_and_subsets():
    pb = DesignProblem(
        preset=PRE,
        free=("spring_stiffness", "theta_deg"),
        settings=ConstraintSettings(min_load_margin=0.3),
    )
    res = solve_nlp(pb)
    assert res.success
    margin = next(c for c in res.constraints if c.name == "isolator_load_margin")
    assert margin.value >= 0.3 - 1e-9
    assert res.design["beam_length"] == PRE.design.beam_length  # fixed at run 1


def _stop_after(n):
    """A should_stop that says stop from its n-th call on, counting calls."""
    calls = [0]

    def stop():
        calls[0] += 1
        return calls[0] >= n

    stop.calls = calls
    return stop


def test_cancel_stops_ipopt_within_one_iteration():
    pb = DesignProblem(preset=PRE, objective=Objective(kind="band_peak"))
    stop = _stop_after(6)
    res = solve_nlp(pb, should_stop=stop)
    assert res.status == "cancelled" and not res.success
    assert res.stats["stopped_by"] == "cancelled"
    # polled before the first start, once per IPOPT iteration, then no more
    assert res.iterations <= 5 and stop.calls[0] == 6
    assert len(res.stats["starts"]) == 1


def test_expired_time_limit_is_reported_not_acceptable():
    pb = DesignProblem(preset=PRE, objective=Objective(kind="band_peak"))
    nlp = solve_nlp(pb, time_limit=0.0)
    assert nlp.status == "time_limit" and nlp.stats["stopped_by"] == "time_limit"
    ga = solve_ga(pb, time_limit=0.0)
    assert ga.status == "time_limit" and ga.stats["stopped_by"] == "time_limit"
    assert ga.evaluations == 0


def test_ga_stops_within_a_generation():
    pb = DesignProblem(preset=PRE, objective=Objective(kind="band_peak"))
    stop = _stop_after(4)  # polled before each chunk of 16 designs
    ga = solve_ga(pb, pop_size=400, generations=50, should_stop=stop)
    assert ga.status == "cancelled" and not ga.success
    assert ga.evaluations == 3 * 16 and ga.stats["generations_run"] == 0
    assert ga.design is not None  # the best design evaluated so far


def test_every_result_path_has_the_same_stats_keys():
    pb = DesignProblem(preset=PRE, free=("spring_stiffness", "theta_deg"))
    heavy = DesignProblem(
        preset=dataclasses.replace(PRE, supported_mass=2000.0),
        free=("spring_stiffness", "theta_deg"),
    )
    bad = DesignProblem(preset=PRE, bounds={"spring_stiffness": (9e4, 3e4)})
    nlp = [
        solve_nlp(pb),
        solve_nlp(heavy),
        solve_nlp(pb, time_limit=0.0),
        solve_nlp(pb, should_stop=lambda: True),
        solve_nlp(bad),
    ]
    assert [r.status for r in nlp] == [
        "optimal",
        "infeasible",
        "time_limit",
        "cancelled",
        "infeasible",
    ]
    assert all(set(r.stats) == set(nlp[0].stats) for r in nlp[1:4])
    ga = [
        solve_ga(pb, generations=3),
        solve_ga(heavy, generations=3),
        solve_ga(pb, time_limit=0.0),
        solve_ga(pb, should_stop=lambda: True),
        solve_ga(bad),
    ]
    assert [r.status for r in ga] == [
        "acceptable",
        "infeasible",
        "time_limit",
        "cancelled",
        "infeasible",
    ]
    assert all(set(r.stats) == set(ga[0].stats) for r in ga[1:])


def test_ctrl_c_during_a_solve_interrupts_it(calibrated):
    """CasADi swallows a KeyboardInterrupt raised in IPOPT's callbacks and the solve
    goes on; SIGINT must stop it and reach the caller, and the handler be restored."""
    import os
    import signal
    import threading
    import time

    from optim.problem.design_problem import DesignProblem
    from optim.problem.objectives import Objective

    problem = DesignProblem(preset=calibrated, objective=Objective(kind="band_peak"))
    before = signal.getsignal(signal.SIGINT)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            optim.optimise(problem, "nlp", starts=12)  # far longer than a second
    finally:
        timer.cancel()
    assert time.perf_counter() - t0 < 10.0
    assert signal.getsignal(signal.SIGINT) is before
    # nothing is left over: the next solve runs to its optimum
    from optim.solvers.multistart import INTERRUPTED

    assert not INTERRUPTED.is_set()
    assert optim.optimise(problem, "nlp", starts=1, basins=1).status == "optimal"

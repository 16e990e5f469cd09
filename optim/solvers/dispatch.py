"""One entry point for every optimisation method, shared by the CLI and the API.

``optimise(problem, method)`` with ``method`` in {"nlp", "ga", "rsm-qp",
"taguchi"} returns a [`SolveResult`][optim.problem.result.SolveResult]:

* ``nlp``: [`optim.solvers.nlp.solve_nlp`][optim.solvers.nlp.solve_nlp] (CasADi/IPOPT, multistart);
* ``ga``: [`optim.solvers.ga.solve_ga`][optim.solvers.ga.solve_ga] (pymoo);
* ``rsm-qp``: a rotatable CCD over the free variables (axial points on the
  bounds) evaluated on the model, a quadratic fit, and its optimum by
  [`optim.solvers.qp.optimise_surface`][optim.solvers.qp.optimise_surface], confirmed on the model;
* ``taguchi``: a two-level orthogonal array (L4, L8, L12 or L16 by the
  number of free variables) at the bounds, the better of its best run and
  its predicted optimum, confirmed on the model.

``rsm-qp`` and ``taguchi`` run their experiments over the problem's bounds,
except that a free variable left at its default bounds
([`DEFAULT_BOUNDS`][optim.problem.constraints.DEFAULT_BOUNDS], wide enough that some corners
snap through) takes the study's region
([`STUDY_REGION`][optim.problem.constraints.STUDY_REGION]), where every run can be built;
``stats["region"]`` says which bounds were used.

Each result's constraint table uses the problem's constraints, so a method
that ignores them (RSM, Taguchi) reports which its design violates.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, Literal, get_args

import numpy as np

from optim.doe.designs import DesignSpace, Factor, assign_levels
from optim.doe.experiments import build_design, rsm_on_model, taguchi_on_model
from optim.errors import InvalidInputError
from optim.jsonable import jsonable
from optim.problem.constraints import DEFAULT_BOUNDS, STUDY_REGION, ConstraintRow
from optim.problem.design_problem import DesignProblem
from optim.problem.result import SolveResult
from optim.solvers.ga import solve_ga
from optim.solvers.nlp import DEFAULT_BASINS, DEFAULT_SCREENING, DEFAULT_STARTS, solve_nlp
from optim.solvers.qp import optimise_surface

__all__ = ["Method", "METHODS", "optimise", "experiment_region", "result_dict"]

#: Name of an optimisation method.
Method = Literal["nlp", "ga", "rsm-qp", "taguchi"]
METHODS: tuple[str, ...] = get_args(Method)


def optimise(
    problem: DesignProblem,
    method: Method = "nlp",
    *,
    seed: int = 0,
    starts: int = DEFAULT_STARTS,
    basins: int = DEFAULT_BASINS,
    screening: int = DEFAULT_SCREENING,
    pop_size: int = 40,
    generations: int = 60,
    time_limit: float | None = None,
    ccd_center: int = 6,
    progress: Callable[[int], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> SolveResult:
    """Optimise a design problem with a named method.

    Parameters
    ----------
    problem : DesignProblem
    method : {"nlp", "ga", "rsm-qp", "taguchi"}
    seed : int
        Seed of the multistart sample or of the GA.
    starts : int
        NLP Latin-hypercube starts after the screened ones.
    basins : int
        NLP starts from distinct basins of the screening sample.
    screening : int
        Designs screened by the NLP's global phase (0: none).
    pop_size, generations : int
        GA settings.
    time_limit : float, s, optional
        Wall-clock budget (NLP and GA).
    ccd_center : int
        Centre points of the RSM's CCD.
    progress : callable, optional
        Called after each start (NLP) or generation (GA).
    should_stop : callable, optional
        Polled by the NLP (every IPOPT iteration) and the GA (every chunk of
        designs); True stops the run with status ``cancelled``.
    """
    if method not in METHODS:
        raise InvalidInputError(
            f"method: expected one of {', '.join(METHODS)}, got {method!r}", field="method"
        )
    if method == "nlp":
        return solve_nlp(
            problem,
            starts=starts,
            basins=basins,
            screening=screening,
            seed=seed,
            time_limit=time_limit,
            progress=progress,
            should_stop=should_stop,
        )
    if method == "ga":
        return solve_ga(
            problem,
            pop_size=pop_size,
            generations=generations,
            seed=seed,
            time_limit=time_limit,
            progress=progress,
            should_stop=should_stop,
        )
    infeasible = problem.contradiction_result(method, time.perf_counter())
    if infeasible is not None:
        return infeasible
    region = experiment_region(problem)
    return _rsm_qp(problem, region, ccd_center) if method == "rsm-qp" else _taguchi(problem, region)


def experiment_region(problem: DesignProblem) -> dict[str, tuple[float, float]]:
    """Bounds of the ``rsm-qp`` and ``taguchi`` experiments: the problem's, with
    [`STUDY_REGION`][optim.problem.constraints.STUDY_REGION] for free variables left at their
    defaults."""
    return {
        n: (
            STUDY_REGION[n]
            if tuple(problem.bounds[n]) == tuple(DEFAULT_BOUNDS[n])
            else problem.bounds[n]  # a (low, high) tuple (DesignProblem.__post_init__)
        )
        for n in problem.free
    }


def _finish(
    problem: DesignProblem,
    method: str,
    design: dict[str, float],
    evaluations: int,
    t0: float,
    stats: dict[str, Any],
    message: str,
) -> SolveResult:
    x = problem.fixed.as_dict() | design
    rows = problem.table(x)
    feasible = all(r.satisfied for r in rows)
    violated = [r.name for r in rows if not r.satisfied]
    return SolveResult(
        method=method,
        status="optimal" if feasible else "infeasible",
        success=feasible,
        design=x,
        objective=problem.design_objective(x),
        objective_name=problem.objective.describe(),
        constraints=rows,
        message=message + ("" if feasible else "; violates " + ", ".join(violated)),
        evaluations=evaluations,
        wall_time=time.perf_counter() - t0,
        stats=stats,
    )


def _unbuildable(
    method: str,
    problem: DesignProblem,
    names: list[str],
    runs: np.ndarray,
    t0: float,
    region: dict[str, tuple[float, float]],
) -> SolveResult | None:
    """The result for an experiment with runs the model cannot build (which
    runs and why), or None when every run can be built."""
    base = problem.fixed
    bad = []
    for i, row in enumerate(np.atleast_2d(runs)):
        try:
            base.replace(**dict(zip(names, map(float, row), strict=True))).parameters(
                problem.preset
            )
        except InvalidInputError as exc:
            bad.append(
                {
                    "run": i,
                    "design": dict(zip(names, map(float, row), strict=True)),
                    "reason": str(exc),
                }
            )
    if not bad:
        return None
    first = bad[0]
    return SolveResult(
        method=method,
        status="infeasible",
        success=False,
        design=None,
        objective=None,
        objective_name=problem.objective.describe(),
        message=(
            f"the experiment cannot be run on the model: {len(bad)} of {len(runs)} runs "
            f"cannot be built (first, run {first['run']}: {first['reason']}); narrow "
            f"the bounds"
        ),
        constraints=[
            ConstraintRow(
                name="runs",
                value=float(len(bad)),
                bound=0.0,
                sense="<=",
                satisfied=False,
                active=False,
            )
        ],
        wall_time=time.perf_counter() - t0,
        stats={"violated": ["runs"], "unbuildable_runs": bad, "region": region},
    )


def _rsm_qp(
    problem: DesignProblem, region: dict[str, tuple[float, float]], center: int
) -> SolveResult:
    t0 = time.perf_counter()
    if len(problem.free) < 2:
        raise InvalidInputError("free: expected at least 2 variables for rsm-qp", field="free")
    space = DesignSpace(
        tuple(Factor(name=n, low=region[n][0], high=region[n][1]) for n in problem.free)
    )
    built = build_design(space, "ccd", alpha="rotatable", center=center, bounds_at="axial")
    failed = _unbuildable("rsm-qp", problem, list(problem.free), built.actual, t0, region)
    if failed is not None:
        return failed
    _, rs = rsm_on_model(built, problem.preset, problem.objective, problem.fixed)

    def confirm(actual: dict[str, float]) -> float | None:
        return problem.design_objective(problem.fixed.as_dict() | actual)

    qp = optimise_surface(rs, confirm=confirm)
    if qp.design is None:
        return qp
    stats = dict(qp.stats) | {
        "ccd_runs": len(built.coded),
        "r2": rs.fit_statistics().r2,
        "region": region,
    }
    return _finish(
        problem,
        "rsm-qp",
        qp.design,
        len(built.coded) + 1,
        t0,
        stats,
        f"RSM optimum by {qp.stats['path']}",
    )


def _taguchi(problem: DesignProblem, region: dict[str, tuple[float, float]]) -> SolveResult:
    t0 = time.perf_counter()
    k = len(problem.free)
    array = next((a for a, n in (("L4", 3), ("L8", 7), ("L12", 11), ("L16", 15)) if k <= n), None)
    if array is None:
        raise InvalidInputError(f"free: expected at most 15 variables, got {k}", field="free")
    levels = {n: region[n] for n in problem.free}
    _, runs = assign_levels(array, levels)
    failed = _unbuildable("taguchi", problem, list(problem.free), runs, t0, region)
    if failed is not None:
        return failed
    run = taguchi_on_model(
        array, levels, problem.preset, spec=problem.objective, base=problem.fixed
    )
    best = dict(zip(problem.free, map(float, run.values[run.result.best_run]), strict=True))
    pred = {n: float(levels[n][run.result.optimum_levels[n]]) for n in problem.free}
    y_best = float(run.y[run.result.best_run])
    use_pred = run.confirmation < y_best
    stats = {
        "array": array,
        "best_run": run.result.best_run,
        "best_run_value": y_best,
        "predicted_mean": run.result.predicted_mean,
        "confirmation": run.confirmation,
        "effects": {t.factor: t.effect for t in run.result.tables},
        "ranks": {t.factor: t.rank_mean for t in run.result.tables},
        "used": "predicted optimum" if use_pred else "best run",
        "region": region,
    }
    return _finish(
        problem,
        "taguchi",
        pred if use_pred else best,
        len(run.y) + 1,
        t0,
        stats,
        f"Taguchi {array} {stats['used']}",
    )


def result_dict(res: SolveResult) -> dict[str, Any]:
    """A SolveResult as a JSON-ready dict."""
    return jsonable(
        {
            "method": res.method,
            "status": res.status,
            "success": res.success,
            "design": res.design,
            "objective": res.objective,
            "objective_name": res.objective_name,
            "constraints": [
                {
                    "name": c.name,
                    "value": c.value,
                    "bound": c.bound,
                    "sense": c.sense,
                    "satisfied": c.satisfied,
                    "active": c.active,
                    "multiplier": c.multiplier,
                }
                for c in res.constraints
            ],
            "violated": res.violated,
            "message": res.message,
            "iterations": res.iterations,
            "evaluations": res.evaluations,
            "wall_time": res.wall_time,
            "stats": res.stats,
        }
    )

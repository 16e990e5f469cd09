"""A reference global optimiser for checking the NLP: scipy's differential
evolution on the same [`DesignProblem`][optim.problem.design_problem.DesignProblem].

Each generation is one batched evaluation
([`screen`][optim.problem.design_problem.DesignProblem.screen]) of the same objective and
constraints. The band peak is taken on a dense log grid (600 points by
default) during the search, which can only under-estimate the true peak;
the final design is then evaluated exactly (refined band peak), so comparing
the NLP against it is conservative.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution

from optim.problem.design_problem import DesignProblem
from optim.problem.result import SolveResult

__all__ = ["solve_differential_evolution"]


def solve_differential_evolution(
    problem: DesignProblem,
    *,
    seed: int = 0,
    maxiter: int = 300,
    popsize: int = 20,
    tol: float = 1e-10,
    grid_points: int = 600,
) -> SolveResult:
    """Minimise the problem with ``scipy.optimize.differential_evolution``.

    Parameters
    ----------
    problem : DesignProblem
    seed : int
    maxiter, popsize : int
        scipy's generations and population multiplier (``popsize * n_free``
        designs per generation).
    tol : float
        scipy's relative convergence tolerance.
    grid_points : int
        Log grid of the band peak during the search.

    Returns
    -------
    SolveResult
        ``method="differential-evolution"``, ``acceptable`` when the final
        design satisfies every constraint, else ``infeasible``; constraints
        enter as a ``NonlinearConstraint`` (scipy's feasibility rules).
    """
    t0 = time.perf_counter()
    obj = problem.objective
    search = (
        dataclasses.replace(problem, objective=dataclasses.replace(obj, grid_points=grid_points))
        if obj.kind == "band_peak"
        else problem
    )
    last: dict[str, Any] = {}  # "key": bytes, "f" and "G": ndarray
    count = [0]

    def both(U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        U = np.atleast_2d(np.asarray(U, float).T)  # scipy passes (n_free, S)
        key = U.tobytes()
        if last.get("key") is None or last["key"] != key:
            count[0] += len(U)
            f, G = search.screen(U)
            last.update(key=key, f=f, G=G)
        return last["f"], last["G"]

    res = differential_evolution(
        lambda U: both(U)[0],
        [(0.0, 1.0)] * len(problem.free),
        seed=seed,
        maxiter=maxiter,
        popsize=popsize,
        tol=tol,
        polish=False,
        vectorized=True,
        updating="deferred",
        constraints=NonlinearConstraint(lambda U: both(U)[1].T, -np.inf, 0.0),
    )
    x = problem.values(res.x)
    rows = problem.table(x)
    feasible = all(r.satisfied for r in rows)
    return SolveResult(
        method="differential-evolution",
        status="acceptable" if feasible else "infeasible",
        success=feasible,
        design=x,
        objective=problem.design_objective(x),
        objective_name=obj.describe(),
        constraints=rows,
        message=str(res.message),
        iterations=int(res.nit),
        evaluations=count[0],
        wall_time=time.perf_counter() - t0,
        stats={"grid_points": grid_points, "maxiter": maxiter, "popsize": popsize, "seed": seed},
    )

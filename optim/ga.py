"""Genetic-algorithm baseline (pymoo), on the same problem as the NLP.

Same scaled variables, objective and constraints as :mod:`optim.nlp`
(through :class:`~optim.problem.DesignProblem`); pymoo's GA ranks feasible
designs before infeasible ones (feasibility first) and is seeded, so a run
is reproducible.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .errors import InvalidInputError
from .problem import DesignProblem
from .result import SolveResult

__all__ = ["solve_ga"]


def solve_ga(problem: DesignProblem, *, pop_size: int = 40, generations: int = 60,
             seed: int = 0, time_limit: float | None = None, progress: Any = None
             ) -> SolveResult:
    """Minimise the problem's objective with pymoo's GA.

    Parameters
    ----------
    problem : DesignProblem
    pop_size : int
        Population size (>= 4).
    generations : int
        Generations (>= 1).
    seed : int
    time_limit : float, s, optional
        Stop after this wall time.
    progress : callable, optional
        Called with the generation number after each generation.

    Returns
    -------
    SolveResult
        ``optimal`` is never claimed: a GA proves nothing, so a feasible
        best is reported as ``acceptable``; ``infeasible`` (with the
        violated constraints) if no feasible design was met.
        ``stats["history"]`` is the best feasible objective after each
        generation with the cumulative evaluation count.
    """
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize
    from pymoo.termination import get_termination

    if pop_size < 4 or generations < 1:
        raise InvalidInputError(
            f"pop_size, generations: expected >= 4 and >= 1, got {pop_size}, {generations}",
            field="pop_size")
    t0 = time.perf_counter()
    name = problem.objective.describe()
    infeasible = problem.contradiction_result("ga", t0)
    if infeasible is not None:
        return infeasible
    n_g = len(problem.constraint_values(problem.fixed.as_dict()))
    history: list[tuple[int, float | None]] = []
    count = [0]

    class _P(Problem):
        def __init__(self) -> None:
            super().__init__(n_var=len(problem.free), n_obj=1, n_ieq_constr=n_g, xl=0.0, xu=1.0)

        def _evaluate(self, U, out, *args, **kwargs):
            f, G = problem.evaluate(U)
            count[0] += len(U)
            out["F"] = f[:, None]
            out["G"] = G

    def callback(algorithm) -> None:
        opt = algorithm.opt[0]
        feasible = bool(opt.CV[0] <= 0)
        history.append((count[0], float(opt.F[0]) if feasible else None))
        if progress:
            progress(algorithm.n_gen)
        if time_limit is not None and time.perf_counter() - t0 > time_limit:
            algorithm.termination.force_termination = True

    res = minimize(_P(), GA(pop_size=pop_size, eliminate_duplicates=True),
                   get_termination("n_gen", generations), seed=seed, callback=callback,
                   verbose=False)
    wall = time.perf_counter() - t0
    if res.opt is not None and len(res.opt):
        U = np.atleast_2d(res.opt.get("X"))[0]
    else:  # nothing feasible: report the least-violating design
        pop = res.pop
        U = pop.get("X")[int(np.argmin(pop.get("CV").ravel()))]
    x = problem.values(U)
    rows = problem.table(x)
    feasible = all(r.satisfied for r in rows)
    obj = problem.design_objective(x)
    timed_out = time_limit is not None and wall > time_limit
    status = "acceptable" if feasible else ("time_limit" if timed_out else "infeasible")
    violated = [r.name for r in rows if not r.satisfied]
    return SolveResult(
        method="ga", status=status, success=feasible, design=x, objective=obj,
        objective_name=name, constraints=rows,
        message="best feasible design of the final population" if feasible
        else "no feasible design found; violated: " + ", ".join(violated),
        iterations=len(history), evaluations=count[0], wall_time=wall,
        stats={"history": history, "pop_size": pop_size, "generations": generations,
               "generations_run": len(history), "seed": seed,
               "stopped_by": "time_limit" if timed_out else "generations"})

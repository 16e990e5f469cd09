"""A reference global optimiser for checking the NLP: scipy's differential
evolution on the same :class:`~optim.problem.DesignProblem`.

The band peak is taken on a dense log grid (600 points) during the search,
which can only under-estimate the true peak; the final design is then
evaluated exactly (refined band peak), so comparing the NLP against it is
conservative.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution

from .design import Design
from .errors import InvalidInputError
from .problem import PENALTY_OBJECTIVE, DesignProblem
from .response import frequency_grid, frequency_response
from .result import SolveResult

__all__ = ["solve_differential_evolution"]


def solve_differential_evolution(problem: DesignProblem, *, seed: int = 0,
                                 maxiter: int = 300, popsize: int = 20,
                                 tol: float = 1e-10) -> SolveResult:
    """Minimise the problem with ``scipy.optimize.differential_evolution``.

    Constraints enter as a ``NonlinearConstraint`` (scipy's feasibility
    rules). Returns a SolveResult with ``method="differential-evolution"``.
    """
    t0 = time.perf_counter()
    obj = problem.objective
    grid = frequency_grid(obj.band_hz[0], obj.band_hz[1], 600)
    cache: dict[bytes, tuple[float, np.ndarray]] = {}
    count = [0]

    def both(u: np.ndarray) -> tuple[float, np.ndarray]:
        key = np.asarray(u, float).tobytes()
        if key not in cache:
            count[0] += 1
            x = problem.values(u)
            if obj.kind == "at_frequency":
                f, G = problem.evaluate(u[None, :])
                cache[key] = (float(f[0]), G[0])
            else:
                G = problem.constraint_values(x)
                try:
                    p = Design(**x).parameters(problem.preset)
                    m = frequency_response(p, grid).magnitude(obj.dof, obj.reference)
                    cache[key] = (float(m.max()), G)
                except InvalidInputError:
                    cache[key] = (PENALTY_OBJECTIVE, G)
        return cache[key]

    res = differential_evolution(
        lambda u: both(u)[0], [(0.0, 1.0)] * len(problem.free), seed=seed, maxiter=maxiter,
        popsize=popsize, tol=tol, polish=False,
        constraints=NonlinearConstraint(lambda u: both(u)[1], -np.inf, 0.0))
    x = problem.values(res.x)
    rows = problem.table(x)
    feasible = all(r.satisfied for r in rows)
    return SolveResult(
        method="differential-evolution", status="acceptable" if feasible else "infeasible",
        success=feasible, design=x, objective=problem.design_objective(x),
        objective_name=obj.describe(), constraints=rows, message=str(res.message),
        iterations=int(res.nit), evaluations=count[0], wall_time=time.perf_counter() - t0)


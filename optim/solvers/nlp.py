"""The physical design NLP in CasADi, solved by IPOPT with seeded multistart.

Decision variables: the free design variables scaled to [0, 1] over their
bounds, the isolator's equilibrium bar inclination ``alpha`` (the static
equilibrium ``F(alpha) = W`` is an equality constraint, and
``alpha_qzs <= alpha <= alpha0`` keeps it on the stable branch), and for
the band-peak objective an epigraph variable ``s``:

    min s  s.t.  |T(f_i)|^2 <= s  on a log grid over the band (+ refined peaks)

The frequency response is the model's tree recursion in real arithmetic
([`optim.physics.tree`][optim.physics.tree]), one SX function per frequency mapped over the grid;
CasADi differentiates it exactly. After each solve the true band peak of the
solution is refined on the exact model; if it exceeds the epigraph it is
added to the grid and the NLP is re-solved (an exchange method), so the
optimum is the band peak, not a grid artefact.

Global phase. Before IPOPT, a seeded scrambled Sobol sample of the scaled
design space (2,048 designs by default) is evaluated in one batch with the
numpy model ([`screen()`][optim.problem.design_problem.DesignProblem.screen]: the same
objective, for the band peak on its grid, and the shared constraints). The
best feasible designs that lie in *distinct* regions (at least
``separation`` apart in scaled variables, root-mean-square over the free
variables) become starts, followed by seeded Latin-hypercube starts. The
result reports the screening, the origin of every start, every local optimum
and the distinct optima found.

Built once per problem shape (free variables, objective kind, grid size);
bounds, fixed values and frequencies are NLP parameters, so the same solver
serves every start and every request of that shape. Time limits and
cancellation are checked at every IPOPT iteration (an intermediate callback),
so a solve stops within one iteration of its deadline. The multistart, the
exchange method and the result are
[`optim.solvers.multistart.MultistartNLP`][optim.solvers.multistart.MultistartNLP]'s,
shared with the robust NLP; this module builds the design's graph.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from optim.errors import InvalidInputError
from optim.physics.design import DESIGN_VARIABLES, Design
from optim.physics.model import SystemParameters
from optim.problem.constraints import ConstraintRow, normalised_constraints
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import COMFORT_KINDS
from optim.problem.result import SolveResult
from optim.solvers.multistart import (
    DEFAULT_SEPARATION,
    REFINE_SLOTS,
    MultistartNLP,
    casadi_namespace,
    missed_peak,
    start_angle,
)

__all__ = [
    "DEFAULT_SCREENING",
    "DEFAULT_BASINS",
    "DEFAULT_STARTS",
    "DEFAULT_SEPARATION",
    "DesignNLP",
    "solve_nlp",
]

#: Designs screened by the global phase (a scrambled Sobol sample; rounded up
#: to a power of two).
DEFAULT_SCREENING = 2048
#: Distinct screened basins started from.
DEFAULT_BASINS = 4
#: Seeded Latin-hypercube starts after the screened ones.
DEFAULT_STARTS = 2

# Rows of the constraint vector g: the static equilibrium, the two branch
# bounds on alpha, then the shared design constraints, then the epigraph.
_G_SHARED = 3


class DesignNLP(MultistartNLP):
    """The CasADi/IPOPT design NLP of a
    [`DesignProblem`][optim.problem.design_problem.DesignProblem].

    Built as [`MultistartNLP`][optim.solvers.multistart.MultistartNLP] says (``problem``,
    ``ipopt_options``); IPOPT's tolerance is 1e-10 and a solve stops after 1,000
    iterations unless ``ipopt_options`` say otherwise.

    Examples
    --------
    >>> from optim import get_preset
    >>> from optim.problem.design_problem import DesignProblem
    >>> nlp = DesignNLP(DesignProblem(preset=get_preset("study-calibrated"),
    ...                 free=("spring_stiffness",)))
    >>> nlp.solve(starts=1, basins=1).status
    'optimal'
    """

    problem: DesignProblem
    method = "nlp"
    ipopt_defaults = dict(tol=1e-10, constr_viol_tol=1e-10, acceptable_tol=1e-7, max_iter=1000)
    tolerance = 1e-8
    tie_rtol = 1e-9
    report_iteration_limit = True

    # -- construction -----------------------------------------------------------
    def _build(self) -> None:
        ca, pb = self.ca, self.problem
        obj = pb.objective
        band = obj.kind == "band_peak"
        comfort = obj.kind in COMFORT_KINDS
        n_freq = (
            (int(obj.grid_points) + REFINE_SLOTS)
            if band
            else obj.quadrature()[0].size
            if comfort
            else 1
        )
        self._comfort, self._band = comfort, band
        self._nf, self._n_alpha, self._n_epigraph, self._n_eq = len(pb.free), 1, int(band), 1

        # per-frequency |T|^2 as an SX function of (x7, alpha, f)
        r = self.sx_response(pb.preset, obj)
        mag2 = ca.Function("mag2", [r.x, r.alpha, r.f], [r.mag2])

        # the NLP over MX
        d = self.mx_design()
        alpha = ca.MX.sym("alpha")
        s = ca.MX.sym("s")
        p_f = ca.MX.sym("freq", n_freq)
        p_c = ca.MX.sym("quad", n_freq if comfort else 0)
        mags = mag2.map(n_freq)(ca.repmat(d.x7, 1, n_freq), ca.repmat(alpha, 1, n_freq), p_f.T).T
        g_head = ca.vertcat(d.equilibrium(alpha, pb.load_per_isolator), *d.branch(alpha))
        xp = casadi_namespace()
        g_shared = ca.vertcat(*normalised_constraints(d.xd, alpha, pb.preset, pb.settings, xp))
        self._n_shared = int(g_shared.shape[0])
        if band:
            x = ca.vertcat(d.u, alpha, s)
            f = s
            g = ca.vertcat(g_head, g_shared, mags - s)
        else:
            x = ca.vertcat(d.u, alpha)
            f = ca.dot(p_c, mags) if comfort else mags[0]  # comfort: a_w^2
            g = ca.vertcat(g_head, g_shared)
        p = ca.vertcat(d.lo, d.hi, d.fixed, p_f, p_c)
        self.ipopt("design_nlp", x, f, g, p)
        self._objective_fn = ca.Function("objective", [d.u, alpha, p], [mags[0]])
        self._grad_fn = ca.Function(
            "grad", [d.u, alpha, p], [ca.gradient(mags[0], d.u), ca.gradient(mags[0], alpha)]
        )

    # -- evaluation helpers -------------------------------------------------------
    def _pvec(self, slots: list[float]) -> np.ndarray:
        pb = self.problem
        fixed = np.array([pb.fixed.as_dict()[n] for n in DESIGN_VARIABLES])
        quad = np.zeros(0)
        if self._band:
            grid = pb.objective.grid()
            extra = list(slots[-REFINE_SLOTS:])
            extra += [grid[len(grid) // 2]] * (REFINE_SLOTS - len(extra))
            freqs = np.concatenate([grid, extra])
        elif self._comfort:
            freqs, quad = pb.objective.quadrature()
        else:
            freqs = np.array([pb.objective.frequency_hz])
        return np.concatenate([pb.lower, pb.upper, fixed, freqs, quad])

    def gradient(self, u: np.ndarray, alpha: float) -> tuple[float, np.ndarray, float]:
        """``|T|^2`` at the objective's first frequency and its exact gradient
        with respect to the scaled variables and ``alpha`` (for checks)."""
        p = self._pvec([])
        val = float(self._objective_fn(u, alpha, p))
        gu, ga = self._grad_fn(u, alpha, p)
        return val, np.array(gu).ravel(), float(ga)

    def objective_squared(self, u: np.ndarray, alpha: float) -> float:
        """``|T|^2`` at the objective's first frequency (for checks)."""
        return float(self._objective_fn(u, alpha, self._pvec([])))

    def start_alpha(self, u: np.ndarray) -> float:
        """The starting equilibrium angle of scaled design ``u``, rad
        ([`optim.solvers.multistart.start_angle()`][optim.solvers.multistart.start_angle])."""
        return start_angle(self.problem, self.problem.values(u))

    # -- one local solve --------------------------------------------------------
    def _x0(self, u0: np.ndarray) -> list[float]:
        pb = self.problem
        x0 = list(u0) + [self.start_alpha(u0)]
        if self._band:
            fv = pb.design_objective(pb.values(u0))
            x0.append((fv if fv is not None else 10.0) ** 2)
        return x0

    def _missed_peaks(self, xs: np.ndarray) -> tuple[list[float], int]:
        params = self._params_of(xs)
        if params is None:
            return [], 0
        peak = missed_peak(params, self.problem.objective, xs[-1])
        return ([], 0) if peak is None else ([peak], 1)

    def _params_of(self, xs: np.ndarray) -> SystemParameters | None:
        try:
            return Design(
                **self.problem.values(np.clip(xs[: len(self.problem.free)], 0, 1))
            ).parameters(self.problem.preset)
        except InvalidInputError:
            return None

    def _rows(self, x: dict[str, float], lam: np.ndarray | None = None) -> list[ConstraintRow]:
        if lam is None:
            return self.problem.table(x)
        shared = lam[_G_SHARED : _G_SHARED + self._n_shared]
        return self.problem.table(x, [float(v) for v in shared])

    # -- the multistart -----------------------------------------------------------
    def solve(
        self,
        starts: int = DEFAULT_STARTS,
        seed: int = 0,
        time_limit: float | None = None,
        initial: np.ndarray | None = None,
        progress: Callable[[int], None] | None = None,
        *,
        screening: int = DEFAULT_SCREENING,
        basins: int = DEFAULT_BASINS,
        separation: float = DEFAULT_SEPARATION,
        should_stop: Callable[[], bool] | None = None,
        waited: float = 0.0,
    ) -> SolveResult:
        """Global phase, then IPOPT from each start; the best feasible optimum.

        Parameters
        ----------
        starts : int
            Seeded Latin-hypercube starts after the screened ones (>= 0).
        seed : int
            Seed of the screening sample and of the hypercube.
        time_limit : float, s, optional
            Wall-clock budget of the whole solve (screening, every start and
            the ``waited`` time), checked at every IPOPT iteration.
        initial : ndarray, optional
            A scaled start tried first (e.g. the study's design).
        progress : callable, optional
            Called with the number of finished starts.
        screening : int
            Designs screened by the global phase (0: none), rounded up to a
            power of two.
        basins : int
            Distinct screened designs started from (>= 0).
        separation : float
            Smallest root-mean-square distance between screened starts, in
            scaled variables.
        should_stop : callable, optional
            Polled at every IPOPT iteration; True stops the solve with status
            ``cancelled``.
        waited : float, s
            Time already spent waiting for this solver (counted against
            ``time_limit`` and reported).

        Returns
        -------
        SolveResult
            ``status`` from IPOPT's return status of the best start;
            ``infeasible`` (or ``max_iterations`` when the least-violating
            start ran out of iterations) with the violated constraints if no
            start is feasible; ``time_limit`` or ``cancelled`` (``success``
            False, the best design so far) when the run was stopped. ``stats``
            always has the same keys: the screening, every start with its
            origin, the distinct optima
            ([`empty_stats()`][optim.solvers.multistart.MultistartNLP.empty_stats]).
        """
        return self.multistart(
            *(starts, basins, screening, seed, time_limit, initial, progress, should_stop),
            separation=separation,
            waited=waited,
        )


_CACHE: dict[Any, tuple[DesignNLP, threading.Lock]] = {}
_CACHE_LOCK = threading.Lock()
_CACHE_SIZE = 16


def solve_nlp(
    problem: DesignProblem,
    *,
    starts: int = DEFAULT_STARTS,
    basins: int = DEFAULT_BASINS,
    screening: int = DEFAULT_SCREENING,
    seed: int = 0,
    time_limit: float | None = None,
    ipopt_options: dict[str, Any] | None = None,
    progress: Callable[[int], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> SolveResult:
    """Solve the NLP of ``problem``: global phase, then seeded multistart.

    See [`DesignNLP.solve()`][optim.solvers.nlp.DesignNLP.solve] for the parameters. Solvers are
    cached per
    problem shape (preset, objective, constraint settings, free variables,
    IPOPT options): bounds and fixed values are NLP parameters, so a cached
    solver serves any of them. A lock serialises concurrent solves of one
    cached solver; the time spent waiting for it counts against
    ``time_limit`` and is reported as ``stats["lock_wait"]``.
    """
    t0 = time.perf_counter()
    opts = dict(ipopt_options or {})
    key = (
        problem.preset,
        problem.objective,
        problem.settings,
        problem.free,
        tuple(sorted(opts.items())),
    )
    with _CACHE_LOCK:
        entry = _CACHE.get(key)
        if entry is None:
            if len(_CACHE) >= _CACHE_SIZE:
                _CACHE.pop(next(iter(_CACHE)))
            entry = _CACHE[key] = (DesignNLP(problem, opts), threading.Lock())
    nlp, lock = entry
    if time_limit is None:
        lock.acquire()
    elif not lock.acquire(timeout=max(float(time_limit) - (time.perf_counter() - t0), 0.0)):
        waited = time.perf_counter() - t0
        name = problem.objective.describe()
        return SolveResult(
            method="nlp",
            status="time_limit",
            success=False,
            design=None,
            objective=None,
            objective_name=name,
            message="time limit reached waiting for the solver",
            wall_time=waited,
            stats=DesignNLP.empty_stats(stopped_by="time_limit", waited=waited),
        )
    try:
        waited = time.perf_counter() - t0
        nlp.problem = problem
        return nlp.solve(
            starts=starts,
            seed=seed,
            time_limit=time_limit,
            progress=progress,
            screening=screening,
            basins=basins,
            should_stop=should_stop,
            waited=waited,
        )
    finally:
        lock.release()

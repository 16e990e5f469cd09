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
numpy model ([`screen`][optim.problem.design_problem.DesignProblem.screen]: the same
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
so a solve stops within one iteration of its deadline.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, cast

import numpy as np

from optim.doe.designs import latin_hypercube
from optim.errors import InvalidInputError, SolverError
from optim.physics.design import DESIGN_VARIABLES, Design, component_parameters
from optim.physics.isolator import qzs_angle, rhombus_force
from optim.physics.model import DOF_NAMES, FLOOR_DOF, SystemParameters
from optim.physics.response import band_peak
from optim.physics.tree import Cx, ratios
from optim.problem.constraints import normalised_constraints
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import COMFORT_KINDS
from optim.problem.result import SolveResult

__all__ = [
    "call_ipopt",
    "run_starts",
    "distinct_optima",
    "IPOPT_STATUS",
    "DEFAULT_SCREENING",
    "DEFAULT_BASINS",
    "DEFAULT_STARTS",
    "DesignNLP",
    "solve_nlp",
    "distinct_starts",
    "casadi_namespace",
    "converged",
    "start_records",
    "START_FIELDS",
    "stop_callback",
]

#: IPOPT return status -> SolveResult status.
IPOPT_STATUS = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "acceptable",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "max_iterations",
    "Maximum_CpuTime_Exceeded": "time_limit",
    "Maximum_WallTime_Exceeded": "time_limit",
}

#: Designs screened by the global phase (a scrambled Sobol sample; rounded up
#: to a power of two).
DEFAULT_SCREENING = 2048
#: Distinct screened basins started from.
DEFAULT_BASINS = 4
#: Seeded Latin-hypercube starts after the screened ones.
DEFAULT_STARTS = 2
#: Smallest root-mean-square distance, in scaled variables, between two
#: screened starts.
DEFAULT_SEPARATION = 0.15

_REFINE_SLOTS = 8
# Rows of the constraint vector g: the static equilibrium, the two branch
# bounds on alpha, then the shared design constraints, then the epigraph.
_G_EQUILIBRIUM = 0
_G_BRANCH = slice(1, 3)
_G_SHARED = 3


def casadi_namespace() -> SimpleNamespace:
    """CasADi's elementary functions under the names of
    [`optim.numerics.NUMPY`][optim.numerics.NUMPY]."""
    import casadi as ca

    return SimpleNamespace(
        sin=ca.sin,
        cos=ca.cos,
        tan=ca.tan,
        acos=ca.acos,
        asin=ca.asin,
        sqrt=ca.sqrt,
        cbrt=lambda x: x ** (1.0 / 3.0),
    )


@dataclass(frozen=True, slots=True)
class _Start:
    origin: str
    status: str
    objective: float | None
    u: np.ndarray
    alpha: float
    violation: float
    iterations: int
    evaluations: int
    message: str
    lam_g: np.ndarray | None
    wall_time: float


#: What ``stats["starts"]`` reports of each start, in this order.
START_FIELDS = (
    "origin",
    "objective",
    "status",
    "violation",
    "iterations",
    "evaluations",
    "wall_time",
)


def converged(results: Sequence[Any], tolerance: float) -> list[Any]:
    """The starts that count as local optima: IPOPT converged (``optimal`` or
    ``acceptable``), every constraint holds within ``tolerance`` and the objective
    exists; in start order."""
    return [
        r
        for r in results
        if r.status in ("optimal", "acceptable")
        and r.violation <= tolerance
        and r.objective is not None
    ]


def start_records(results: Sequence[Any]) -> list[dict[str, Any]]:
    """Each start's origin, local optimum and cost
    ([`START_FIELDS`][optim.solvers.nlp.START_FIELDS]), the ``stats["starts"]`` of the design NLP
    and of the robust NLP."""
    return [{k: getattr(r, k) for k in START_FIELDS} for r in results]


def stop_callback(ca: Any, nx: int, ng: int, np_: int) -> Any:
    """An IPOPT intermediate callback that stops the solve when its
    ``should_stop`` returns True (deadline passed or job cancelled)."""

    class _StopCallback(ca.Callback):
        def __init__(self) -> None:
            ca.Callback.__init__(self)
            self.should_stop: Callable[[], bool] | None = None
            self.construct("seatopt_stop", {})

        def get_n_in(self) -> int:
            return ca.nlpsol_n_out()

        def get_n_out(self) -> int:
            return 1

        def get_name_in(self, i: int) -> str:
            return ca.nlpsol_out(i)

        def get_name_out(self, i: int) -> str:
            return "stop"

        def get_sparsity_in(self, i: int) -> Any:
            sizes = {"f": 1, "x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "lam_p": np_}
            n = sizes.get(ca.nlpsol_out(i))
            return ca.Sparsity.dense(n, 1) if n else ca.Sparsity(0, 0)

        def eval(self, arg: Any) -> list[int]:
            return [1 if self.should_stop is not None and self.should_stop() else 0]

    return _StopCallback()


def distinct_starts(
    S: np.ndarray, f: np.ndarray, G: np.ndarray, basins: int, separation: float = DEFAULT_SEPARATION
) -> tuple[list[int], dict[str, Any]]:
    """Indices of the best feasible screened designs at least ``separation`` apart (root-mean-square
    distance in scaled variables), best first; the least-violating ones when none is feasible. The
    start selection of the global phase, shared by [`DesignNLP`][optim.solvers.nlp.DesignNLP] and
    [`optim.robust.nlp`][optim.robust.nlp].

    Parameters
    ----------
    S : ndarray, shape (n, n_free)
        Scaled designs.
    f : ndarray, shape (n,)
        Their objective.
    G : ndarray, shape (n, m)
        Their normalised constraints (``g <= 0``).
    basins : int
    separation : float

    Returns
    -------
    chosen : list of int
    info : dict
        ``size``, ``feasible``, ``selected``, ``best``, ``separation``.
    """
    violation = np.maximum(G, 0.0).max(axis=1) if G.size else np.zeros(len(S))
    feasible = violation <= 0.0
    # rank: feasible by objective, then infeasible by violation; index breaks ties
    key = np.where(feasible, f, np.inf)
    order = (
        np.lexsort((np.arange(len(S)), violation, key))
        if feasible.any()
        else np.lexsort((np.arange(len(S)), violation))
    )
    chosen: list[int] = []
    for i in order:
        if len(chosen) >= basins:
            break
        if feasible.any() and not feasible[i]:
            break
        if all(np.sqrt(np.mean((S[i] - S[j]) ** 2)) >= separation for j in chosen):
            chosen.append(int(i))
    info = {
        "size": int(len(S)),
        "feasible": int(feasible.sum()),
        "selected": len(chosen),
        "best": float(f[chosen[0]]) if chosen and feasible[chosen[0]] else None,
        "separation": float(separation),
    }
    return chosen, info


def call_ipopt(
    solver: Any, kw: dict[str, Any], stopped: list[str]
) -> tuple[Any, int, int, str, str]:
    """One IPOPT solve: the solution, its iterations and model evaluations
    (calls of f, grad f, g and jac g), the mapped status and IPOPT's message.

    ``stopped`` holds why the stop callback ended the solve, if it did.

    Raises
    ------
    SolverError
        On a CasADi/IPOPT breakdown.
    """
    try:
        sol = solver(**kw)
    except RuntimeError as exc:  # a CasADi/IPOPT breakdown
        raise SolverError(f"IPOPT failed: {exc}") from exc
    st = solver.stats()
    evals = sum(
        int(st.get(k, 0))
        for k in ("n_call_nlp_f", "n_call_nlp_grad_f", "n_call_nlp_g", "n_call_nlp_jac_g")
    )
    ret = st.get("return_status", "")
    status = (
        stopped[-1] if ret == "User_Requested_Stop" and stopped else IPOPT_STATUS.get(ret, "failed")
    )
    return sol, int(st.get("iter_count", 0)), evals, status, ret


def run_starts(
    plan: list[tuple[str, np.ndarray]],
    solve_one: Callable[[str, np.ndarray], Any],
    deadline: float | None,
    should_stop: Callable[[], bool] | None,
    progress: Callable[[int], None] | None,
) -> tuple[list[Any], str]:
    """Solve from each planned start until done, cancelled or out of time.

    Returns the local results (objects with a ``status``) and what stopped the
    loop: ``starts``, ``cancelled`` or ``time_limit``.
    """
    results: list[Any] = []
    for i, (origin, u0) in enumerate(plan):
        if should_stop is not None and should_stop():
            return results, "cancelled"
        if deadline is not None and time.perf_counter() >= deadline:
            return results, "time_limit"
        r = solve_one(origin, u0)
        results.append(r)
        if progress:
            progress(i + 1)
        if r.status in ("time_limit", "cancelled"):
            return results, r.status
    return results, "starts"


def distinct_optima(objectives: list[float], rtol: float = 1e-6) -> list[dict[str, Any]]:
    """Local optima grouped by value (equal to ``rtol`` relative are one), best
    first, each with how many starts ended there."""
    distinct: list[dict[str, Any]] = []
    for v in sorted(objectives):
        if distinct and abs(v - distinct[-1]["objective"]) <= rtol * max(abs(v), 1e-12):
            distinct[-1]["count"] += 1
        else:
            distinct.append({"objective": v, "count": 1})
    return distinct


class DesignNLP:
    """The CasADi/IPOPT design NLP of a
    [`DesignProblem`][optim.problem.design_problem.DesignProblem].

    Parameters
    ----------
    problem : DesignProblem
    ipopt_options : dict, optional
        Overrides of the IPOPT options (silent, limited-memory Hessian,
        tolerance 1e-10 by default).

    Examples
    --------
    >>> from optim import get_preset
    >>> from optim.problem.design_problem import DesignProblem
    >>> nlp = DesignNLP(DesignProblem(preset=get_preset("study-calibrated"),
    ...                 free=("spring_stiffness",)))
    >>> nlp.solve(starts=1, basins=1).status
    'optimal'
    """

    def __init__(self, problem: DesignProblem, ipopt_options: dict[str, Any] | None = None) -> None:
        import casadi as ca

        self.problem = problem
        self.ca = ca
        self._options = ipopt_options or {}
        self._build()

    # -- construction -----------------------------------------------------------
    def _build(self) -> None:
        ca, pb = self.ca, self.problem
        xp = casadi_namespace()
        nf = len(pb.free)
        obj = pb.objective
        band = obj.kind == "band_peak"
        comfort = obj.kind in COMFORT_KINDS
        n_freq = (
            (int(obj.grid_points) + _REFINE_SLOTS)
            if band
            else obj.quadrature()[0].size
            if comfort
            else 1
        )
        self._n_freq = n_freq
        self._comfort = comfort

        # per-frequency |T|^2 as an SX function of (x7, alpha, f)
        xs = ca.SX.sym("x", 7)
        a_s = ca.SX.sym("alpha")
        f_s = ca.SX.sym("f")
        P = self._parameters(
            dict(zip(DESIGN_VARIABLES, [xs[i] for i in range(7)], strict=True)), a_s, xp
        )
        z = ratios(P, 2 * math.pi * f_s, pb.preset.parameters.coupling, Cx)
        mag2 = z[DOF_NAMES.index(obj.dof)].abs2()
        if obj.reference == "floor":
            mag2 = mag2 / z[FLOOR_DOF].abs2()
        self._mag2 = ca.Function("mag2", [xs, a_s, f_s], [mag2])

        # the NLP over MX
        u = ca.MX.sym("u", nf)
        alpha = ca.MX.sym("alpha")
        s = ca.MX.sym("s")
        p_lo = ca.MX.sym("lo", nf)
        p_hi = ca.MX.sym("hi", nf)
        p_fix = ca.MX.sym("fixed", 7)
        p_f = ca.MX.sym("freq", n_freq)
        p_c = ca.MX.sym("quad", n_freq if comfort else 0)
        xfree = p_lo + u * (p_hi - p_lo)
        x7 = [
            xfree[pb.free.index(n)] if n in pb.free else p_fix[i]
            for i, n in enumerate(DESIGN_VARIABLES)
        ]
        xd = dict(zip(DESIGN_VARIABLES, x7, strict=True))
        x7v = ca.vertcat(*x7)
        mags = self._mag2.map(n_freq)(
            ca.repmat(x7v, 1, n_freq), ca.repmat(alpha, 1, n_freq), p_f.T
        ).T
        a0 = xd["theta_deg"] * (math.pi / 360.0)
        load = pb.load_per_isolator
        g_eq = (
            rhombus_force(alpha, a0, xd["bar_length"], xd["spring_stiffness"], xp) - load
        ) / load
        aq = qzs_angle(a0, xp)
        g_branch = ca.vertcat(aq - alpha, alpha - a0)
        g_shared = ca.vertcat(*normalised_constraints(xd, alpha, pb.preset, pb.settings, xp))
        self._n_shared = int(g_shared.shape[0])
        if band:
            x = ca.vertcat(u, alpha, s)
            f = s
            g = ca.vertcat(g_eq, g_branch, g_shared, mags - s)
        elif comfort:
            x = ca.vertcat(u, alpha)
            f = ca.dot(p_c, mags)  # a_w^2
            g = ca.vertcat(g_eq, g_branch, g_shared)
        else:
            x = ca.vertcat(u, alpha)
            f = mags[0]
            g = ca.vertcat(g_eq, g_branch, g_shared)
        self._ng = int(g.shape[0])
        self._band = band
        p = ca.vertcat(p_lo, p_hi, p_fix, p_f, p_c)
        self._stop = stop_callback(ca, int(x.shape[0]), self._ng, int(p.shape[0]))
        opts = {
            "print_time": False,
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "ipopt.hessian_approximation": "limited-memory",
            "ipopt.tol": 1e-10,
            "ipopt.constr_viol_tol": 1e-10,
            "ipopt.acceptable_tol": 1e-7,
            "ipopt.max_iter": 1000,
            "iteration_callback": self._stop,
        }
        for k, v in self._options.items():
            opts[k if k.startswith(("ipopt.", "print_time")) else f"ipopt.{k}"] = v
        self._solver = ca.nlpsol("design_nlp", "ipopt", {"x": x, "f": f, "g": g, "p": p}, opts)
        self._objective_fn = ca.Function("objective", [u, alpha, p], [mags[0]])
        self._x_sym, self._p_sym = x, p
        self._grad_fn = ca.Function(
            "grad", [u, alpha, p], [ca.gradient(mags[0], u), ca.gradient(mags[0], alpha)]
        )

    def _parameters(self, xd: dict[str, Any], alpha: Any, xp: Any) -> dict[str, Any]:
        """7-DOF parameters with k1, c1, k2c, c2c as expressions of the design
        ([`optim.physics.design.component_parameters`][optim.physics.design.component_parameters],
        the numpy path's own)."""
        pre = self.problem.preset
        P = {n: getattr(pre.parameters, n) for n in SystemParameters.numeric_fields()}
        P.update(component_parameters(xd, alpha, pre, xp))
        return P

    # -- evaluation helpers -------------------------------------------------------
    def _pvec(self, extra_freqs: list[float]) -> np.ndarray:
        pb = self.problem
        fixed = np.array([pb.fixed.as_dict()[n] for n in DESIGN_VARIABLES])
        quad = np.zeros(0)
        if self._band:
            grid = pb.objective.grid()
            slots = list(extra_freqs[-_REFINE_SLOTS:])
            slots += [grid[len(grid) // 2]] * (_REFINE_SLOTS - len(slots))
            freqs = np.concatenate([grid, slots])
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

    # -- the global phase -----------------------------------------------------------
    def screened_starts(
        self, size: int, basins: int, seed: int, separation: float = DEFAULT_SEPARATION
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts from a screened space-filling sample.

        Evaluates a scrambled Sobol sample (``size`` rounded up to a power of two, seeded) with
        [`DesignProblem.screen`][optim.problem.design_problem.DesignProblem.screen] and keeps the
        best feasible designs at least ``separation`` apart (root-mean-square distance in scaled
        variables), best first. Without a feasible design the least-violating ones are kept instead.

        Returns
        -------
        U : ndarray, shape (m, n_free), m <= basins
        info : dict
            ``size``, ``feasible``, ``selected``, ``best`` (screened objective
            of the first start), ``separation``, ``wall_time`` (s).
        """
        from scipy.stats import qmc

        t0 = time.perf_counter()
        nf = len(self.problem.free)
        m = max(int(math.ceil(math.log2(max(size, 2)))), 1)
        S = qmc.Sobol(d=nf, scramble=True, seed=seed).random_base2(m)
        f, G = self.problem.screen(S)
        chosen, info = distinct_starts(S, f, G, basins, separation)
        info["wall_time"] = time.perf_counter() - t0
        return S[chosen], info

    # -- solving ----------------------------------------------------------------
    def _start_alpha(self, u: np.ndarray) -> float:
        x = self.problem.values(u)
        a = self.problem.equilibrium_angle(x)
        a0 = math.radians(x["theta_deg"]) / 2
        if not np.isfinite(a):
            a = 0.5 * (float(qzs_angle(a0)) + a0)
        return float(a)

    def _solve_one(
        self,
        u0: np.ndarray,
        origin: str,
        deadline: float | None,
        should_stop: Callable[[], bool] | None,
    ) -> _Start:
        pb = self.problem
        t_start = time.perf_counter()
        alpha0 = self._start_alpha(u0)
        extra: list[float] = []
        x0 = list(u0) + [alpha0]
        if self._band:
            x = pb.values(u0)
            fv = pb.design_objective(x)
            x0.append((fv if fv is not None else 10.0) ** 2)
        lbx = [0.0] * len(pb.free) + [1e-4] + ([0.0] if self._band else [])
        ubx = [1.0] * len(pb.free) + [math.pi / 2 - 1e-4] + ([math.inf] if self._band else [])
        lbg = [0.0] + [-math.inf] * (self._ng - 1)
        ubg = [0.0] * self._ng
        iters = evals = 0
        lam = None
        status, message = "failed", ""
        stopped: list[str] = []

        def stop() -> bool:
            if should_stop is not None and should_stop():
                stopped.append("cancelled")
                return True
            if deadline is not None and time.perf_counter() >= deadline:
                stopped.append("time_limit")
                return True
            return False

        self._stop.should_stop = stop
        try:
            for _ in range(_REFINE_SLOTS + 1):
                kw = dict(x0=x0, p=self._pvec(extra), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
                if lam is not None:
                    kw["lam_g0"] = lam
                if stop():
                    status = stopped[-1]
                    message = (
                        "cancelled"
                        if status == "cancelled"
                        else "time limit reached before the solve"
                    )
                    break
                sol, it, ev, status, message = call_ipopt(self._solver, kw, stopped)
                iters += it
                evals += ev
                xs = np.array(sol["x"]).ravel()
                lam = np.array(sol["lam_g"]).ravel()
                x0 = list(xs)
                if not self._band or status not in ("optimal", "acceptable"):
                    break
                # exchange: refine the true band peak and add it if the grid missed it
                params = self._params_of(xs)
                if params is None:
                    break
                pk = band_peak(
                    params,
                    pb.objective.dof,
                    pb.objective.reference,
                    pb.objective.band_hz,
                    points=max(pb.objective.grid_points, 400),
                )
                if pk.magnitude**2 <= xs[-1] * (1 + 1e-8) + 1e-14:
                    break
                extra.append(pk.frequency_hz)
                evals += 1
        finally:
            self._stop.should_stop = None
        xs = np.array(x0)
        u = np.clip(xs[: len(pb.free)], 0.0, 1.0)
        x = pb.values(u)
        objective = pb.design_objective(x)
        rows = pb.table(x)
        violation = max((r.violation for r in rows), default=0.0)
        return _Start(
            origin=origin,
            status=status,
            objective=objective,
            u=u,
            alpha=float(xs[len(pb.free)]),
            violation=violation,
            iterations=iters,
            evaluations=evals,
            message=message,
            lam_g=lam,
            wall_time=time.perf_counter() - t_start,
        )

    def _params_of(self, xs: np.ndarray) -> SystemParameters | None:
        try:
            return Design(
                **self.problem.values(np.clip(xs[: len(self.problem.free)], 0, 1))
            ).parameters(self.problem.preset)
        except InvalidInputError:
            return None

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
            ``infeasible`` with the violated constraints if no start is
            feasible; ``time_limit`` or ``cancelled`` (``success`` False, the
            best design so far) when the run was stopped. ``stats`` always has the same keys: the
            screening, every start with its origin, the distinct optima.
        """
        pb = self.problem
        for name, v, low in (
            ("starts", starts, 0),
            ("basins", basins, 0),
            ("screening", screening, 0),
        ):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
                raise InvalidInputError(
                    f"{name}: expected an integer >= {low}, got {v!r}", field=name
                )
        if starts + (basins if screening > 0 else 0) + (initial is not None) < 1:
            raise InvalidInputError(
                "starts: expected at least one start (starts + basins >= 1 with screening > 0)",
                field="starts",
            )
        t0 = time.perf_counter()
        name = pb.objective.describe()
        infeasible = pb.contradiction_result("nlp", t0)
        if infeasible is not None:
            return infeasible
        deadline = None if time_limit is None else t0 + float(time_limit) - waited
        # -- global phase, then hypercube starts
        screen_info: dict[str, Any] = {
            "size": 0,
            "feasible": 0,
            "selected": 0,
            "best": None,
            "separation": float(separation),
            "wall_time": 0.0,
        }
        U_s = np.zeros((0, len(pb.free)))
        if screening > 0 and basins > 0:
            U_s, screen_info = self.screened_starts(screening, basins, seed, separation)
        U_h = (latin_hypercube(len(pb.free), max(starts, 2), seed) + 1.0) / 2.0
        U_h = U_h[:starts]
        plan: list[tuple[str, np.ndarray]] = []
        if initial is not None:
            plan.append(("initial", np.clip(np.asarray(initial, float), 0, 1)))
        plan += [("screening", u) for u in U_s] + [("hypercube", u) for u in U_h]
        results, stopped_by = run_starts(
            plan,
            lambda origin, u0: self._solve_one(u0, origin, deadline, should_stop),
            deadline,
            should_stop,
            progress,
        )
        wall = time.perf_counter() - t0
        ok = converged(results, 1e-8)
        stats = self._stats(results, ok, screen_info, plan, stopped_by, waited)
        total_it = sum(r.iterations for r in results)
        total_ev = sum(r.evaluations for r in results) + int(screen_info["size"])
        if ok:
            # the first start (in plan order) within 1e-9 of the best value, so
            # that rounding between machines cannot pick another of equal optima
            values = [cast(float, r.objective) for r in ok]  # ok: objective is not None
            lowest = min(values)
            best = next(
                r
                for r, v in zip(ok, values, strict=True)
                if v <= lowest + 1e-9 * max(abs(lowest), 1e-12)
            )
            x = pb.values(best.u)
            rows = pb.table(x, self._multipliers(best.lam_g))
            stats["evaluations_to_best"] = int(screen_info["size"]) + sum(
                r.evaluations for r in results[: results.index(best) + 1]
            )
            stopped = stopped_by != "starts"
            return SolveResult(
                method="nlp",
                status=stopped_by if stopped else best.status,
                success=not stopped,
                design=x,
                objective=best.objective,
                objective_name=name,
                constraints=rows,
                message=(
                    f"stopped ({stopped_by}) after {len(results)} of {len(plan)} starts; "
                    f"best feasible optimum so far ({best.message})"
                    if stopped
                    else best.message
                ),
                iterations=total_it,
                evaluations=total_ev,
                wall_time=wall,
                stats=stats,
            )
        if not results:
            return SolveResult(
                method="nlp",
                status=stopped_by if stopped_by != "starts" else "failed",
                success=False,
                design=None,
                objective=None,
                objective_name=name,
                message=f"stopped ({stopped_by}) before the first start",
                evaluations=total_ev,
                wall_time=wall,
                stats=stats,
            )
        least = min(results, key=lambda r: r.violation)
        x = pb.values(least.u)
        rows = pb.table(x)
        status = (
            stopped_by
            if stopped_by != "starts"
            else least.status
            if least.status == "max_iterations"
            else "infeasible"
        )
        violated = [r.name for r in rows if not r.satisfied]
        stats["violated"] = violated
        return SolveResult(
            method="nlp",
            status=status,
            success=False,
            design=x,
            objective=least.objective,
            objective_name=name,
            constraints=rows,
            message=f"no feasible optimum ({least.message}); violated: {', '.join(violated)}",
            iterations=total_it,
            evaluations=total_ev,
            wall_time=wall,
            stats=stats,
        )

    @staticmethod
    def _stats(
        results: list[_Start],
        ok: list[_Start],
        screen_info: dict[str, Any],
        plan: list[tuple[str, np.ndarray]],
        stopped_by: str,
        waited: float,
    ) -> dict[str, Any]:
        """The NLP's diagnostics, the same keys on every path."""
        objs = sorted(r.objective for r in ok if r.objective is not None)
        distinct = distinct_optima(objs)
        return {
            "screening": screen_info,
            "starts": start_records(results),
            "starts_planned": {
                o: sum(1 for p, _ in plan if p == o) for o in ("initial", "screening", "hypercube")
            },
            "feasible_starts": len(ok),
            "distinct_optima": distinct,
            "spread": (
                {"best": objs[0], "median": float(np.median(objs)), "worst": objs[-1]}
                if objs
                else None
            ),
            "stopped_by": stopped_by,
            "lock_wait": float(waited),
            "evaluations_to_best": None,
            "violated": [],
        }

    def _multipliers(self, lam: np.ndarray | None) -> list[float] | None:
        if lam is None:
            return None
        return [float(v) for v in lam[_G_SHARED : _G_SHARED + self._n_shared]]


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

    See [`DesignNLP.solve`][optim.solvers.nlp.DesignNLP.solve] for the parameters. Solvers are
    cached per problem shape (preset, objective, constraint settings, free variables, IPOPT
    options): bounds and fixed values are NLP parameters, so a cached solver serves any of them. A
    lock serialises concurrent solves of one cached solver; the time spent waiting for it counts
    against ``time_limit`` and is reported as ``stats["lock_wait"]``."""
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
            stats=DesignNLP._stats(
                [],
                [],
                {
                    "size": 0,
                    "feasible": 0,
                    "selected": 0,
                    "best": None,
                    "separation": DEFAULT_SEPARATION,
                    "wall_time": 0.0,
                },
                [],
                "time_limit",
                waited,
            ),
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

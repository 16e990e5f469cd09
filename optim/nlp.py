"""The physical design NLP in CasADi, solved by IPOPT with seeded multistart.

Decision variables: the free design variables scaled to [0, 1] over their
bounds, the isolator's equilibrium bar inclination ``alpha`` (the static
equilibrium ``F(alpha) = W`` is an equality constraint, and
``alpha_qzs <= alpha <= alpha0`` keeps it on the stable branch), and for
the band-peak objective an epigraph variable ``s``:

    min s  s.t.  |T(f_i)|^2 <= s  on a log grid over the band (+ refined peaks)

The frequency response is the model's tree recursion in real arithmetic
(:mod:`optim._tree`), one SX function per frequency mapped over the grid;
CasADi differentiates it exactly. After each solve the true band peak of the
solution is refined on the exact model; if it exceeds the epigraph it is
added to the grid and the NLP is re-solved (an exchange method), so the
optimum is the band peak, not a grid artefact.

Built once per problem shape (free variables, objective kind, grid size);
bounds, fixed values and frequencies are NLP parameters, so the same solver
serves every start and every request of that shape.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

import numpy as np

from ._tree import Cx, ratios
from .constraints import normalised_constraints
from .cushion import cell_modulus_ratio
from .design import DESIGN_VARIABLES, Design
from .doe import latin_hypercube
from .errors import InvalidInputError, SolverError
from .isolator import STANDARD_GRAVITY, qzs_angle, rhombus_force, rhombus_stiffness
from .model import DOF_NAMES, SystemParameters
from .objectives import COMFORT_KINDS
from .problem import DesignProblem
from .response import band_peak
from .result import SolveResult

__all__ = ["IPOPT_STATUS", "DesignNLP", "solve_nlp"]

#: IPOPT return status -> SolveResult status.
IPOPT_STATUS = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "acceptable",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "max_iterations",
    "Maximum_CpuTime_Exceeded": "time_limit",
    "Maximum_WallTime_Exceeded": "time_limit",
}

_REFINE_SLOTS = 8


def casadi_namespace() -> SimpleNamespace:
    """CasADi's elementary functions under the names of :data:`optim._math.NUMPY`."""
    import casadi as ca

    return SimpleNamespace(sin=ca.sin, cos=ca.cos, tan=ca.tan, acos=ca.acos, asin=ca.asin,
                           sqrt=ca.sqrt, cbrt=lambda x: x ** (1.0 / 3.0))


@dataclass(frozen=True, slots=True)
class _Start:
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


class DesignNLP:
    """The CasADi/IPOPT design NLP of a :class:`~optim.problem.DesignProblem`.

    Parameters
    ----------
    problem : DesignProblem
    ipopt_options : dict, optional
        Overrides of the IPOPT options (silent, limited-memory Hessian,
        tolerance 1e-10 by default).

    Examples
    --------
    >>> from optim import get_preset
    >>> from optim.problem import DesignProblem
    >>> nlp = DesignNLP(DesignProblem(preset=get_preset("study-calibrated"),
    ...                 free=("spring_stiffness",)))
    >>> nlp.solve(starts=2).status
    'optimal'
    """

    def __init__(self, problem: DesignProblem, ipopt_options: dict[str, Any] | None = None
                 ) -> None:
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
        n_freq = ((int(obj.grid_points) + _REFINE_SLOTS) if band else
                  obj.quadrature()[0].size if comfort else 1)
        self._n_freq = n_freq
        self._comfort = comfort

        # per-frequency |T|^2 as an SX function of (x7, alpha, f)
        xs = ca.SX.sym("x", 7)
        a_s = ca.SX.sym("alpha")
        f_s = ca.SX.sym("f")
        P = self._parameters(dict(zip(DESIGN_VARIABLES, [xs[i] for i in range(7)],
                                      strict=True)), a_s, xp)
        z = ratios(P, 2 * math.pi * f_s, pb.preset.parameters.coupling, Cx)
        i_dof = DOF_NAMES.index(obj.dof)
        mag2 = z[i_dof].abs2()
        if obj.reference == "floor":
            mag2 = mag2 / z[5].abs2()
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
        x7 = [xfree[pb.free.index(n)] if n in pb.free else p_fix[i]
              for i, n in enumerate(DESIGN_VARIABLES)]
        xd = dict(zip(DESIGN_VARIABLES, x7, strict=True))
        x7v = ca.vertcat(*x7)
        mags = self._mag2.map(n_freq)(ca.repmat(x7v, 1, n_freq), ca.repmat(alpha, 1, n_freq),
                                      p_f.T).T
        a0 = xd["theta_deg"] * (math.pi / 360.0)
        iso = pb.preset.isolator
        load = pb.preset.supported_mass * STANDARD_GRAVITY / iso.count
        g_eq = (rhombus_force(alpha, a0, xd["bar_length"], xd["spring_stiffness"], xp)
                - load) / load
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
        opts = {
            "print_time": False,
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "ipopt.hessian_approximation": "limited-memory",
            "ipopt.tol": 1e-10,
            "ipopt.constr_viol_tol": 1e-10,
            "ipopt.acceptable_tol": 1e-7,
            "ipopt.max_iter": 1000,
        }
        for k, v in self._options.items():
            opts[k if k.startswith(("ipopt.", "print_time")) else f"ipopt.{k}"] = v
        self._solver = ca.nlpsol("design_nlp", "ipopt", {"x": x, "f": f, "g": g, "p": p}, opts)
        self._objective_fn = ca.Function("objective", [u, alpha, p], [mags[0]])
        self._x_sym, self._p_sym = x, p
        self._grad_fn = ca.Function("grad", [u, alpha, p],
                                    [ca.gradient(mags[0], u), ca.gradient(mags[0], alpha)])

    def _parameters(self, xd: dict[str, Any], alpha: Any, xp: Any) -> dict[str, Any]:
        """7-DOF parameters with k1, c1, k2c, c2c as expressions of the design."""
        pre = self.problem.preset
        iso, cush = pre.isolator, pre.cushion
        a0 = xd["theta_deg"] * (math.pi / 360.0)
        k1 = iso.count * rhombus_stiffness(alpha, a0, xd["spring_stiffness"], xp) / 2.0
        c1 = iso.count * iso.horizontal_damping * xp.tan(alpha) ** 2 / 2.0
        phi = math.radians(cush.reentrant_angle_deg)
        k2c = (cush.solid_modulus * cell_modulus_ratio(
            xd["beam_length"], xd["vertical_length"], xd["horizontal_length"],
            xd["wall_thickness"], phi, xp) * cush.contact_area / cush.height)
        c2c = cush.loss_factor * k2c / (2 * math.pi * cush.reference_frequency_hz)
        P = {n: getattr(pre.parameters, n) for n in SystemParameters.numeric_fields()}
        P.update(k1=k1, c1=c1, k2c=k2c, c2c=c2c)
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

    # -- solving ----------------------------------------------------------------
    def _start_alpha(self, u: np.ndarray) -> float:
        x = self.problem.values(u)
        a = self.problem.equilibrium_angle(x)
        a0 = math.radians(x["theta_deg"]) / 2
        if not np.isfinite(a):
            a = 0.5 * (float(qzs_angle(a0)) + a0)
        return float(a)

    def _solve_one(self, u0: np.ndarray, deadline: float | None) -> _Start:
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
        for _ in range(_REFINE_SLOTS + 1):
            kw = dict(x0=x0, p=self._pvec(extra), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
            if lam is not None:
                kw["lam_g0"] = lam
            if deadline is not None:
                remaining = deadline - time.perf_counter()
                if remaining <= 0:
                    status, message = "time_limit", "time limit reached before the solve"
                    break
            try:
                sol = self._solver(**kw)
            except RuntimeError as exc:  # a CasADi/IPOPT breakdown
                raise SolverError(f"IPOPT failed: {exc}") from exc
            st = self._solver.stats()
            iters += int(st.get("iter_count", 0))
            evals += sum(int(st.get(k, 0)) for k in ("n_call_nlp_f", "n_call_nlp_grad_f",
                                                      "n_call_nlp_g", "n_call_nlp_jac_g"))
            ret = st.get("return_status", "")
            status = IPOPT_STATUS.get(ret, "failed")
            message = ret
            xs = np.array(sol["x"]).ravel()
            lam = np.array(sol["lam_g"]).ravel()
            x0 = list(xs)
            if not self._band or status not in ("optimal", "acceptable"):
                break
            # exchange: refine the true band peak and add it if the grid missed it
            params = self._params_of(xs)
            if params is None:
                break
            pk = band_peak(params, pb.objective.dof, pb.objective.reference,
                           pb.objective.band_hz, points=max(pb.objective.grid_points, 400))
            if pk.magnitude**2 <= xs[-1] * (1 + 1e-8) + 1e-14:
                break
            extra.append(pk.frequency_hz)
            evals += 1
        xs = np.array(x0)
        u = np.clip(xs[:len(pb.free)], 0.0, 1.0)
        x = pb.values(u)
        objective = pb.design_objective(x)
        rows = pb.table(x)
        violation = max((r.violation for r in rows), default=0.0)
        return _Start(status=status, objective=objective, u=u, alpha=float(xs[len(pb.free)]),
                      violation=violation, iterations=iters, evaluations=evals,
                      message=message, lam_g=lam, wall_time=time.perf_counter() - t_start)

    def _params_of(self, xs: np.ndarray) -> SystemParameters | None:
        try:
            return Design(**self.problem.values(np.clip(xs[:len(self.problem.free)], 0, 1))
                          ).parameters(self.problem.preset)
        except InvalidInputError:
            return None

    def solve(self, starts: int = 8, seed: int = 0, time_limit: float | None = None,
              initial: np.ndarray | None = None, progress: Any = None) -> SolveResult:
        """Seeded multistart: Latin-hypercube starts, best feasible local optimum.

        Parameters
        ----------
        starts : int
            Number of starts (>= 1).
        seed : int
            Seed of the Latin hypercube.
        time_limit : float, s, optional
            Wall-clock budget over all starts (IPOPT's ``max_wall_time`` too).
        initial : ndarray, optional
            A scaled start tried first (e.g. the study's design).
        progress : callable, optional
            Called with the number of finished starts.

        Returns
        -------
        SolveResult
            ``status`` from IPOPT's return status of the best start;
            ``infeasible`` with the violated constraints if no start is
            feasible; ``stats["starts"]`` lists every local optimum.
        """
        pb = self.problem
        if not isinstance(starts, int) or starts < 1:
            raise InvalidInputError(f"starts: expected an integer >= 1, got {starts!r}",
                                    field="starts")
        t0 = time.perf_counter()
        name = pb.objective.describe()
        infeasible = pb.contradiction_result("nlp", t0)
        if infeasible is not None:
            return infeasible
        deadline = None if time_limit is None else t0 + float(time_limit)
        U0 = (latin_hypercube(len(pb.free), max(starts, 2), seed) + 1.0) / 2.0
        U0 = U0[:starts]
        if initial is not None:
            U0 = np.vstack([np.clip(initial, 0, 1), U0])[:starts]
        results: list[_Start] = []
        for i, u0 in enumerate(U0):
            if deadline is not None and time.perf_counter() >= deadline:
                break
            results.append(self._solve_one(u0, deadline))
            if progress:
                progress(i + 1)
        ok = [r for r in results if r.status in ("optimal", "acceptable")
              and r.violation <= 1e-8 and r.objective is not None]
        wall = time.perf_counter() - t0
        spread = [{"objective": r.objective, "status": r.status, "violation": r.violation,
                   "iterations": r.iterations, "evaluations": r.evaluations,
                   "wall_time": r.wall_time} for r in results]
        total_it = sum(r.iterations for r in results)
        total_ev = sum(r.evaluations for r in results)
        if ok:
            best = min(ok, key=lambda r: r.objective)
            x = pb.values(best.u)
            rows = pb.table(x, self._multipliers(best.lam_g))
            objs = np.array([r.objective for r in ok])
            return SolveResult(
                method="nlp", status=best.status, success=True, design=x,
                objective=best.objective, objective_name=name, constraints=rows,
                message=best.message, iterations=total_it, evaluations=total_ev,
                wall_time=wall,
                stats={"starts": spread, "feasible_starts": len(ok),
                       "starts_requested": starts,
                       "stopped_by": "time_limit" if len(results) < len(U0) else "starts",
                       "spread": {"best": float(objs.min()), "median": float(np.median(objs)),
                                  "worst": float(objs.max())},
                       "evaluations_to_best": sum(r.evaluations for r in
                                                  results[:results.index(best) + 1])})
        if not results:
            return SolveResult(method="nlp", status="time_limit", success=False, design=None,
                               objective=None, objective_name=name,
                               message="time limit reached before the first start",
                               wall_time=wall)
        least = min(results, key=lambda r: r.violation)
        x = pb.values(least.u)
        rows = pb.table(x)
        status = least.status if least.status in ("time_limit", "max_iterations") \
            else "infeasible"
        violated = [r.name for r in rows if not r.satisfied]
        return SolveResult(
            method="nlp", status=status, success=False, design=x, objective=least.objective,
            objective_name=name, constraints=rows,
            message=f"no feasible start ({least.message}); violated: {', '.join(violated)}",
            iterations=total_it, evaluations=total_ev, wall_time=wall,
            stats={"starts": spread, "violated": violated})

    def _multipliers(self, lam: np.ndarray | None) -> list[float] | None:
        if lam is None:
            return None
        return [float(v) for v in lam[3:3 + self._n_shared]]


_CACHE: dict[Any, tuple[DesignNLP, threading.Lock]] = {}
_CACHE_LOCK = threading.Lock()
_CACHE_SIZE = 16


def solve_nlp(problem: DesignProblem, *, starts: int = 8, seed: int = 0,
              time_limit: float | None = None, ipopt_options: dict[str, Any] | None = None,
              progress: Any = None) -> SolveResult:
    """Solve the NLP of ``problem`` with seeded multistart.

    Solvers are cached per problem shape (preset, objective, constraint
    settings, free variables, IPOPT options): bounds and fixed values are NLP
    parameters, so a cached solver serves any of them. A lock serialises
    concurrent solves of one cached solver.
    """
    opts = dict(ipopt_options or {})
    if time_limit is not None:
        opts["max_wall_time"] = float(time_limit)
    key = (problem.preset, problem.objective, problem.settings, problem.free,
           tuple(sorted(opts.items())))
    with _CACHE_LOCK:
        entry = _CACHE.get(key)
        if entry is None:
            if len(_CACHE) >= _CACHE_SIZE:
                _CACHE.pop(next(iter(_CACHE)))
            entry = _CACHE[key] = (DesignNLP(problem, opts), threading.Lock())
    nlp, lock = entry
    with lock:
        nlp.problem = problem
        return nlp.solve(starts=starts, seed=seed, time_limit=time_limit, progress=progress)

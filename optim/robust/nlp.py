"""The robust design NLP in CasADi (a CasADi-only module, like
[`optim.solvers.nlp`][optim.solvers.nlp]).

Decision variables: the free design variables scaled to [0, 1], one
isolator equilibrium angle ``alpha_o`` per occupant (each with its own
equality ``F(alpha_o) = W_o`` and stable-branch bounds), for the band-peak
kind one epigraph ``s_o`` per occupant, and for the worst case an epigraph
``t``:

* worst case: ``min t`` s.t. ``J[o, s]^2 <= t`` for every occupant and every
  scenario of positive weight;
* expectation: ``min sum_o sum_s w_o w_s J[o, s]`` (quadrature weights of the
  population, weights of the mix),

subject, for every occupant, to the design constraints of
[`optim.problem.constraints`][optim.problem.constraints] with its load and mass, and, for every
occupant and scenario, to ``sigmas^2 sigma^2 <= (stroke / 2)^2`` for the suspension travel and the
cushion compression ([`optim.robust.travel`][optim.robust.travel]). ``J^2`` and ``sigma^2`` are
weighted sums of ``|H(f)|^2`` over each scenario's road grid (the comfort integral and the
displacement-PSD integral of [`RobustProblem`][optim.robust.problem.RobustProblem]), so CasADi
differentiates everything exactly: the per-frequency response is the model's tree recursion
([`optim.physics.tree`][optim.physics.tree]) with k1, c1, k2c, c2c from
[`optim.physics.design.component_parameters`][optim.physics.design.component_parameters] and the
occupant's scaled human parameters, one SX function mapped over frequencies. For ``band_peak`` the
epigraph holds on the objective's grid plus refined peaks (the exchange method of
[`optim.solvers.nlp`][optim.solvers.nlp]).

Global phase: a seeded Sobol sample screened in one batched numpy pass
([`screen`][optim.robust.problem.RobustProblem.screen], the same objective and constraints),
distinct best designs as starts
([`optim.solvers.nlp.distinct_starts`][optim.solvers.nlp.distinct_starts]), then seeded
Latin-hypercube starts. The stroke limits are NLP parameters, so the epsilon-constraint sweep of
[`optim.robust.pareto`][optim.robust.pareto] reuses one solver."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, cast

import numpy as np

from optim.doe.designs import latin_hypercube
from optim.errors import InvalidInputError
from optim.physics.design import DESIGN_VARIABLES, Design, component_parameters
from optim.physics.isolator import STANDARD_GRAVITY, qzs_angle, rhombus_force
from optim.physics.model import DOF_NAMES, FLOOR_DOF, SystemParameters
from optim.physics.response import band_peak
from optim.physics.tree import Cx, ratios
from optim.problem.constraints import normalised_constraints
from optim.problem.result import SolveResult
from optim.robust.population import HUMAN_PARAMETERS
from optim.robust.problem import RobustProblem
from optim.robust.travel import travel_ratios
from optim.solvers.nlp import (
    call_ipopt,
    casadi_namespace,
    converged,
    distinct_optima,
    distinct_starts,
    run_starts,
    start_records,
    stop_callback,
)

__all__ = ["RobustNLP", "solve_robust_nlp", "ROBUST_SCREENING"]

#: Designs screened by the robust global phase (each costs one batched
#: response per occupant).
ROBUST_SCREENING = 512
_REFINE_SLOTS = 8


@dataclass(frozen=True, slots=True)
class _Start:
    origin: str
    status: str
    objective: float | None
    u: np.ndarray
    violation: float
    iterations: int
    evaluations: int
    message: str
    wall_time: float


class RobustNLP:
    """The CasADi/IPOPT NLP of a [`RobustProblem`][optim.robust.problem.RobustProblem].

    Parameters
    ----------
    problem : RobustProblem
    ipopt_options : dict, optional
        Overrides of the IPOPT options (silent, limited-memory Hessian,
        tolerance 1e-8 by default).
    """

    def __init__(self, problem: RobustProblem, ipopt_options: dict[str, Any] | None = None) -> None:
        import casadi as ca

        self.problem = problem
        self.ca = ca
        self._options = ipopt_options or {}
        self._build()

    def _build(self) -> None:
        ca, rp = self.ca, self.problem
        pb = rp.base
        xp = casadi_namespace()
        obj = pb.objective
        nf, O, S = len(pb.free), len(rp.problems), len(rp.scenarios)
        band = obj.kind == "band_peak"
        worst = rp.measure == "worst"
        n_base = rp.frequencies.size
        F = n_base + (_REFINE_SLOTS if band else 0)
        self._F, self._band, self._worst = F, band, worst
        coupling = pb.preset.parameters.coupling

        xs = ca.SX.sym("x", 7)
        a_s = ca.SX.sym("alpha")
        f_s = ca.SX.sym("f")
        h_s = ca.SX.sym("human", len(HUMAN_PARAMETERS))
        P = {n: getattr(pb.preset.parameters, n) for n in SystemParameters.numeric_fields()}
        P.update(dict(zip(HUMAN_PARAMETERS, [h_s[i] for i in range(h_s.shape[0])], strict=True)))
        P.update(
            component_parameters(
                dict(zip(DESIGN_VARIABLES, [xs[i] for i in range(7)], strict=True)),
                a_s,
                pb.preset,
                xp,
            )
        )
        w = 2 * math.pi * f_s
        z = ratios(P, w, coupling, Cx)
        mag2 = z[DOF_NAMES.index(obj.dof)].abs2()
        if obj.reference == "floor":
            mag2 = mag2 / z[FLOOR_DOF].abs2()
        rel, comp = travel_ratios(z, P, w, coupling, Cx)
        resp = ca.Function(
            "robust_resp", [xs, a_s, f_s, h_s], [ca.vertcat(mag2, rel.abs2(), comp.abs2())]
        ).map(F)

        u = ca.MX.sym("u", nf)
        alpha = ca.MX.sym("alpha", O)
        sband = ca.MX.sym("s", O if band else 0)
        t = ca.MX.sym("t", 1 if worst else 0)
        p_lo, p_hi = ca.MX.sym("lo", nf), ca.MX.sym("hi", nf)
        p_fix = ca.MX.sym("fixed", 7)
        p_f = ca.MX.sym("freq", F)
        p_lim = ca.MX.sym("limits2", 2)  # squared r.m.s. limits (suspension, cushion)
        xfree = p_lo + u * (p_hi - p_lo)
        x7 = [
            xfree[pb.free.index(n)] if n in pb.free else p_fix[i]
            for i, n in enumerate(DESIGN_VARIABLES)
        ]
        xd = dict(zip(DESIGN_VARIABLES, x7, strict=True))
        x7v = ca.vertcat(*x7)
        a0 = xd["theta_deg"] * (math.pi / 360.0)
        aq = qzs_angle(a0, xp)
        Cw = np.hstack([rp.comfort_weights, np.zeros((S, F - n_base))])
        Dw = np.hstack([rp.travel_weights, np.zeros((S, F - n_base))])
        band_idx = (list(rp.band_index) + list(range(n_base, F))) if band else []
        wo, ws = rp.occupant_weights, rp.scenario_weights
        active = [s for s in range(S) if ws[s] > 0]
        g_eq, g_in, fobj = [], [], 0
        self._rows: list[str] = []
        self._J2: list[Any] = []
        for o, pbo in enumerate(rp.problems):
            h = np.array([getattr(pbo.preset.parameters, n) for n in HUMAN_PARAMETERS])
            R = resp(
                ca.repmat(x7v, 1, F), ca.repmat(alpha[o], 1, F), p_f.T, ca.repmat(ca.DM(h), 1, F)
            )  # 3 x F
            load = pbo.preset.supported_mass * STANDARD_GRAVITY / pbo.preset.isolator.count
            g_eq.append(
                (rhombus_force(alpha[o], a0, xd["bar_length"], xd["spring_stiffness"], xp) - load)
                / load
            )
            g_in += [aq - alpha[o], alpha[o] - a0]
            g_in += normalised_constraints(xd, alpha[o], pbo.preset, pbo.settings, xp)
            sig2 = ca.mtimes(ca.DM(Dw), R[1:3, :].T)  # S x 2
            for s in range(S):
                g_in += [sig2[s, 0] / p_lim[0] - 1.0, sig2[s, 1] / p_lim[1] - 1.0]
            if band:
                g_in += [R[0, i] - sband[o] for i in band_idx]
                J2 = ca.repmat(sband[o], S, 1)
            else:
                J2 = ca.mtimes(ca.DM(Cw), R[0, :].T)  # S x 1
            self._J2.append(J2)
            if worst:
                g_in += [J2[s] - t for s in active]
            elif wo[o] > 0:
                fobj = fobj + sum(wo[o] * ws[s] * ca.sqrt(J2[s]) for s in active)
        x = ca.vertcat(u, alpha, sband, t)
        f = t if worst else fobj
        g = ca.vertcat(*g_eq, *g_in)
        self._n_eq = len(g_eq)
        self._ng = int(g.shape[0])
        p = ca.vertcat(p_lo, p_hi, p_fix, p_f, p_lim)
        self._nx = int(x.shape[0])
        self._stop = stop_callback(ca, self._nx, self._ng, int(p.shape[0]))
        opts = {
            "print_time": False,
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "ipopt.hessian_approximation": "limited-memory",
            "ipopt.tol": 1e-8,
            "ipopt.constr_viol_tol": 1e-9,
            "ipopt.acceptable_tol": 1e-6,
            "ipopt.max_iter": 500,
            "iteration_callback": self._stop,
        }
        for k, v in self._options.items():
            opts[k if k.startswith(("ipopt.", "print_time")) else f"ipopt.{k}"] = v
        self._solver = ca.nlpsol("robust_nlp", "ipopt", {"x": x, "f": f, "g": g, "p": p}, opts)
        self._O, self._nf = O, nf
        self.last_screened = np.zeros((0, nf))

    # -- parameters and starts ------------------------------------------------------
    def _pvec(self, slots: list[float], limits: tuple[float, float] | None = None) -> np.ndarray:
        rp = self.problem
        pb = rp.base
        fixed = np.array([pb.fixed.as_dict()[n] for n in DESIGN_VARIABLES])
        freqs = rp.frequencies
        if self._band:
            s = list(slots[-_REFINE_SLOTS:])
            s += [float(freqs[rp.band_index[len(rp.band_index) // 2]])] * (_REFINE_SLOTS - len(s))
            freqs = np.concatenate([freqs, s])
        lim = rp.travel.limits if limits is None else limits
        return np.concatenate([pb.lower, pb.upper, fixed, freqs, np.array(lim) ** 2])

    def _x0(self, u0: np.ndarray) -> list[float]:
        rp = self.problem
        x = rp.values(u0)
        alphas = []
        for pbo in rp.problems:
            a = pbo.equilibrium_angle(x)
            a0 = math.radians(x["theta_deg"]) / 2
            alphas.append(a if np.isfinite(a) else 0.5 * (float(qzs_angle(a0)) + a0))
        r = rp.responses(u0[None, :])
        J = np.nan_to_num(r["J"][0], nan=10.0)
        out = list(u0) + alphas
        if self._band:
            out += list(J[:, 0] ** 2)
        if self._worst:
            out.append(float((J[:, rp.active_scenarios] ** 2).max()))
        return out

    def _bounds(self) -> tuple[list[float], list[float], list[float], list[float]]:
        O = self._O
        lbx = (
            [0.0] * self._nf
            + [1e-4] * O
            + ([0.0] * O if self._band else [])
            + ([0.0] if self._worst else [])
        )
        ubx = (
            [1.0] * self._nf
            + [math.pi / 2 - 1e-4] * O
            + ([math.inf] * O if self._band else [])
            + ([math.inf] if self._worst else [])
        )
        lbg = [0.0] * self._n_eq + [-math.inf] * (self._ng - self._n_eq)
        ubg = [0.0] * self._ng
        return lbx, ubx, lbg, ubg

    def screened_starts(
        self,
        size: int,
        basins: int,
        seed: int,
        separation: float = 0.15,
        deadline: float | None = None,
        should_stop: Callable[[], bool] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts from a screened Sobol sample (see
        [`optim.solvers.nlp.distinct_starts`][optim.solvers.nlp.distinct_starts]).

        The sample is screened in chunks of 64 designs; at a ``deadline`` (a
        ``time.perf_counter`` value) or when ``should_stop`` returns True the
        screening stops (the designs screened so far are used; ``info["size"]``
        says how many).
        """
        from scipy.stats import qmc

        t0 = time.perf_counter()
        m = max(int(math.ceil(math.log2(max(size, 2)))), 1)
        S = qmc.Sobol(d=self._nf, scramble=True, seed=seed).random_base2(m)
        fs: list[np.ndarray] = []
        Gs: list[np.ndarray] = []
        for i in range(0, len(S), 64):
            if fs and (
                (deadline is not None and time.perf_counter() >= deadline)
                or (should_stop is not None and should_stop())
            ):
                break
            f, G = self.problem.screen(S[i : i + 64])
            fs.append(f)
            Gs.append(G)
        f, G = np.concatenate(fs), np.concatenate(Gs)
        S = S[: len(f)]
        chosen, info = distinct_starts(S, f, G, basins, separation)
        info["wall_time"] = time.perf_counter() - t0
        return S[chosen], info

    # -- one local solve ----------------------------------------------------------
    def _solve_one(
        self,
        u0: np.ndarray,
        origin: str,
        deadline: float | None,
        should_stop: Callable[[], bool] | None,
        limits: tuple[float, float] | None,
        max_iterations: int | None = None,
    ) -> _Start:
        rp = self.problem
        t_start = time.perf_counter()
        x0 = self._x0(u0)
        lbx, ubx, lbg, ubg = self._bounds()
        slots: list[float] = []
        iters = evals = 0
        lam = None
        status, message = "failed", ""
        stopped: list[str] = []
        calls = [0]

        def stop() -> bool:
            calls[0] += 1
            if max_iterations is not None and calls[0] > max_iterations:
                stopped.append("max_iterations")
                return True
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
                if stop():
                    status = stopped[-1]
                    message = "stopped before the solve"
                    break
                kw = dict(x0=x0, p=self._pvec(slots, limits), lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
                if lam is not None:
                    kw["lam_g0"] = lam
                sol, it, ev, status, message = call_ipopt(self._solver, kw, stopped)
                iters += it
                evals += ev
                xs = np.array(sol["x"]).ravel()
                lam = np.array(sol["lam_g"]).ravel()
                x0 = list(xs)
                if not self._band or status not in ("optimal", "acceptable"):
                    break
                # exchange: refine each occupant's band peak; add any the grid missed
                added = self._missed_peaks(xs)
                evals += len(rp.problems)
                if not added:
                    break
                slots += added
        finally:
            self._stop.should_stop = None
        u = np.clip(np.array(x0[: self._nf]), 0.0, 1.0)
        x = rp.values(u)
        objective = rp.design_objective(x)
        rows = self._rows_at(x, limits)
        violation = max((r.violation for r in rows), default=0.0)
        return _Start(
            origin=origin,
            status=status,
            objective=objective,
            u=u,
            violation=violation,
            iterations=iters,
            evaluations=evals,
            message=message,
            wall_time=time.perf_counter() - t_start,
        )

    def _rows_at(self, x: dict[str, float], limits: tuple[float, float] | None):
        rp = self.problem
        if limits is not None:
            sig = rp.travel.sigmas
            rp = dataclasses.replace(
                rp,
                travel=dataclasses.replace(
                    rp.travel,
                    suspension_stroke=2 * sig * limits[0],
                    cushion_stroke=2 * sig * limits[1],
                ),
            )
        return rp.table(x)

    def _missed_peaks(self, xs: np.ndarray) -> list[float]:
        rp = self.problem
        obj = rp.base.objective
        u = np.clip(xs[: self._nf], 0, 1)
        s = xs[self._nf + self._O : self._nf + 2 * self._O]
        out = []
        X, _, _, _ = rp.problems[0].arrays(u[None, :])
        for o, pbo in enumerate(rp.problems):
            try:
                params = Design(**{k: float(v[0]) for k, v in X.items()}).parameters(pbo.preset)
            except InvalidInputError:
                continue
            pk = band_peak(
                params, obj.dof, obj.reference, obj.band_hz, points=max(int(obj.grid_points), 400)
            )
            if pk.magnitude**2 > s[o] * (1 + 1e-8) + 1e-14:
                out.append(pk.frequency_hz)
        return out

    # -- the multistart ---------------------------------------------------------------
    def solve(
        self,
        starts: int = 2,
        seed: int = 0,
        time_limit: float | None = None,
        *,
        screening: int = ROBUST_SCREENING,
        basins: int = 3,
        initial: np.ndarray | None = None,
        limits: tuple[float, float] | None = None,
        max_iterations: int | None = None,
        progress: Callable[[int], None] | None = None,
        should_stop: Callable[[], bool] | None = None,
    ) -> SolveResult:
        """Global phase, then IPOPT from each start; the best feasible optimum.

        Parameters
        ----------
        starts : int
            Seeded Latin-hypercube starts after the screened ones.
        seed : int
        time_limit : float, s, optional
            Checked at every IPOPT iteration.
        screening : int
            Designs screened (0: none), rounded up to a power of two.
        basins : int
            Distinct screened designs started from.
        initial : ndarray, optional
            Scaled starts tried first, shape (n_free,) or (k, n_free) (e.g.
            the previous point of a sweep).
        limits : (float, float), m, optional
            R.m.s. limits of the suspension travel and cushion compression
            (default the problem's ``TravelSettings.limits``); the
            epsilon of [`optim.robust.pareto`][optim.robust.pareto].
        max_iterations : int, optional
            IPOPT iterations per start (default IPOPT's ``max_iter``, 500); a
            start stopped by it has status ``max_iterations``.
        progress : callable, optional
            Called with the number of finished starts.
        should_stop : callable, optional
            Checked between screening chunks and at every IPOPT iteration;
            True stops the solve with status ``cancelled``.

        Returns
        -------
        SolveResult
            ``method="robust-nlp"``; ``objective`` the exact robust measure;
            constraints every occupant's and every travel limit;
            ``stats`` the screening, the starts and the distinct optima.
        """
        rp = self.problem
        for name, v, low in (
            ("starts", starts, 0),
            ("basins", basins, 0),
            ("screening", screening, 0),
        ):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < low:
                raise InvalidInputError(
                    f"{name}: expected an integer >= {low}, got {v!r}", field=name
                )
        init = (
            np.zeros((0, self._nf))
            if initial is None
            else np.atleast_2d(np.clip(np.asarray(initial, float), 0, 1))
        )
        if starts + (basins if screening > 0 else 0) + len(init) < 1:
            raise InvalidInputError("starts: expected at least one start", field="starts")
        t0 = time.perf_counter()
        name = rp.objective.describe()
        bad = rp.contradiction_result("robust-nlp", t0)
        if bad is not None:
            return bad
        deadline = None if time_limit is None else t0 + float(time_limit)
        screen_info: dict[str, Any] = {
            "size": 0,
            "feasible": 0,
            "selected": 0,
            "best": None,
            "separation": 0.15,
            "wall_time": 0.0,
        }
        U_s = np.zeros((0, self._nf))
        if screening > 0 and basins > 0:
            U_s, screen_info = self.screened_starts(
                screening, basins, seed, deadline=deadline, should_stop=should_stop
            )
            self.last_screened = U_s
        U_h = ((latin_hypercube(self._nf, max(starts, 2), seed) + 1.0) / 2.0)[:starts]
        plan: list[tuple[str, np.ndarray]] = []
        plan += [("initial", u) for u in init]
        plan += [("screening", u) for u in U_s] + [("hypercube", u) for u in U_h]
        results, stopped_by = run_starts(
            plan,
            lambda origin, u0: self._solve_one(
                u0, origin, deadline, should_stop, limits, max_iterations
            ),
            deadline,
            should_stop,
            progress,
        )
        wall = time.perf_counter() - t0
        ok = converged(results, 1e-7)
        distinct = distinct_optima([cast(float, r.objective) for r in ok])
        stats = {
            "screening": screen_info,
            "starts": start_records(results),
            "distinct_optima": distinct,
            "stopped_by": stopped_by,
            "occupants": len(rp.population),
            "scenarios": len(rp.scenarios),
            "measure": rp.measure,
            "violated": [],
        }
        total_it = sum(r.iterations for r in results)
        total_ev = sum(r.evaluations for r in results) + int(screen_info["size"])
        stopped = stopped_by != "starts"
        if ok:
            best = min(ok, key=lambda r: cast(float, r.objective))
            x = rp.values(best.u)
            return SolveResult(
                method="robust-nlp",
                status=stopped_by if stopped else best.status,
                success=not stopped,
                design=x,
                objective=best.objective,
                objective_name=name,
                constraints=self._rows_at(x, limits),
                message=(
                    f"stopped ({stopped_by}); best feasible optimum so far"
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
                method="robust-nlp",
                status=stopped_by if stopped else "failed",
                success=False,
                design=None,
                objective=None,
                objective_name=name,
                message="stopped before the first start",
                evaluations=total_ev,
                wall_time=wall,
                stats=stats,
            )
        least = min(results, key=lambda r: r.violation)
        x = rp.values(least.u)
        rows = self._rows_at(x, limits)
        violated = [r.name for r in rows if not r.satisfied]
        stats["violated"] = violated
        return SolveResult(
            method="robust-nlp",
            status=stopped_by if stopped else "infeasible",
            success=False,
            design=x,
            objective=least.objective,
            objective_name=name,
            constraints=rows,
            message=f"no feasible optimum ({least.message}); violated: "
            f"{', '.join(violated[:6])}{' ...' if len(violated) > 6 else ''}",
            iterations=total_it,
            evaluations=total_ev,
            wall_time=wall,
            stats=stats,
        )


def solve_robust_nlp(
    problem: RobustProblem,
    *,
    starts: int = 2,
    basins: int = 3,
    screening: int = ROBUST_SCREENING,
    seed: int = 0,
    time_limit: float | None = None,
    ipopt_options: dict[str, Any] | None = None,
    progress: Callable[[int], None] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> SolveResult:
    """Solve a robust problem with [`RobustNLP`][optim.robust.nlp.RobustNLP] (see
    [`RobustNLP.solve`][optim.robust.nlp.RobustNLP.solve]).

    Examples
    --------
    >>> from optim import get_preset
    >>> from optim.robust.population import default_population
    >>> from optim.robust.problem import robust_problem
    >>> rp = robust_problem(get_preset("study-calibrated"), free=("spring_stiffness",),
    ...                     population=default_population(2))
    >>> solve_robust_nlp(rp, starts=1, basins=1, screening=64).status
    'optimal'
    """
    return RobustNLP(problem, ipopt_options).solve(
        starts=starts,
        basins=basins,
        screening=screening,
        seed=seed,
        time_limit=time_limit,
        progress=progress,
        should_stop=should_stop,
    )

"""The operations of the API: each converts its request schema, makes its ``optim``
call(s) and converts the result back.

The synchronous routes and the job workers run the same functions, so a job's
result is the body the synchronous operation would have returned. ``optim``
errors name ``optim``'s own fields (``isolator``, ``y``, ``beam_length.high``);
:func:`_fields` maps them to paths into the request (``design``, ``responses``,
``factors.0.high``) and keeps the internal name in the message.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
from collections.abc import Callable, Iterator, Sequence
from typing import Any, cast

import numpy as np
from pydantic import BaseModel

import optim
from optim.comfort.exposure import HealthGuidance, evaluate_axes, health_guidance
from optim.comfort.metrics import ComfortMetrics, comfort_metrics, seat_from_signals
from optim.comfort.ride import RideComfort, ride_comfort, simulate_ride
from optim.doe import experiments as exp
from optim.doe.designs import DesignSpace, Factor, assign_levels
from optim.doe.rsm import ResponseSurface, sequential_model_ss
from optim.doe.taguchi import analyse
from optim.jsonable import jsonable
from optim.physics.response import Reference
from optim.physics.timedomain import half_sine_bump
from optim.physics.timedomain import simulate as simulate_time
from optim.problem.constraints import ConstraintSettings
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective
from optim.solvers.dispatch import optimise as run_optimise
from optim.solvers.dispatch import result_dict

from .config import Settings
from .robust_schemas import ParetoRequest, ParetoResponse, RobustRequest, RobustResponse
from .schemas import (
    AnovaRequest,
    AnovaResponse,
    AnovaRowOut,
    CanonicalOut,
    CoefficientOut,
    ComfortOut,
    ComfortRequest,
    ComfortResponse,
    CurveOut,
    DesignIn,
    DoeRequest,
    DoeResponse,
    EvaluateRequest,
    EvaluateResponse,
    FactorIn,
    FitStatisticsOut,
    GuidanceZoneOut,
    LevelTableOut,
    MatricesOut,
    MethodOut,
    ModelEvaluationIn,
    ModeOut,
    OptimiseRequest,
    OptimiseResponse,
    PeakOut,
    SequentialOut,
    SimulateRequest,
    SimulateResponse,
    StudyRequest,
    StudyResponse,
    TaguchiAnovaOut,
    TaguchiRequest,
    TaguchiResponse,
)
from .sweep_schemas import MAX_SWEEP_ROWS, SweepRequest, SweepResponse

__all__ = [
    "JOB_KINDS",
    "REQUESTS",
    "Progress",
    "StopCheck",
    "check",
    "plan",
    "run",
    "evaluate",
    "doe",
    "anova",
    "taguchi",
    "optimise",
    "comfort",
    "simulate",
    "study",
    "sweep",
]

Progress = Callable[[int], None]
StopCheck = Callable[[], bool]

#: Operations that can run as jobs -> their request schema.
REQUESTS: dict[str, type[BaseModel]] = {
    "optimise": OptimiseRequest,
    "study": StudyRequest,
    "doe": DoeRequest,
    "simulate": SimulateRequest,
    "robust": RobustRequest,
    "pareto": ParetoRequest,
    "sweep": SweepRequest,
}
JOB_KINDS = tuple(REQUESTS)


@contextlib.contextmanager
def _fields(mapper: Callable[[str | None], str]) -> Iterator[None]:
    """Re-raise an InvalidInputError with its field mapped to a request path."""
    try:
        yield
    except optim.InvalidInputError as exc:
        raise type(exc)(str(exc), field=mapper(exc.field)) from None


def _under(prefix: str, names: tuple[str, ...] | list[str]) -> Callable[[str | None], str]:
    """``name`` -> ``prefix.name`` for known names, else ``prefix``."""

    def f(field: str | None) -> str:
        field = field or ""
        if field.startswith(prefix + "."):
            field = field[len(prefix) + 1 :]
        head = field.split(".")[0]
        return f"{prefix}.{head}" if head in names else prefix

    return f


# -- evaluate -------------------------------------------------------------------------


def _peak_out(p: optim.Peak) -> PeakOut:
    return PeakOut(frequency_hz=p.frequency_hz, magnitude=p.magnitude, level_db=p.level_db)


def _peak(p: optim.Peak | None) -> PeakOut | None:
    return None if p is None else _peak_out(p)


def _curves(
    fr: optim.FrequencyResponse, reference: Reference, dofs: Sequence[str] | None
) -> dict[str, CurveOut]:
    return {
        name: CurveOut(
            magnitude=fr.magnitude(name, reference).tolist(),
            level_db=fr.db(name, reference).tolist(),
            phase_deg=fr.phase_deg(name, reference).tolist(),
        )
        for name in optim.DOF_NAMES
        if dofs is None or name in dofs
    }


def _design(d: DesignIn | None) -> optim.Design | None:
    if d is None:
        return None
    with _fields(_under("design", optim.DESIGN_VARIABLES)):
        return optim.Design(**d.model_dump())


def _resolve(preset: str, design: DesignIn | None, parameters=None) -> optim.SystemParameters:
    """Parameters of a preset, a design on it, or explicit parameters; an error names
    ``design`` (or ``parameters``) with optim's internal name in the message."""
    d = _design(design)
    where = "parameters" if parameters is not None else "design" if design else "preset"
    names = (
        tuple(type(parameters).model_fields) if parameters is not None else optim.DESIGN_VARIABLES
    )
    with _fields(
        lambda f: (
            "parameters" if f == "parameters" and design is not None else _under(where, names)(f)
        )
    ):
        return optim.resolve_parameters(
            preset,
            design=d,
            parameters=optim.SystemParameters(**parameters.model_dump())
            if parameters is not None
            else None,
        )


def evaluate(req: EvaluateRequest, cfg: Settings) -> EvaluateResponse:
    """Transmissibility, peaks, modes and matrices of a design or parameter set."""
    if req.grid.points > cfg.max_grid_points:
        raise optim.InvalidInputError(
            f"grid.points: expected at most {cfg.max_grid_points} (SEATOPT_MAX_GRID_POINTS), "
            f"got {req.grid.points}",
            field="grid.points",
        )
    with _fields(
        lambda f: f"grid.{f}" if f in ("start_hz", "stop_hz", "points", "spacing") else "grid"
    ):
        f = optim.frequency_grid(
            req.grid.start_hz, req.grid.stop_hz, req.grid.points, req.grid.spacing
        )
    params = _resolve(req.preset, req.design, req.parameters)
    with _fields(
        lambda f: {"dof": "peak_dof", "reference": "peak_reference", "target_hz": "target_hz"}.get(
            f or "", "body"
        )
    ):
        ev = optim.evaluate(
            params,
            f,
            outputs=req.outputs,
            dof=req.peak_dof,
            reference=req.peak_reference,
            target_hz=req.target_hz,
        )
    modes = None
    if ev.modes is not None:
        m = ev.modes
        modes = [
            ModeOut(
                natural_frequency_hz=float(m.natural_frequencies_hz[i]),
                damped_frequency_hz=float(m.damped_frequencies_hz[i]),
                damping_ratio=float(m.damping_ratios[i]),
                shape_magnitude=dict(
                    zip(optim.DOF_NAMES, np.abs(m.shapes[:, i]).tolist(), strict=True)
                ),
                shape_phase_deg=dict(
                    zip(optim.DOF_NAMES, np.degrees(np.angle(m.shapes[:, i])).tolist(), strict=True)
                ),
            )
            for i in range(m.natural_frequencies_hz.size)
        ]
    mats = None
    if ev.matrices is not None:
        mt = ev.matrices
        mats = MatricesOut(
            coordinates=list(mt.coordinates),
            M=mt.M.tolist(),
            C=mt.C.tolist(),
            K=mt.K.tolist(),
            F=mt.F.tolist(),
            G=mt.G.tolist(),
        )
    fr = ev.response
    comfort_out = None
    if req.road is not None:
        comfort_out = _ride(ride_comfort(params, req.road.road_class, req.road.speed))
    return EvaluateResponse(
        preset=None if req.parameters else req.preset,
        parameters=params.as_dict(),
        frequencies_hz=fr.frequencies.tolist() if fr else None,
        road=_curves(fr, "road", req.dofs) if fr and "road" in req.references else None,
        floor=_curves(fr, "floor", req.dofs) if fr and "floor" in req.references else None,
        peaks=[_peak_out(p) for p in ev.peaks] if ev.peaks is not None else None,
        band_peak=_peak(ev.band_peak),
        target=_peak(ev.target),
        modes=modes,
        matrices=mats,
        comfort=comfort_out,
    )


# -- design of experiments -----------------------------------------------------------


def _space(factors: list[FactorIn], prefix: str = "factors") -> DesignSpace:
    out = []
    for i, f in enumerate(factors):

        def where(fld: str | None, i: int = i) -> str:
            return (
                f"{prefix}.{i}.{fld.rsplit('.', 1)[-1]}"
                if fld and fld.rsplit(".", 1)[-1] in ("low", "high", "name")
                else f"{prefix}.{i}"
            )

        with _fields(where):
            out.append(Factor(name=f.name, low=f.low, high=f.high, units=f.units))
    with _fields(lambda _f: prefix):
        return DesignSpace(tuple(out))


def _model(ev: ModelEvaluationIn | None, prefix: str):
    ev = ev or ModelEvaluationIn()
    r = ev.response
    with _fields(_under(f"{prefix}.response", tuple(type(r).model_fields))):
        spec = Objective(
            kind=r.kind,
            frequency_hz=r.frequency_hz,
            band_hz=r.band_hz,
            dof=r.dof,
            reference=r.reference,
        )
    with _fields(_under(f"{prefix}.base_design", optim.DESIGN_VARIABLES)):
        base = optim.Design(**ev.base_design.model_dump()) if ev.base_design else optim.TAGUCHI_RUN1
    return optim.get_preset(ev.preset), spec, base


_DOE_FIELDS = (
    "kind",
    "ccd_kind",
    "alpha",
    "cube",
    "center",
    "bounds_at",
    "levels",
    "runs",
    "seed",
    "k",
)


def _build(req: DoeRequest, prefix: str = "") -> exp.BuiltDesign:
    space = _space(req.factors, f"{prefix}factors")

    def where(f: str | None) -> str:
        head = (f or "").split(".")[0]
        return f"{prefix}{head}" if head in _DOE_FIELDS else f"{prefix}factors"

    with _fields(where):
        return exp.build_design(
            space,
            req.kind,
            ccd_kind=req.ccd_kind,
            alpha=req.alpha,
            center=req.center,
            bounds_at=req.bounds_at,
            levels=req.levels,
            runs=req.runs,
            seed=req.seed,
            cube=req.cube,
        )


def _finite(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


def _check_stop(should_stop: StopCheck | None, message: str) -> None:
    if should_stop is not None and should_stop():
        raise optim.Cancelled(message)


def doe_runs(req: DoeRequest) -> int:
    """Runs of the design a DOE request builds."""
    return int(_build(req).coded.shape[0])


def doe(
    req: DoeRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> DoeResponse:
    """Build a design (CCD, factorial, Box-Behnken, LHS), optionally evaluated on the model."""
    built = _build(req)
    y = reasons = violated = None
    if req.evaluate is not None:
        _check_stop(should_stop, "the design of experiments was cancelled")
        preset, spec, base = _model(req.evaluate, "evaluate")
        with _fields(lambda _f: "factors"):
            vals, reasons = exp.evaluate_runs(built.space.names, built.actual, preset, spec, base)
            violated = exp.region_check(built.space.names, built.actual, preset, base=base)
        y = [_finite(v) for v in vals]
    if progress:
        progress(int(built.coded.shape[0]))
    return DoeResponse(
        factors=list(built.space.names),
        coded=built.coded.tolist(),
        actual=built.actual.tolist(),
        alpha=built.alpha,
        responses=y,
        infeasible=reasons,
        violated=violated,
    )


def _opt(v):
    return None if v is None or not np.isfinite(v) else float(v)


def anova(req: AnovaRequest) -> AnovaResponse:
    """Response-surface fit with ANOVA, fit statistics, diagnostics and canonical analysis."""
    if req.design is not None:
        if req.runs is not None or req.responses is not None:
            raise optim.InvalidInputError(
                "design: expected either `design` or `runs` with `responses`, got both",
                field="design",
            )
        preset, spec, base = _model(req.design.evaluate, "design.evaluate")
        built = _build(req.design, "design.")
        with _fields(
            lambda f: "design.factors" if f == "runs" else "order" if f == "order" else "design"
        ):
            y, rs = exp.rsm_on_model(built, preset, spec, base, req.order)
        X = rs.X_
    else:
        if req.runs is None or req.responses is None:
            raise optim.InvalidInputError(
                "runs: expected `runs` and `responses`, or a `design` to evaluate",
                field="runs" if req.runs is None else "responses",
            )
        if not req.runs or len({len(r) for r in req.runs}) != 1 or not req.runs[0]:
            raise optim.InvalidInputError(
                "runs: expected non-empty rows of equal length (one value per factor)", field="runs"
            )
        X = np.asarray(req.runs, dtype=float)
        space = _space(req.factors) if req.factors else None
        if space is None and not req.coded:
            raise optim.InvalidInputError(
                "factors: expected factor bounds to code actual runs (or coded: true)",
                field="factors",
            )
        if space is not None and space.k != X.shape[1]:
            raise optim.InvalidInputError(
                f"runs: expected {space.k} values per run (one per factor), got {X.shape[1]}",
                field="runs",
            )
        X = X if req.coded or space is None else space.code(X)  # space given unless coded
        y = np.asarray(req.responses, dtype=float)
        with _fields(
            lambda f: {
                "y": "responses",
                "X": "runs",
                "order": "order",
                "names": "factors",
                "space": "factors",
            }.get(f or "", "runs")
        ):
            rs = ResponseSurface(req.order, space=space).fit(X, y)
    table = rs.anova()
    fs = rs.fit_statistics()
    d = rs.diagnostics()
    actual = rs.actual_coef_
    can = None
    if req.order == "quadratic":
        c = rs.canonical()
        can = CanonicalOut(
            nature=c.nature,
            stationary_point_coded=None
            if c.stationary_point is None
            else c.stationary_point.tolist(),
            stationary_response=_opt(c.stationary_response),
            eigenvalues=c.eigenvalues.tolist(),
        )
    notes = list(table.notes)
    constant = not rs.sst_ > 0
    if fs.cv_percent is None or not np.isfinite(fs.cv_percent):
        notes.append("C.V.% is undefined (null): the mean response is zero")
    if constant:
        notes.append(
            "R^2 and adjusted R^2 are undefined (null): the responses do not vary "
            "(total sum of squares 0)"
        )
    elif fs.adj_r2 is None or not np.isfinite(fs.adj_r2):
        notes.append("adjusted R^2 is undefined (null): no residual degrees of freedom")
    return AnovaResponse(
        factors=list(rs.space.names) if rs.space else rs.term_names_[1 : X.shape[1] + 1],
        responses=np.asarray(y).tolist(),
        coefficients=[
            CoefficientOut(
                term=r.term,
                estimate=r.estimate,
                std_error=_opt(r.std_error),
                ci_low=_opt(r.ci_low),
                ci_high=_opt(r.ci_high),
                vif=_opt(r.vif),
                actual=None if actual is None else _opt(actual[j]),
            )
            for j, r in enumerate(rs.coefficient_table())
        ],
        anova=[
            AnovaRowOut(source=r.source, ss=r.ss, df=r.df, ms=_opt(r.ms), f=_opt(r.f), p=_opt(r.p))
            for r in table.rows
        ],
        notes=notes,
        fit_statistics=FitStatisticsOut(
            std_dev=fs.std_dev,
            mean=fs.mean,
            cv_percent=_opt(fs.cv_percent),
            r2=None if constant else _opt(fs.r2),
            adj_r2=_opt(fs.adj_r2),
            pred_r2=_opt(fs.pred_r2),
            press=_opt(fs.press),
            adequate_precision=_opt(fs.adequate_precision),
        ),
        sequential=[
            SequentialOut(
                source=s.source,
                ss=s.ss,
                df=s.df,
                f=_opt(s.f),
                p=_opt(s.p),
                aliased=s.aliased,
                lack_of_fit_p=_opt(s.lack_of_fit_p),
                suggested=s.suggested,
            )
            for s in sequential_model_ss(X, y)
        ],
        leverage=np.einsum("ij,jk,ik->i", rs.A_, rs.XtX_inv_, rs.A_).tolist(),
        cooks_distance=None if d is None else [_opt(v) for v in d.cooks_distance],
        externally_studentized=None if d is None else [_opt(v) for v in d.externally_studentized],
        canonical=can,
    )


def taguchi(req: TaguchiRequest) -> TaguchiResponse:
    """Analyse an orthogonal-array experiment: measured responses or the model's."""
    levels = {f.name: f.levels for f in req.factors}
    if len(levels) != len(req.factors):
        raise optim.InvalidInputError("factors: expected distinct names", field="factors")
    cols: list[int] | None = None
    if any(f.column is not None for f in req.factors):
        missing = [i for i, f in enumerate(req.factors) if f.column is None]
        if missing:
            raise optim.InvalidInputError(
                "factors.column: expected a column for every factor or none",
                field=f"factors.{missing[0]}.column",
            )
        cols = [f.column for f in req.factors if f.column is not None]  # all (checked)
    if (req.responses is None) == (req.evaluate is None):
        raise optim.InvalidInputError(
            "responses: expected exactly one of `responses` and `evaluate`", field="responses"
        )
    names = [f.name for f in req.factors]

    def where(f: str | None) -> str:
        if f == "columns":
            return "factors"
        if f in TaguchiRequest.model_fields:
            return f
        if f and f.startswith("levels.") and f[7:] in names:
            return f"factors.{names.index(f[7:])}.levels"
        return {
            "y": "responses",
            "array": "array",
            "pool": "pool",
            "kind": "kind",
            "levels": "factors",
            "names": "factors",
            "factors": "factors",
            "runs": "factors",
        }.get(f or "", "body")

    confirmation = None
    with _fields(where):
        if req.evaluate is not None:
            preset, spec, base = _model(req.evaluate, "evaluate")
            run = exp.taguchi_on_model(
                req.array,
                levels,
                preset,
                columns=cols,
                spec=spec,
                base=base,
                kind=req.kind,
                pool=req.pool,
            )
            L, Z, Y, res, confirmation = (
                run.levels,
                run.values,
                run.y[:, None],
                run.result,
                run.confirmation,
            )
        else:
            responses = cast(list[list[float]], req.responses)  # given: checked above
            L, Z = assign_levels(req.array, levels, cols)
            if (
                len(responses) != L.shape[0]
                or len({len(r) for r in responses}) != 1
                or not responses[0]
            ):
                raise optim.InvalidInputError(
                    f"responses: expected {L.shape[0]} runs with the same number (>= 1) of "
                    f"replicates, got {len(responses)} runs",
                    field="responses",
                )
            Y = np.asarray(responses, dtype=float)
            res = analyse(L, Y, list(levels), kind=req.kind, pool=req.pool)
    return TaguchiResponse(
        levels=L.tolist(),
        values=Z.tolist(),
        responses=Y.tolist(),
        sn_db=res.sn.tolist(),
        tables=[
            LevelTableOut(
                factor=t.factor,
                means=t.means.tolist(),
                sn_db=t.sn.tolist(),
                delta_mean=t.delta_mean,
                delta_sn_db=t.delta_sn,
                rank_mean=t.rank_mean,
                rank_sn=t.rank_sn,
                effect=_opt(t.effect),
                best_level=t.best_level,
            )
            for t in res.tables
        ],
        anova=[
            TaguchiAnovaOut(
                source=r.source,
                ss=r.ss,
                df=r.df,
                ms=_opt(r.ms),
                f=_opt(r.f),
                p=_opt(r.p),
                pure_ss=r.pure_ss,
                contribution_percent=r.contribution_percent,
                raw_percent=r.raw_percent,
                pooled=r.pooled,
            )
            for r in res.anova
        ],
        optimum_levels=res.optimum_levels,
        predicted_mean=res.predicted_mean,
        predicted_sn_db=res.predicted_sn,
        best_run=res.best_run,
        confirmation=_opt(confirmation),
        notes=res.notes,
    )


# -- optimisation ---------------------------------------------------------------------


def _problem(req: OptimiseRequest) -> DesignProblem:
    with _fields(lambda _f: "preset"):
        preset = optim.get_preset(req.preset)
    if req.supported_mass is not None:
        preset = dataclasses.replace(preset, supported_mass=req.supported_mass)
    c = req.constraints
    with _fields(_under("constraints", tuple(type(c).model_fields))):
        cs = (
            ConstraintSettings.model_validity_only()
            if c.mode == "model-validity"
            else ConstraintSettings(**c.model_dump(exclude={"mode"}))
        )
    o = req.objective
    with _fields(
        lambda f: (
            "objective.daily_duration_h"
            if f == "daily_duration"
            else _under("objective", tuple(type(o).model_fields))(f)
        )
    ):
        objective = Objective(
            kind=o.kind,
            frequency_hz=o.frequency_hz,
            band_hz=o.band_hz,
            dof=o.dof,
            reference=o.reference,
            grid_points=o.grid_points,
            road_class=o.road.road_class,
            speed=o.road.speed,
            weighting=o.weighting,
            daily_duration=o.daily_duration_h * 3600,
        )

    def where(f: str | None) -> str:
        head = (f or "").split(".")[0]
        if head in ("free", "bounds", "fixed"):
            return f or head
        if head in optim.DESIGN_VARIABLES:
            return (
                f"bounds.{head}"
                if head in req.bounds
                else f"fixed.{head}"
                if req.fixed
                else "bounds"
            )
        return "body"

    with _fields(where):
        fixed = optim.Design(**req.fixed.model_dump()) if req.fixed else optim.TAGUCHI_RUN1
        # keyed by str (the request's keys are the design variables' Literal)
        bounds: dict[str, tuple[float, float]] = {k: v for k, v in (req.bounds or {}).items()}
        return DesignProblem(
            preset=preset,
            free=tuple(req.free) if req.free else optim.DESIGN_VARIABLES,
            bounds=bounds,
            objective=objective,
            fixed=fixed,
            settings=cs,
        )


def check_optimise(req: OptimiseRequest, cfg: Settings) -> None:
    """Refuse up front what the settings do not allow."""
    if req.time_limit_s > cfg.max_solver_seconds:
        raise optim.InvalidInputError(
            f"time_limit_s: expected at most {cfg.max_solver_seconds} "
            f"(SEATOPT_MAX_SOLVER_SECONDS), got {req.time_limit_s}",
            field="time_limit_s",
        )
    _problem(req)


def optimise(
    req: OptimiseRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> OptimiseResponse:
    """Optimise the design; infeasible or failed solves are a result with a status."""
    problem = _problem(req)
    with _fields(
        lambda f: (
            f
            if f in ("free", "method", "starts", "basins", "screening", "generations", "pop_size")
            else "body"
        )
    ):
        res = run_optimise(
            problem,
            req.method,
            seed=req.seed,
            starts=req.starts,
            basins=req.basins,
            screening=req.screening,
            pop_size=req.pop_size,
            generations=req.generations,
            time_limit=req.time_limit_s,
            progress=progress,
            should_stop=should_stop,
        )
    return OptimiseResponse(**result_dict(res))


# -- comfort and simulation -----------------------------------------------------------


def _hours(h: float) -> float | None:
    return None if not np.isfinite(h) else float(h)


def _ride(r: RideComfort) -> ComfortOut:
    return ComfortOut(
        weighting=r.weighting,
        aw=r.aw,
        vdv=None,
        mtvv=None,
        crest_factor=None,
        a8=r.a8,
        vdv_daily=None,
        evdv_daily=r.evdv,
        vdv_gaussian_daily=r.vdv_gaussian,
        hours_to_action=_hours(r.hours_to_action),
        hours_to_limit=_hours(r.hours_to_limit),
        comfort=r.comfort,
        additional_methods=None,
        seat=r.seat,
    )


def _metrics(m: ComfortMetrics, seat: float | None = None) -> ComfortOut:
    return ComfortOut(
        weighting=m.weighting,
        aw=m.aw,
        vdv=m.vdv,
        mtvv=m.mtvv,
        crest_factor=_opt(m.crest_factor),
        a8=m.a8,
        vdv_daily=_opt(m.vdv_daily),
        evdv_daily=m.evdv_daily,
        hours_to_action=_hours(m.hours_to_action),
        hours_to_limit=_hours(m.hours_to_limit),
        comfort=m.comfort,
        additional_methods=m.additional_methods,
        seat=seat,
        offset=m.offset,
    )


def check_comfort(req: ComfortRequest, cfg: Settings) -> None:
    """Refuse signals over SEATOPT_MAX_SIGNAL_SAMPLES before computing."""
    for name, sig in (
        ("signal", req.signal),
        ("x", req.x),
        ("y", req.y),
        ("z", req.z),
        ("base_signal", req.base_signal),
    ):
        if sig is not None and len(sig) > cfg.max_signal_samples:
            raise optim.InvalidInputError(
                f"{name}: expected at most {cfg.max_signal_samples} samples "
                f"(SEATOPT_MAX_SIGNAL_SAMPLES), got {len(sig)}",
                field=name,
            )


def _guidance(g: HealthGuidance) -> list[GuidanceZoneOut]:
    return [
        GuidanceZoneOut(
            form=z.form,
            quantity=z.quantity,
            value=z.value,
            lower=z.lower,
            upper=z.upper,
            zone=z.zone,
        )
        for z in (g.b1, g.b2)
    ]


def comfort(req: ComfortRequest) -> ComfortResponse:
    """ISO 2631-1 evaluation of an uploaded signal (and SEAT with a base), or of x, y, z
    signals with the vibration total value; Annex B health guidance for the exposure."""
    axes = {a: v for a, v in (("x", req.x), ("y", req.y), ("z", req.z)) if v is not None}
    if (req.signal is None) == (not axes):
        raise optim.InvalidInputError(
            "signal: expected either `signal` or any of `x`, `y`, `z`", field="signal"
        )
    T = req.daily_duration_h * 3600
    where = {
        "sample_rate": "sample_rate",
        "kind": "weighting",
        "offset": "offset",
        "purpose": "purpose",
        "daily_duration": "daily_duration_h",
    }
    if axes:
        if req.base_signal is not None:
            raise optim.InvalidInputError(
                "base_signal: expected with `signal` only", field="base_signal"
            )
        with _fields(lambda f: where.get(f or "", f if f in axes else next(iter(axes)))):
            ev = evaluate_axes(
                {a: np.asarray(v, float) for a, v in axes.items()},
                req.sample_rate,
                purpose=req.purpose,
                daily_duration=T,
                offset=req.offset,
            )
        top = _metrics(ev.axes[ev.dominant_axis])
        return ComfortResponse(
            **top.model_dump(),
            axes={a: _metrics(m) for a, m in ev.axes.items()},
            k_factors=ev.k,
            vibration_total_value=ev.vibration_total_value,
            dominant_axis=ev.dominant_axis,
            health_guidance=None if ev.guidance is None else _guidance(ev.guidance),
        )
    a = np.asarray(req.signal, dtype=float)
    with _fields(lambda f: where.get(f or "", "signal")):
        m = comfort_metrics(
            a,
            req.sample_rate,
            kind=req.weighting,
            weighted=req.weighted,
            daily_duration=T,
            offset=req.offset,
        )
    seat = None
    if req.base_signal is not None:
        with _fields(lambda f: "sample_rate" if f == "sample_rate" else "base_signal"):
            seat = seat_from_signals(
                a,
                np.asarray(req.base_signal, float),
                req.sample_rate,
                req.weighting,
                offset=req.offset,
            )
    return ComfortResponse(
        **_metrics(m, _opt(seat)).model_dump(), health_guidance=_guidance(health_guidance(m.aw, T))
    )


def check_simulate(req: SimulateRequest, cfg: Settings) -> None:
    """Refuse simulations whose memory or response would exceed the settings."""
    n = math.ceil(req.duration * req.sample_rate)
    if n > cfg.max_simulate_samples:
        raise optim.InvalidInputError(
            f"duration: expected duration x sample_rate at most {cfg.max_simulate_samples} "
            f"samples (SEATOPT_MAX_SIMULATE_SAMPLES), got {req.duration:g} s x "
            f"{req.sample_rate:g} Hz = {n}",
            field="duration",
        )
    returned = math.ceil(n / req.decimate)
    if returned > cfg.max_response_samples:
        raise optim.InvalidInputError(
            f"decimate: expected at most {cfg.max_response_samples} returned samples "
            f"(SEATOPT_MAX_RESPONSE_SAMPLES), got {n} / {req.decimate} = {returned}; raise "
            "`decimate`",
            field="decimate",
        )


def simulate(
    req: SimulateRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> SimulateResponse:
    """Head acceleration on a generated ISO 8608 road or over a half-sine bump."""
    params = _resolve(req.preset, req.design)
    T = req.daily_duration_h * 3600
    dt = 1.0 / req.sample_rate
    psd = None
    where = {
        "duration": "duration",
        "sample_rate": "sample_rate",
        "seed": "seed",
        "method": "method",
        "speed": "road.speed",
        "road_class": "road.road_class",
        "height": "bump_height",
        "length": "bump_length",
    }
    with _fields(lambda f: where.get(f or "", "body")):
        if req.input == "road":
            sim = simulate_ride(
                params,
                req.road.road_class,
                req.road.speed,
                duration=req.duration,
                sample_rate=req.sample_rate,
                method=req.method,
                seed=req.seed,
                kind=req.weighting,
                daily_duration=T,
                should_stop=should_stop,
            )
            t, z, acc = sim.time, sim.road.height[sim.start :], sim.head_acceleration
            metrics = sim.metrics
            _check_stop(should_stop, "the ride simulation was cancelled")
            psd = _ride(
                ride_comfort(
                    params,
                    req.road.road_class,
                    req.road.speed,
                    kind=req.weighting,
                    daily_duration=T,
                )
            )
        else:
            t, z = half_sine_bump(
                req.bump_height, req.bump_length, req.road.speed, req.duration, dt
            )
            acc = simulate_time(params, z, dt, should_stop=should_stop).head_acceleration()
            _check_stop(should_stop, "the ride simulation was cancelled")
            metrics = comfort_metrics(acc, req.sample_rate, kind=req.weighting, daily_duration=T)
    if progress:
        progress(1)
    step = req.decimate
    return SimulateResponse(
        time=t[::step].tolist(),
        road=z[::step].tolist(),
        head_acceleration=acc[::step].tolist(),
        metrics=_metrics(metrics),
        psd_metrics=psd,
    )


# -- the study ------------------------------------------------------------------------


def study(
    req: StudyRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> StudyResponse:
    """The end-to-end study (``seatopt study``) without plots."""
    from optim.reports.study import run_study

    report = run_study(
        None, progress=progress, starts=req.starts, seed=req.seed, should_stop=should_stop
    )
    return StudyResponse(
        methods=[
            MethodOut(
                method=r.method,
                design=DesignIn(**r.design),
                at_4hz=r.at_4hz,
                band_peak=r.band_peak,
                band_peak_hz=r.band_peak_hz,
                evaluations=r.evaluations,
                wall_time=r.wall_time,
                feasible=r.feasible,
                violated=r.violated,
                status=r.status,
                aw=r.comfort.aw,
                a8=r.comfort.a8,
            )
            for r in report.methods
        ],
        report=report.format(),
    )


# -- robust design ----------------------------------------------------------------------


def check_robust(req: RobustRequest | ParetoRequest, cfg: Settings) -> None:
    """Refuse a budget over SEATOPT_MAX_ROBUST_SECONDS and a bad population or mix."""
    if req.time_limit_s > cfg.max_robust_seconds:
        raise optim.InvalidInputError(
            f"time_limit_s: expected at most {cfg.max_robust_seconds} "
            f"(SEATOPT_MAX_ROBUST_SECONDS), got {req.time_limit_s}",
            field="time_limit_s",
        )
    req.to_domain()


def robust(
    req: RobustRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> RobustResponse:
    """Nominal and robust optima for a population of occupants on a road mix, each
    evaluated for every occupant and scenario."""
    from optim.robust.comparison import compare_robust

    c = compare_robust(
        req.to_domain(),
        seed=req.seed,
        starts=req.starts,
        basins=req.basins,
        screening=req.screening,
        ga=req.ga,
        taguchi=req.taguchi,
        ga_pop_size=req.ga_pop_size,
        ga_generations=req.ga_generations,
        time_limit=float(req.time_limit_s),
        should_stop=should_stop,
    )
    if progress:
        progress(1)
    return RobustResponse(**jsonable(c.as_dict()))


def pareto(
    req: ParetoRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> ParetoResponse:
    """The comfort-travel Pareto front by the epsilon-constraint NLP and by NSGA-II."""
    from optim.robust.pareto import compare_fronts

    c = compare_fronts(
        req.to_domain(),
        points=req.front_points,
        min_ratio=req.min_ratio,
        seed=req.seed,
        screening=req.screening,
        basins=max(req.basins, 1),
        pop_size=req.pop_size,
        generations=req.generations,
        time_limit=float(req.time_limit_s) / 2,
        should_stop=should_stop,
    )
    if progress:
        progress(1)
    return ParetoResponse(**jsonable(c.as_dict()))


# -- sweeps -----------------------------------------------------------------------------


def _sweep_designs(req: SweepRequest, k: int) -> np.ndarray:
    from optim.robust.sweep import sample_design

    return sample_design(k, req.sampler, req.designs, seed=req.seed, levels=req.levels)


def _chunk_executor() -> contextlib.AbstractContextManager[Any]:
    """Where a sweep job's chunks run: in this process for a local worker, as tasks
    of the same cluster (``worker_client``: this task leaves the worker's thread
    pool while it waits) for a job running on a Dask worker."""
    try:
        from distributed import get_worker, worker_client

        get_worker()
    except (ImportError, ValueError):  # not on a Dask worker
        return contextlib.nullcontext("local")
    return worker_client()


def check_sweep(req: SweepRequest) -> None:
    """Refuse a bad problem and a table over :data:`MAX_SWEEP_ROWS` rows."""
    rp = req.to_domain()
    U = _sweep_designs(req, len(rp.free))
    rows = len(U) * len(rp.population) * len(rp.scenarios)
    if rows > MAX_SWEEP_ROWS:
        raise optim.InvalidInputError(
            f"designs: expected at most {MAX_SWEEP_ROWS} rows (designs x occupants x "
            f"scenarios) in a job, got {len(U)} x {len(rp.population)} x "
            f"{len(rp.scenarios)} = {rows}; write larger sweeps to Parquet with "
            "`seatopt sweep`",
            field="designs",
        )


def sweep_chunks(req: SweepRequest) -> int:
    """Chunks of a sweep (its progress total)."""
    k = len(req.free) if req.free else len(optim.DESIGN_VARIABLES)
    return -(-len(_sweep_designs(req, k)) // req.chunk_size)


def sweep(
    req: SweepRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> SweepResponse:
    """A sample of the design space x occupants x scenarios, as a table."""
    from optim.robust.sweep import objective_column
    from optim.robust.sweep import sweep as run_sweep

    rp = req.to_domain()
    with _chunk_executor() as executor:
        res = run_sweep(
            rp,
            _sweep_designs(req, len(rp.free)),
            chunk_size=req.chunk_size,
            executor=executor,
            progress=progress,
            should_stop=should_stop,
        )
    columns = {}
    for name, col in (res.columns or {}).items():
        if col.dtype.kind == "f":
            columns[name] = [float(v) if math.isfinite(v) else None for v in col.tolist()]
        else:
            columns[name] = col.tolist()
    return SweepResponse(
        rows=res.rows,
        designs=res.designs,
        chunks=res.chunks,
        feasible=res.feasible,
        objective=objective_column(rp.base.objective.kind),
        columns=columns,
    )


# -- jobs -----------------------------------------------------------------------------


def check(kind: str, req: Any, cfg: Settings) -> None:
    """The up-front checks of an operation (the same for a job as for the route)."""
    if kind == "optimise":
        check_optimise(req, cfg)
    elif kind == "simulate":
        check_simulate(req, cfg)
    elif kind == "doe":
        _build(req)
    elif kind in ("robust", "pareto"):
        check_robust(req, cfg)
    elif kind == "sweep":
        check_sweep(req)


def plan(kind: str, req: Any) -> tuple[int, str]:
    """Progress total and unit of a job."""
    if kind == "optimise":
        if req.method == "nlp":
            return req.starts + (req.basins if req.screening > 0 else 0), "starts"
        if req.method == "ga":
            return req.generations, "generations"
        return 1, "steps"
    if kind == "study":
        from optim.reports.study import STUDY_STEPS

        return STUDY_STEPS, "steps"
    if kind == "doe":
        return doe_runs(req), "runs"
    if kind == "sweep":
        return sweep_chunks(req), "chunks"
    return 1, "steps"


def run(
    kind: str,
    request: dict[str, Any],
    progress: Progress | None = None,
    should_stop: StopCheck | None = None,
) -> dict[str, Any]:
    """Run a job's operation on its JSON request; the JSON result.

    Raises
    ------
    optim.Cancelled
        If ``should_stop`` stopped the work.
    """
    req: Any = REQUESTS[kind].model_validate(request)  # the model of ``kind``
    out: BaseModel
    if kind == "optimise":
        out = optimise(req, progress, should_stop)
        if out.status == "cancelled":
            raise optim.Cancelled("the optimisation was cancelled")
    elif kind == "study":
        out = study(req, progress, should_stop)
    elif kind == "doe":
        out = doe(req, progress, should_stop)
    elif kind == "robust":
        out = robust(req, progress, should_stop)
    elif kind == "pareto":
        out = pareto(req, progress, should_stop)
    elif kind == "sweep":
        out = sweep(req, progress, should_stop)
    else:
        out = simulate(req, progress, should_stop)
    return out.model_dump(mode="json")


# -- figures --------------------------------------------------------------------------


def transmissibility_figure(req) -> bytes:
    """PNG or SVG bytes of the transmissibility of the chosen DOFs."""
    from optim.reports.plotting import plot_transmissibility

    params = _resolve(req.preset, req.design, req.parameters)
    label = "parameters" if req.parameters else ("design" if req.design else req.preset)
    buf = io.BytesIO()
    with _fields(lambda _f: "band_hz"):
        plot_transmissibility(
            {label: params},
            buf,
            dof=req.dofs,
            reference=req.reference,
            band_hz=req.band_hz,
            format=req.format,
        )
    return buf.getvalue()


def ride_figure(req) -> bytes:
    """PNG or SVG bytes of the head acceleration time history of a simulation."""
    from optim.reports.plotting import plot_head_acceleration, ride_title

    sim = SimulateRequest.model_validate(req.model_dump(exclude={"format"}))
    out = simulate(sim.model_copy(update={"decimate": 1}))
    buf = io.BytesIO()
    title = (
        ride_title(req.road.road_class, req.road.speed)
        if req.input == "road"
        else f"Head acceleration over a {req.bump_height:g} m bump at {req.road.speed:g} m/s"
    )
    plot_head_acceleration(
        np.asarray(out.time),
        np.asarray(out.head_acceleration),
        req.sample_rate,
        buf,
        title=title,
        format=req.format,
    )
    return buf.getvalue()


def study_figure(result: dict[str, Any], fmt: str) -> bytes:
    """PNG or SVG bytes of a study result's methods comparison."""
    from optim.reports.study import plot_methods

    buf = io.BytesIO()
    plot_methods({m["method"]: m["design"] for m in result["methods"]}, buf, format=fmt)
    return buf.getvalue()

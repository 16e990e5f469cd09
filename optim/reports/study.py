"""The end-to-end study that ``seatopt study`` runs on built-in defaults.

1. Baseline: the study's Taguchi run 1 on both presets, head/road peaks
   beside the study's reported ones, and each preset's ride comfort.
2. Directional checks (the study's sec. 4.4): the change of the 4 Hz
   head/road magnitude when one design variable of run 1 is scaled by
   0.8 ... 1.2 ([`DIRECTIONAL_FACTORS`][optim.reports.study.DIRECTIONAL_FACTORS]).
3. RSM: a central composite design over the four cushion factors within the
   study's bounds, evaluated on the model (4 Hz head/road magnitude), a
   quadratic fit, its ANOVA, fit statistics and canonical analysis.
4. Taguchi: the L8 over the seven factors at the study's run-1 levels and
   second levels chosen below, effects, ranking and percent contribution.
5. Methods: the RSM-QP and Taguchi designs beside the NLP and GA optima
   (bounds only and fully constrained, 4 Hz, band peak and A(8)
   objectives), each evaluated on the physics model, with its ride comfort
   on an ISO 8608 class C road at 20 m/s.

Each part is printed beside the study's reported values, signs and rankings
([`StudyReport.format`][optim.reports.study.StudyReport.format]);
[`optim.reports.markdown`][optim.reports.markdown] writes the same results as the Markdown tables
of the documentation's fidelity page."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from optim.comfort.ride import RideComfort, ride_comfort
from optim.doe.designs import DesignSpace, Factor, ccd_alpha
from optim.doe.experiments import TaguchiOnModel, build_design, rsm_on_model, taguchi_on_model
from optim.doe.rsm import ResponseSurface, SequentialRow, sequential_model_ss
from optim.errors import Cancelled, InfeasibleDesignError
from optim.physics.design import DESIGN_SYMBOLS, DESIGN_VARIABLES, TAGUCHI_RUN1, Design, Preset
from optim.physics.presets import PRESET_NAMES, get_preset
from optim.physics.response import Peak, band_peak, find_peaks, frequency_response, value_at
from optim.problem.constraints import STUDY_REGION, ConstraintSettings, evaluate_constraints
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective
from optim.reports.plotting import plot_transmissibility
from optim.solvers.ga import solve_ga
from optim.solvers.nlp import DEFAULT_STARTS, solve_nlp
from optim.solvers.qp import optimise_surface

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "STUDY_REPORTED_PEAKS",
    "STUDY_RSM_BOUNDS",
    "STUDY_RSM_LINEAR",
    "STUDY_TAGUCHI_EFFECTS",
    "TAGUCHI_LEVELS",
    "DIRECTIONAL_FACTORS",
    "DIRECTIONAL_VARIABLES",
    "BaselineRow",
    "DirectionalChecks",
    "run_directional_checks",
    "RsmStudy",
    "StudyReport",
    "run_rsm_study",
    "run_taguchi_study",
    "MethodRow",
    "run_optimisation_study",
    "run_study",
    "STUDY_STEPS",
    "COINCIDENT_DB",
    "methods_figure",
    "plot_methods",
]

#: The study's baseline head/road peaks (its Fig. 3): (Hz, dB).
STUDY_REPORTED_PEAKS = ((1.39, -16.8276), (3.98, -14.1768))

#: The study's RSM bounds (its Table 2), m.
STUDY_RSM_BOUNDS: dict[str, tuple[float, float]] = {
    "beam_length": (0.004, 0.0117),
    "vertical_length": (0.00254359, 0.00744),
    "horizontal_length": (0.0022, 0.0065),
    "wall_thickness": (0.002, 0.003),
}

#: The study's reported linear coefficients of its coded quadratic (Eq. 8).
STUDY_RSM_LINEAR = {"beam_length": 0.0145, "wall_thickness": -0.0071, "horizontal_length": -0.0045}

#: The study's Taguchi effects, mean(level 2) - mean(level 1) (its Table 9).
STUDY_TAGUCHI_EFFECTS = {
    "spring_stiffness": 0.38,
    "bar_length": 0.28,
    "theta_deg": 0.28,
    "wall_thickness": -0.25,
    "beam_length": -0.06,
    "vertical_length": 0.03,
    "horizontal_length": -0.06,
}

#: L8 levels (the study's parameter-design region; see
#: [`optim.problem.constraints.STUDY_REGION`][optim.problem.constraints.STUDY_REGION] for their
#: provenance).
TAGUCHI_LEVELS: dict[str, tuple[float, float]] = STUDY_REGION


#: Scale factors of the directional checks (the study's sec. 4.4 varies run 1 by 10 %).
DIRECTIONAL_FACTORS = (0.8, 0.9, 0.95, 1.05, 1.1, 1.2)

#: Variables of the directional checks, isolator first.
DIRECTIONAL_VARIABLES = (
    "spring_stiffness",
    "bar_length",
    "theta_deg",
    "wall_thickness",
    "beam_length",
    "vertical_length",
    "horizontal_length",
)


@dataclass(frozen=True, slots=True)
class BaselineRow:
    """Baseline result on one preset (``comfort``: class C road at 20 m/s)."""

    preset: str
    peaks: list[Peak]
    at_4hz: Peak
    band_peak: Peak
    comfort: RideComfort | None = None


@dataclass(frozen=True, slots=True)
class DirectionalChecks:
    """Change of the 4 Hz head/road magnitude when one variable of run 1 is scaled.

    Attributes
    ----------
    baseline : float
        ``|Z5/Z0|`` at 4 Hz of run 1.
    factors : tuple of float
    changes : dict variable -> list of (float or str)
        Change from the baseline per factor, or why the design cannot be
        built (``"snap-through"``, ``"infeasible"``).
    """

    baseline: float
    factors: tuple[float, ...]
    changes: dict[str, list[float | str]]


def run_directional_checks(
    preset: Preset, factors: tuple[float, ...] = DIRECTIONAL_FACTORS
) -> DirectionalChecks:
    """The study's directional checks around run 1 on one preset."""
    base = value_at(TAGUCHI_RUN1.parameters(preset), 4.0).magnitude
    changes: dict[str, list[float | str]] = {}
    for name in DIRECTIONAL_VARIABLES:
        row: list[float | str] = []
        for fac in factors:
            d = TAGUCHI_RUN1.replace(**{name: getattr(TAGUCHI_RUN1, name) * fac})
            try:
                row.append(value_at(d.parameters(preset), 4.0).magnitude - base)
            except InfeasibleDesignError as exc:
                row.append("snap-through" if "snap" in str(exc) else "infeasible")
        changes[name] = row
    return DirectionalChecks(baseline=base, factors=tuple(factors), changes=changes)


@dataclass(frozen=True, slots=True)
class RsmStudy:
    """CCD + quadratic RSM on the model."""

    space: DesignSpace
    X: np.ndarray
    y: np.ndarray
    surface: ResponseSurface
    sequential: list[SequentialRow]
    alpha: float  # rotatable alpha relative to the cube


def _rank(d: dict[str, float]) -> dict[str, int]:
    order = sorted(d, key=lambda k: -abs(d[k]))
    return {k: i + 1 for i, k in enumerate(order)}


def run_rsm_study(preset: Preset, center: int = 6) -> RsmStudy:
    """The study's CCD over l = m, d, L, t with the 4 Hz head response.

    A rotatable CCD (alpha = 2 for four factors) with its axial points on the
    study's bounds (``bounds_at="axial"``): with the bounds at +-1 the axial
    points would reach l = 0.15 mm, outside any printable cell.
    """
    space = DesignSpace(
        tuple(
            Factor(name=n, low=lo, high=hi, units="m") for n, (lo, hi) in STUDY_RSM_BOUNDS.items()
        )
    )
    built = build_design(space, "ccd", alpha="rotatable", center=center, bounds_at="axial")
    y, rs = rsm_on_model(built, preset, names=[DESIGN_SYMBOLS[n] for n in space.names])
    return RsmStudy(
        space=space,
        X=built.coded,
        y=y,
        surface=rs,
        sequential=sequential_model_ss(built.coded, y),
        alpha=ccd_alpha(4, "rotatable"),
    )


def run_taguchi_study(preset: Preset) -> TaguchiOnModel:
    """The study's L8 over the seven factors, smaller-the-better at 4 Hz."""
    return taguchi_on_model("L8", TAGUCHI_LEVELS, preset, labels=DESIGN_SYMBOLS)


@dataclass(frozen=True, slots=True)
class MethodRow:
    """One method of the comparison table, evaluated on the physics model."""

    method: str
    design: dict[str, float]
    at_4hz: float
    band_peak: float
    band_peak_hz: float
    evaluations: int
    wall_time: float
    feasible: bool
    violated: list[str]
    status: str
    comfort: RideComfort


def _row(
    method: str,
    design: dict[str, float],
    preset: Preset,
    evaluations: int,
    wall: float,
    status: str,
    settings: ConstraintSettings,
) -> MethodRow:
    d = Design(**design)
    p = d.parameters(preset)
    bp = band_peak(p, band_hz=(0.5, 20.0))
    rows = evaluate_constraints(d, preset, settings)
    return MethodRow(
        method=method,
        design=design,
        at_4hz=value_at(p, 4.0).magnitude,
        band_peak=bp.magnitude,
        band_peak_hz=bp.frequency_hz,
        evaluations=evaluations,
        wall_time=wall,
        feasible=all(r.satisfied for r in rows),
        violated=[r.name for r in rows if not r.satisfied],
        status=status,
        comfort=ride_comfort(p, "C", 20.0),
    )


def _check(should_stop: Callable[[], bool] | None) -> None:
    if should_stop is not None and should_stop():
        raise Cancelled("the study was cancelled")


#: Steps of [`run_study`][optim.reports.study.run_study] reported to its ``progress`` callable:
#: the baseline, the directional checks, the RSM, the Taguchi experiment and the six solver runs
#: of the methods table.
STUDY_STEPS = 10


def run_optimisation_study(
    preset: Preset,
    rsm: RsmStudy,
    tag: TaguchiOnModel,
    *,
    starts: int = DEFAULT_STARTS,
    seed: int = 0,
    progress=None,
    should_stop: Callable[[], bool] | None = None,
    on_step: Callable[[], None] | None = None,
) -> list[MethodRow]:
    """Baseline, RSM-QP, Taguchi, NLP and GA on one table.

    The study's RSM and Taguchi results respect only the variable bounds, so the NLP and GA first
    run like for like: the study's 4 Hz objective over all seven variables within
    [`optim.problem.constraints.DEFAULT_BOUNDS`][optim.problem.constraints.DEFAULT_BOUNDS] with only
    what the model needs (walls apart, isolator on its stable branch). They then run with every
    design constraint, and a last NLP minimises the 0.5-20 Hz band peak to show what the 4 Hz
    optimum leaves elsewhere.

    ``progress`` is passed to each solver (finished starts or generations of that
    run); ``on_step`` is called after each solver run; ``should_stop`` is checked
    between runs (and passed to the solvers), raising [`Cancelled`][optim.errors.Cancelled].
    """
    full = ConstraintSettings()
    loose = ConstraintSettings.model_validity_only()
    base = TAGUCHI_RUN1.as_dict()
    rows = [_row("baseline (run 1)", base, preset, 1, 0.0, "-", full)]
    t0 = time.perf_counter()

    def confirm(actual: dict[str, float]) -> float:
        return value_at(TAGUCHI_RUN1.replace(**actual).parameters(preset), 4.0).magnitude

    qp = optimise_surface(rsm.surface, confirm=confirm)
    rows.append(
        _row(
            f"RSM-QP ({qp.stats['path'].split(':')[0]}, cushion)",
            base | cast(dict[str, float], qp.design),  # the study's surface has an optimum
            preset,
            len(rsm.y) + 1,
            time.perf_counter() - t0,
            qp.status,
            full,
        )
    )
    names = list(TAGUCHI_LEVELS)
    best_run = dict(zip(names, map(float, tag.values[tag.result.best_run]), strict=True))
    rows.append(_row("Taguchi best run", best_run, preset, len(tag.y), 0.0, "-", full))
    pred = {n: TAGUCHI_LEVELS[n][tag.result.optimum_levels[DESIGN_SYMBOLS[n]]] for n in names}
    rows.append(_row("Taguchi predicted optimum", pred, preset, len(tag.y) + 1, 0.0, "-", full))
    runs = [
        ("NLP 4 Hz, bounds only", Objective(), loose, "nlp"),
        ("GA 4 Hz, bounds only", Objective(), loose, "ga"),
        ("NLP 4 Hz, constrained", Objective(), full, "nlp"),
        ("GA 4 Hz, constrained", Objective(), full, "ga"),
        ("NLP band peak, constr.", Objective(kind="band_peak"), full, "nlp"),
        ("NLP A(8) class C, constr.", Objective(kind="a8"), full, "nlp"),
    ]
    for label, obj, settings, method in runs:
        _check(should_stop)
        pb = DesignProblem(preset=preset, objective=obj, settings=settings)
        solver = solve_nlp if method == "nlp" else solve_ga
        kw: dict[str, Any] = {"starts": starts} if method == "nlp" else {}
        res = solver(pb, seed=seed, progress=progress, should_stop=should_stop, **kw)
        if res.status == "cancelled":
            raise Cancelled("the study was cancelled")
        # _row needs a design: a run without one (never seen in the study) fails there
        design = cast(dict[str, float], res.design)
        rows.append(_row(label, design, preset, res.evaluations, res.wall_time, res.status, full))
        if on_step:
            on_step()
    return rows


@dataclass(frozen=True, slots=True)
class StudyReport:
    """Results of [`run_study`][optim.reports.study.run_study]."""

    baseline: list[BaselineRow]
    directional: DirectionalChecks | None = None
    rsm: RsmStudy | None = None
    taguchi: TaguchiOnModel | None = None
    methods: list[MethodRow] = field(default_factory=list)
    plot: Path | None = None
    methods_plot: Path | None = None

    def format(self) -> str:
        """Plain-text tables for a terminal."""
        out = [
            "== Baseline (study Taguchi run 1), head / road displacement transmissibility",
            f"{'preset':<18} {'peak Hz':>8} {'|T|':>8} {'dB':>8}",
        ]
        for row in self.baseline:
            for pk in row.peaks:
                out.append(
                    f"{row.preset:<18} {pk.frequency_hz:8.3f} {pk.magnitude:8.4f} "
                    f"{pk.level_db:8.3f}"
                )
            out.append(
                f"{row.preset:<18} {'@4 Hz':>8} {row.at_4hz.magnitude:8.4f} "
                f"{row.at_4hz.level_db:8.3f}"
            )
            out.append(
                f"{row.preset:<18} {'band max':>8} {row.band_peak.magnitude:8.4f} "
                f"{row.band_peak.level_db:8.3f}  (0.5-20 Hz, at "
                f"{row.band_peak.frequency_hz:.3f} Hz)"
            )
        out.append(
            "study (reported)   "
            + "  ".join(f"{f:.2f} Hz {db:.4f} dB" for f, db in STUDY_REPORTED_PEAKS)
        )
        cal = next((r for r in self.baseline if r.preset == "study-calibrated"), None)
        if cal and len(cal.peaks) >= 2:
            offs = [
                pk.level_db - db
                for pk, (_, db) in zip(cal.peaks, STUDY_REPORTED_PEAKS, strict=False)
            ]
            out.append(
                "study-calibrated level offset vs study: "
                + ", ".join(f"{o:+.2f} dB" for o in offs)
                + " (the study's dB cannot be a displacement ratio; see docs/fidelity.md)"
            )
        if self.directional:
            d = self.directional
            out += [
                "",
                f"== Directional checks (study-calibrated, run 1 scaled): change of "
                f"|Z5/Z0| at 4 Hz from {d.baseline:.4f}",
                f"{'variable':<8} " + " ".join(f"{'x' + format(f, 'g'):>12}" for f in d.factors),
            ]
            for name, change in d.changes.items():
                out.append(
                    f"{DESIGN_SYMBOLS[name]:<8} "
                    + " ".join(f"{v:>12}" if isinstance(v, str) else f"{v:+12.3f}" for v in change)
                )
        if self.rsm:
            out += self._format_rsm(self.rsm)
        if self.taguchi:
            out += self._format_taguchi(self.taguchi)
        if self.methods:
            out += self._format_methods(self.methods)
        for p in (self.plot, self.methods_plot):
            if p:
                out.append(f"plot: {p}")
        return "\n".join(out)

    @staticmethod
    def _format_rsm(r: RsmStudy) -> list[str]:
        rs = r.surface
        out = [
            "",
            f"== RSM: rotatable CCD over l=m, d, L, t ({len(r.y)} runs, alpha = "
            f"{r.alpha:g}, axial points on the study's bounds, cube at +-{1 / r.alpha:g}), "
            "response |Z5/Z0| at 4 Hz (study-calibrated)",
            rs.anova().format(),
        ]
        fs = rs.fit_statistics()

        def opt(v: float | None) -> str:
            return "n/a" if v is None else f"{v:.4g}"

        out.append(
            f"Std. Dev. {fs.std_dev:.4g}  Mean {fs.mean:.4g}  C.V.% {fs.cv_percent:.3g}  "
            f"R^2 {fs.r2:.4f}  adj R^2 {fs.adj_r2:.4f}  pred R^2 {opt(fs.pred_r2)}  "
            f"PRESS {opt(fs.press)}  Adeq. precision {opt(fs.adequate_precision)}"
        )
        out.append(
            "sequential model SS: "
            + "; ".join(
                f"{s.source}: p={'-' if s.p is None else f'{s.p:.3g}'}"
                f"{' aliased' if s.aliased else ''}{' (suggested)' if s.suggested else ''}"
                for s in r.sequential
            )
        )
        can = rs.canonical()
        sp = "none" if can.stationary_point is None else np.round(can.stationary_point, 3)
        out.append(
            f"canonical: {can.nature}, stationary point (coded) {sp}, eigenvalues "
            f"{np.round(can.eigenvalues, 4)}"
        )
        coef = dict(zip(r.space.names, rs.coef_[1:5], strict=True))
        ours_rank = _rank({k: coef[k] for k in STUDY_RSM_LINEAR})
        study_rank = _rank(STUDY_RSM_LINEAR)
        out.append(
            f"{'coded linear term':<18} {'study':>9} {'seatopt':>9} {'sign':>6} "
            f"{'rank study/ours':>16}"
        )
        for k, v in STUDY_RSM_LINEAR.items():
            agree = "agree" if np.sign(v) == np.sign(coef[k]) else "differ"
            out.append(
                f"{DESIGN_SYMBOLS[k]:<18} {v:+9.4f} {coef[k]:+9.4f} {agree:>6} "
                f"{study_rank[k]:>8}/{ours_rank[k]}"
            )
        out.append(
            f"{DESIGN_SYMBOLS['vertical_length']:<18} {'n/a':>9} {coef['vertical_length']:+9.4f}"
        )
        return out

    @staticmethod
    def _format_taguchi(t: TaguchiOnModel) -> list[str]:
        res = t.result
        sym = {DESIGN_SYMBOLS[n]: n for n in TAGUCHI_LEVELS}
        out = [
            "",
            "== Taguchi L8 over the seven factors, response |Z5/Z0| at 4 Hz (smaller-the-better)",
            "run  " + " ".join(f"{s:>9}" for s in sym) + f" {'|T| 4 Hz':>9} {'S/N dB':>8}",
        ]
        for i in range(len(t.y)):
            out.append(
                f"{i + 1:<4} "
                + " ".join(f"{v:9.5g}" for v in t.values[i])
                + f" {t.y[i]:9.4f} {res.sn[i]:8.3f}"
            )
        # two-level factors: every effect is a number
        ours = {sym[tb.factor]: cast(float, tb.effect) for tb in res.tables}
        ro, rs_ = _rank(ours), _rank(STUDY_TAGUCHI_EFFECTS)
        out.append(
            f"{'factor':<7} {'effect study':>12} {'seatopt':>9} {'sign':>6} "
            f"{'rank study/ours':>16} {'% contrib':>9} {'% raw SS':>9}"
        )
        contrib = {r.source: r.contribution_percent for r in res.anova}
        raw = {r.source: r.raw_percent for r in res.anova}
        for n, v in STUDY_TAGUCHI_EFFECTS.items():
            agree = "agree" if np.sign(v) == np.sign(ours[n]) else "differ"
            out.append(
                f"{DESIGN_SYMBOLS[n]:<7} {v:+12.3f} {ours[n]:+9.4f} {agree:>6} "
                f"{rs_[n]:>8}/{ro[n]} {contrib[DESIGN_SYMBOLS[n]]:9.2f} "
                f"{raw[DESIGN_SYMBOLS[n]]:9.2f}"
            )
        best = ", ".join(f"{k}=L{v + 1}" for k, v in res.optimum_levels.items())
        out.append(
            f"best run: {res.best_run + 1} (|T| = {t.y[res.best_run]:.4f}); predicted "
            f"optimum {best}: |T| = {res.predicted_mean:.4f} predicted, "
            f"{t.confirmation:.4f} confirmed on the model"
        )
        out += [f"note: {n}" for n in res.notes]
        return out

    @staticmethod
    def _format_methods(rows: list[MethodRow]) -> list[str]:
        sym = [DESIGN_SYMBOLS[n] for n in DESIGN_VARIABLES]
        out = [
            "",
            "== Methods on the physics model (study-calibrated): |Z5/Z0| at 4 Hz and "
            "the 0.5-20 Hz band peak",
            f"{'method':<26} {'4 Hz':>7} {'band pk':>8} {'at Hz':>6} {'evals':>6} "
            f"{'time s':>7} {'feasible':>8}  " + " ".join(f"{s:>8}" for s in sym),
        ]
        for r in rows:
            out.append(
                f"{r.method:<26} {r.at_4hz:7.4f} {r.band_peak:8.4f} "
                f"{r.band_peak_hz:6.2f} {r.evaluations:6d} {r.wall_time:7.2f} "
                f"{'yes' if r.feasible else 'no':>8}  "
                + " ".join(f"{r.design[n]:8.4g}" for n in DESIGN_VARIABLES)
            )
        out.append("feasible: every design constraint of optim.problem.constraints holds")
        for r in rows:
            if r.violated:
                out.append(f"note: {r.method} violates {', '.join(r.violated)}")
        out += [
            "",
            "== Ride comfort of each design: head, Wk, ISO 8608 class C road at 20 m/s, "
            "8 h a day (frequency domain)",
            f"{'method':<26} {'a_w m/s2':>9} {'eVDV 8h':>8} {'A(8)':>7} {'h to EAV':>9} "
            f"{'SEAT':>6}  comfort (ISO 2631-1 Annex C)",
        ]
        for r in rows:
            c = r.comfort
            out.append(
                f"{r.method:<26} {c.aw:9.4f} {c.evdv:8.3f} {c.a8:7.4f} "
                f"{c.hours_to_action:9.3g} {c.seat:6.3f}  {', '.join(c.comfort)}"
            )
        four = next((r for r in rows if r.method == "NLP 4 Hz, constrained"), None)
        band = next((r for r in rows if r.method == "NLP band peak, constr."), None)
        if four and band:
            out.append(
                f"note: the 4 Hz optimum leaves a band peak of {four.band_peak:.4f} at "
                f"{four.band_peak_hz:.2f} Hz, {four.band_peak / band.band_peak:.2f}x the "
                f"band-peak optimum's {band.band_peak:.4f}, whose 4 Hz value is "
                f"{band.at_4hz:.4f}"
            )
        return out


#: Two methods' curves closer than this everywhere (dB) are drawn as coinciding: nested widths.
COINCIDENT_DB = 0.5


def methods_figure(
    designs: dict[str, dict[str, float]], *, feasible: dict[str, bool] | None = None
) -> Figure:
    """The figure of [`plot_methods`][optim.reports.study.plot_methods]: one head / road curve per
    method, every method in the legend. Feasible designs (every constraint of
    [`optim.problem.constraints`][optim.problem.constraints] holds) are solid lines with a filled
    circle at their 0.5-20 Hz band peak, infeasible ones dashed with an open circle. Curves that
    coincide (within [`COINCIDENT_DB`][optim.reports.study.COINCIDENT_DB] over the band) are drawn
    nested, the first widest, so each stays visible, and the legend names the curve each lies on.

    Parameters
    ----------
    designs : mapping method -> design variables (SI, theta in degrees)
    feasible : mapping method -> bool, optional
        Default: [`evaluate_constraints`][optim.problem.constraints.evaluate_constraints] of each
        design on the study-calibrated preset with the default settings.
    """
    from matplotlib.lines import Line2D

    from optim.reports.plotting import new_figure

    cal = get_preset("study-calibrated")
    f = np.geomspace(0.3, 30.0, 800)
    band = (f >= 0.5) & (f <= 20.0)
    names = list(designs)
    params = {m: Design(**designs[m]).parameters(cal) for m in names}
    if feasible is None:
        feasible = {
            m: all(
                r.satisfied
                for r in evaluate_constraints(Design(**designs[m]), cal, ConstraintSettings())
            )
            for m in names
        }
    db = {m: frequency_response(params[m], f).db("head", "road") for m in names}
    # group each curve with the first earlier one it coincides with
    first_of: dict[str, str] = {}
    for i, m in enumerate(names):
        first_of[m] = next(
            (
                first_of[e]
                for e in names[:i]
                if np.max(np.abs(db[m][band] - db[e][band])) < COINCIDENT_DB
            ),
            m,
        )
    groups: dict[str, list[str]] = {}
    for m in names:
        groups.setdefault(first_of[m], []).append(m)
    colours = [f"C{i}" for i in range(10)] + ["black", "0.55", "#8B4513", "#006400"]
    fig = new_figure(12, 5.2)
    ax = fig.subplots()
    for i, m in enumerate(names):
        group = groups[first_of[m]]
        rank = group.index(m)
        ok = bool(feasible.get(m, True))
        label = m if rank == 0 else f"{m} (on {group[0]}'s curve)"
        (line,) = ax.semilogx(
            f,
            db[m],
            color=colours[i % len(colours)],
            lw=1.5 + 2.5 * (len(group) - 1 - rank),
            ls="-" if ok else "--",
            label=label,
            zorder=2 + rank,
        )
        k = int(np.argmax(np.where(band, db[m], -np.inf)))
        ax.plot(
            f[k],
            db[m][k],
            "o",
            ms=6,
            color=line.get_color(),
            mfc=line.get_color() if ok else "white",
            mew=1.5,
            zorder=10 + rank,
        )
    ax.axvline(4.0, color="grey", lw=0.8, ls=":", label="4 Hz (the study's objective)")
    handles, _ = ax.get_legend_handles_labels()
    handles += [
        Line2D([], [], color="0.3", ls="-", marker="o", label="feasible: solid, filled band peak"),
        Line2D(
            [],
            [],
            color="0.3",
            ls="--",
            marker="o",
            mfc="white",
            label="infeasible: dashed, open band peak",
        ),
    ]
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("|Z_head / Z_0| [dB]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("Head / road transmissibility: baseline and each optimum (study-calibrated)")
    fig.tight_layout()
    return fig


def plot_methods(
    designs: dict[str, dict[str, float]],
    path,
    *,
    format: str | None = None,
    feasible: dict[str, bool] | None = None,
):
    """The methods comparison figure: head / road transmissibility of each method's design on the
    study-calibrated preset (``study_methods.png`` of [`run_study`][optim.reports.study.run_study];
    drawn by [`methods_figure`][optim.reports.study.methods_figure]).

    Parameters
    ----------
    designs : mapping method -> design variables (a methods table's designs)
    path : str or Path or binary file
    format : {"png", "svg"}, optional
    feasible : mapping method -> bool, optional
        Whether each design meets the constraints (default: evaluated here).
    """
    from optim.reports.plotting import save_figure

    return save_figure(methods_figure(designs, feasible=feasible), path, format)


def run_study(
    output_dir: str | Path | None = ".",
    progress=None,
    *,
    starts: int = 8,
    seed: int = 0,
    should_stop: Callable[[], bool] | None = None,
) -> StudyReport:
    """Run the study with built-in defaults.

    Parameters
    ----------
    output_dir : str or Path or None
        Where the PNG is written; None writes nothing.
    progress : callable, optional
        Called with the number of finished steps, of
        [`STUDY_STEPS`][optim.reports.study.STUDY_STEPS].
    starts, seed : int
        NLP multistart count and seed of the NLP and GA runs.
    should_stop : callable, optional
        Checked between steps (and inside the NLP and GA runs); when it returns
        True the study stops.

    Raises
    ------
    Cancelled
        If ``should_stop`` returned True.
    """
    done = 0

    def step() -> None:
        nonlocal done
        done += 1
        if progress:
            progress(done)

    _check(should_stop)
    rows, curves = [], {}
    for name in PRESET_NAMES:
        params = TAGUCHI_RUN1.parameters(get_preset(name))
        curves[name] = params
        rows.append(
            BaselineRow(
                preset=name,
                peaks=find_peaks(params, band_hz=(0.5, 20.0)),
                at_4hz=value_at(params, 4.0),
                band_peak=band_peak(params, band_hz=(0.5, 20.0)),
                comfort=ride_comfort(params, "C", 20.0),
            )
        )
    step()
    cal = get_preset("study-calibrated")
    _check(should_stop)
    directional = run_directional_checks(cal)
    step()
    _check(should_stop)
    rsm = run_rsm_study(cal)
    step()
    _check(should_stop)
    tag = run_taguchi_study(cal)
    step()
    methods = run_optimisation_study(
        cal, rsm, tag, starts=starts, seed=seed, should_stop=should_stop, on_step=step
    )
    _check(should_stop)
    plot = mplot = None
    if output_dir is not None:
        out = Path(output_dir)
        out.mkdir(parents=True, exist_ok=True)
        plot = cast(  # written to a path: returns the Path
            Path,
            plot_transmissibility(
                curves, out / "study_baseline.png", title="Baseline (Taguchi run 1): head / road"
            ),
        )
        mplot = plot_methods(
            {r.method: r.design for r in methods},
            out / "study_methods.png",
            feasible={r.method: r.feasible for r in methods},
        )
    return StudyReport(
        baseline=rows,
        directional=directional,
        rsm=rsm,
        taguchi=tag,
        methods=methods,
        plot=plot,
        methods_plot=mplot,
    )

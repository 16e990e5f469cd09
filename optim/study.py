"""The end-to-end study that ``seatopt study`` runs on built-in defaults.

1. Baseline: the study's Taguchi run 1 on both presets, head/road peaks
   beside the study's reported ones.
2. RSM: a central composite design over the four cushion factors within the
   study's bounds, evaluated on the model (4 Hz head/road magnitude), a
   quadratic fit, its ANOVA, fit statistics and canonical analysis.
3. Taguchi: the L8 over the seven factors at the study's run-1 levels and
   second levels chosen below, effects and ranking.

Each part is printed beside the study's reported signs and rankings.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .design import DESIGN_SYMBOLS, TAGUCHI_RUN1, Preset
from .doe import DesignSpace, Factor, ccd_alpha
from .experiments import TaguchiOnModel, build_design, rsm_on_model, taguchi_on_model
from .plotting import plot_transmissibility
from .presets import PRESET_NAMES, get_preset
from .response import Peak, band_peak, find_peaks, value_at
from .rsm import ResponseSurface, SequentialRow, sequential_model_ss

__all__ = [
    "STUDY_REPORTED_PEAKS", "STUDY_RSM_BOUNDS", "STUDY_RSM_LINEAR", "STUDY_TAGUCHI_EFFECTS",
    "TAGUCHI_LEVELS", "BaselineRow", "RsmStudy", "StudyReport",
    "run_rsm_study", "run_taguchi_study", "run_study",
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
STUDY_RSM_LINEAR = {"beam_length": 0.0145, "wall_thickness": -0.0071,
                    "horizontal_length": -0.0045}

#: The study's Taguchi effects, mean(level 2) - mean(level 1) (its Table 9).
STUDY_TAGUCHI_EFFECTS = {
    "spring_stiffness": 0.38, "bar_length": 0.28, "theta_deg": 0.28, "wall_thickness": -0.25,
    "beam_length": -0.06, "vertical_length": 0.03, "horizontal_length": -0.06,
}

#: L8 levels: level 1 is the study's run 1; level 2 of d, L, t is the top of
#: the study's own RSM bounds (so the L8 spans its design space); level 2 of
#: l = m is 7 mm, not 11.7 mm, because the array pairs it with run 1's
#: d = 1.347 mm and the cell walls intersect for l > d / (2 sin 5 deg) =
#: 7.7 mm; level 2 of the isolator is +25 % l_d, +20 % k and +10 deg theta
#: (the study's Table 8 is not public), steps that keep every run on the
#: stable branch under 20 kg per isolator.
TAGUCHI_LEVELS: dict[str, tuple[float, float]] = {
    "beam_length": (0.004, 0.007),
    "vertical_length": (0.001347, 0.00744),
    "horizontal_length": (0.002222, 0.0065),
    "wall_thickness": (0.002, 0.003),
    "bar_length": (0.02, 0.025),
    "spring_stiffness": (50_000.0, 60_000.0),
    "theta_deg": (100.0, 110.0),
}


@dataclass(frozen=True, slots=True)
class BaselineRow:
    """Baseline result on one preset."""

    preset: str
    peaks: list[Peak]
    at_4hz: Peak
    band_peak: Peak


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
    space = DesignSpace(tuple(Factor(name=n, low=lo, high=hi, units="m")
                              for n, (lo, hi) in STUDY_RSM_BOUNDS.items()))
    built = build_design(space, "ccd", alpha="rotatable", center=center, bounds_at="axial")
    y, rs = rsm_on_model(built, preset, names=[DESIGN_SYMBOLS[n] for n in space.names])
    return RsmStudy(space=space, X=built.coded, y=y, surface=rs,
                    sequential=sequential_model_ss(built.coded, y),
                    alpha=ccd_alpha(4, "rotatable"))


def run_taguchi_study(preset: Preset) -> TaguchiOnModel:
    """The study's L8 over the seven factors, smaller-the-better at 4 Hz."""
    return taguchi_on_model("L8", TAGUCHI_LEVELS, preset, labels=DESIGN_SYMBOLS)


@dataclass(frozen=True, slots=True)
class StudyReport:
    """Results of :func:`run_study`."""

    baseline: list[BaselineRow]
    rsm: RsmStudy | None = None
    taguchi: TaguchiOnModel | None = None
    plot: Path | None = None
    lines: list[str] = field(default_factory=list)

    def format(self) -> str:
        """Plain-text tables for a terminal."""
        out = ["== Baseline (study Taguchi run 1), head / road displacement transmissibility",
               f"{'preset':<18} {'peak Hz':>8} {'|T|':>8} {'dB':>8}"]
        for row in self.baseline:
            for pk in row.peaks:
                out.append(f"{row.preset:<18} {pk.frequency_hz:8.3f} {pk.magnitude:8.4f} "
                           f"{pk.level_db:8.3f}")
            out.append(f"{row.preset:<18} {'@4 Hz':>8} {row.at_4hz.magnitude:8.4f} "
                       f"{row.at_4hz.level_db:8.3f}")
            out.append(f"{row.preset:<18} {'band max':>8} {row.band_peak.magnitude:8.4f} "
                       f"{row.band_peak.level_db:8.3f}  (0.5-20 Hz, at "
                       f"{row.band_peak.frequency_hz:.3f} Hz)")
        out.append("study (reported)   " + "  ".join(
            f"{f:.2f} Hz {db:.4f} dB" for f, db in STUDY_REPORTED_PEAKS))
        cal = next((r for r in self.baseline if r.preset == "study-calibrated"), None)
        if cal and len(cal.peaks) >= 2:
            offs = [pk.level_db - db for pk, (_, db) in zip(cal.peaks, STUDY_REPORTED_PEAKS,
                                                            strict=False)]
            out.append("study-calibrated level offset vs study: "
                       + ", ".join(f"{o:+.2f} dB" for o in offs)
                       + " (the study's dB cannot be a displacement ratio; see README)")
        if self.rsm:
            out += self._format_rsm(self.rsm)
        if self.taguchi:
            out += self._format_taguchi(self.taguchi)
        out += self.lines
        if self.plot:
            out.append(f"plot: {self.plot}")
        return "\n".join(out)

    @staticmethod
    def _format_rsm(r: RsmStudy) -> list[str]:
        rs = r.surface
        out = ["", f"== RSM: rotatable CCD over l=m, d, L, t ({len(r.y)} runs, alpha = "
               f"{r.alpha:g}, axial points on the study's bounds, cube at +-{1 / r.alpha:g}), "
               "response |Z5/Z0| at 4 Hz (study-calibrated)", rs.anova().format()]
        fs = rs.fit_statistics()

        def opt(v: float | None) -> str:
            return "n/a" if v is None else f"{v:.4g}"
        out.append(f"Std. Dev. {fs.std_dev:.4g}  Mean {fs.mean:.4g}  C.V.% {fs.cv_percent:.3g}  "
                   f"R^2 {fs.r2:.4f}  adj R^2 {fs.adj_r2:.4f}  pred R^2 {opt(fs.pred_r2)}  "
                   f"PRESS {opt(fs.press)}  Adeq. precision {opt(fs.adequate_precision)}")
        out.append("sequential model SS: " + "; ".join(
            f"{s.source}: p={'-' if s.p is None else f'{s.p:.3g}'}"
            f"{' aliased' if s.aliased else ''}{' (suggested)' if s.suggested else ''}"
            for s in r.sequential))
        can = rs.canonical()
        sp = "none" if can.stationary_point is None else np.round(can.stationary_point, 3)
        out.append(f"canonical: {can.nature}, stationary point (coded) {sp}, eigenvalues "
                   f"{np.round(can.eigenvalues, 4)}")
        coef = dict(zip(r.space.names, rs.coef_[1:5], strict=True))
        ours_rank = _rank({k: coef[k] for k in STUDY_RSM_LINEAR})
        study_rank = _rank(STUDY_RSM_LINEAR)
        out.append(f"{'coded linear term':<18} {'study':>9} {'seatopt':>9} {'sign':>6} "
                   f"{'rank study/ours':>16}")
        for k, v in STUDY_RSM_LINEAR.items():
            agree = "agree" if np.sign(v) == np.sign(coef[k]) else "differ"
            out.append(f"{DESIGN_SYMBOLS[k]:<18} {v:+9.4f} {coef[k]:+9.4f} {agree:>6} "
                       f"{study_rank[k]:>8}/{ours_rank[k]}")
        out.append(f"{DESIGN_SYMBOLS['vertical_length']:<18} {'n/a':>9} "
                   f"{coef['vertical_length']:+9.4f}")
        return out

    @staticmethod
    def _format_taguchi(t: TaguchiOnModel) -> list[str]:
        res = t.result
        sym = {DESIGN_SYMBOLS[n]: n for n in TAGUCHI_LEVELS}
        out = ["", "== Taguchi L8 over the seven factors, response |Z5/Z0| at 4 Hz "
               "(smaller-the-better)",
               "run  " + " ".join(f"{s:>9}" for s in sym) + f" {'|T| 4 Hz':>9} {'S/N dB':>8}"]
        for i in range(len(t.y)):
            out.append(f"{i + 1:<4} " + " ".join(f"{v:9.5g}" for v in t.values[i])
                       + f" {t.y[i]:9.4f} {res.sn[i]:8.3f}")
        ours = {sym[tb.factor]: tb.effect for tb in res.tables}
        ro, rs_ = _rank(ours), _rank(STUDY_TAGUCHI_EFFECTS)
        out.append(f"{'factor':<7} {'effect study':>12} {'seatopt':>9} {'sign':>6} "
                   f"{'rank study/ours':>16} {'% contrib':>9}")
        contrib = {r.source: r.contribution_percent for r in res.anova}
        for n, v in STUDY_TAGUCHI_EFFECTS.items():
            agree = "agree" if np.sign(v) == np.sign(ours[n]) else "differ"
            out.append(f"{DESIGN_SYMBOLS[n]:<7} {v:+12.3f} {ours[n]:+9.4f} {agree:>6} "
                       f"{rs_[n]:>8}/{ro[n]} {contrib[DESIGN_SYMBOLS[n]]:9.2f}")
        best = ", ".join(f"{k}=L{v + 1}" for k, v in res.optimum_levels.items())
        out.append(f"best run: {res.best_run + 1} (|T| = {t.y[res.best_run]:.4f}); predicted "
                   f"optimum {best}: |T| = {res.predicted_mean:.4f} predicted, "
                   f"{t.confirmation:.4f} confirmed on the model")
        out += [f"note: {n}" for n in res.notes]
        return out


def run_study(output_dir: str | Path | None = ".") -> StudyReport:
    """Run the study with built-in defaults.

    Parameters
    ----------
    output_dir : str or Path or None
        Where the PNG is written; None writes nothing.
    """
    rows, curves = [], {}
    for name in PRESET_NAMES:
        params = TAGUCHI_RUN1.parameters(get_preset(name))
        curves[name] = params
        rows.append(BaselineRow(preset=name, peaks=find_peaks(params, band_hz=(0.5, 20.0)),
                                at_4hz=value_at(params, 4.0),
                                band_peak=band_peak(params, band_hz=(0.5, 20.0))))
    cal = get_preset("study-calibrated")
    rsm = run_rsm_study(cal)
    tag = run_taguchi_study(cal)
    plot = None
    if output_dir is not None:
        out = Path(output_dir)
        out.mkdir(parents=True, exist_ok=True)
        plot = plot_transmissibility(curves, out / "study_baseline.png",
                                     title="Baseline (Taguchi run 1): head / road")
    return StudyReport(baseline=rows, rsm=rsm, taguchi=tag, plot=plot)

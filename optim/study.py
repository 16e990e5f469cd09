"""The end-to-end study that ``seatopt study`` runs on built-in defaults.

This slice evaluates the baseline (the study's Taguchi run 1) on both
presets and compares the head/road peaks with the study's reported ones.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .design import TAGUCHI_RUN1
from .plotting import plot_transmissibility
from .presets import PRESET_NAMES, get_preset
from .response import Peak, band_peak, find_peaks, value_at

__all__ = ["STUDY_REPORTED_PEAKS", "BaselineRow", "StudyReport", "run_study"]

#: The study's baseline head/road peaks (its Fig. 3): (Hz, dB).
STUDY_REPORTED_PEAKS = ((1.39, -16.8276), (3.98, -14.1768))


@dataclass(frozen=True, slots=True)
class BaselineRow:
    """Baseline result on one preset."""

    preset: str
    peaks: list[Peak]
    at_4hz: Peak
    band_peak: Peak


@dataclass(frozen=True, slots=True)
class StudyReport:
    """Results of :func:`run_study`."""

    baseline: list[BaselineRow]
    plot: Path | None

    def format(self) -> str:
        """Plain-text tables for a terminal."""
        lines = ["Baseline (study Taguchi run 1), head / road displacement transmissibility",
                 f"{'preset':<18} {'peak Hz':>8} {'|T|':>8} {'dB':>8}"]
        for row in self.baseline:
            for pk in row.peaks:
                lines.append(f"{row.preset:<18} {pk.frequency_hz:8.3f} {pk.magnitude:8.4f} "
                             f"{pk.level_db:8.3f}")
            lines.append(f"{row.preset:<18} {'@4 Hz':>8} {row.at_4hz.magnitude:8.4f} "
                         f"{row.at_4hz.level_db:8.3f}")
            lines.append(f"{row.preset:<18} {'band max':>8} {row.band_peak.magnitude:8.4f} "
                         f"{row.band_peak.level_db:8.3f}  (0.5-20 Hz, at "
                         f"{row.band_peak.frequency_hz:.3f} Hz)")
        lines.append("study (reported)   " + "  ".join(
            f"{f:.2f} Hz {db:.4f} dB" for f, db in STUDY_REPORTED_PEAKS))
        cal = next((r for r in self.baseline if r.preset == "study-calibrated"), None)
        if cal and len(cal.peaks) >= 2:
            offs = [pk.level_db - db for pk, (_, db) in zip(cal.peaks, STUDY_REPORTED_PEAKS,
                                                            strict=False)]
            lines.append("study-calibrated level offset vs study: "
                         + ", ".join(f"{o:+.2f} dB" for o in offs)
                         + " (the study's dB cannot be a displacement ratio; see README)")
        if self.plot:
            lines.append(f"plot: {self.plot}")
        return "\n".join(lines)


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
    plot = None
    if output_dir is not None:
        out = Path(output_dir)
        out.mkdir(parents=True, exist_ok=True)
        plot = plot_transmissibility(curves, out / "study_baseline.png",
                                     title="Baseline (Taguchi run 1): head / road")
    return StudyReport(baseline=rows, plot=plot)

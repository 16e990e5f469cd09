"""Plots (matplotlib, Agg backend): transmissibility, time series, the robust
comparison and the comfort-travel Pareto front; to files or binary file objects,
PNG or SVG."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from optim.physics.model import SystemParameters
from optim.physics.response import Reference, find_peaks, frequency_response

__all__ = [
    "plot_transmissibility",
    "plot_time_series",
    "plot_head_acceleration",
    "ride_title",
    "plot_robust_comparison",
    "plot_pareto",
]


def _save(fig, path: str | Path | BinaryIO, format: str | None):
    """Write ``fig`` to a file path or a binary file object and close it."""
    import matplotlib.pyplot as plt

    try:
        if hasattr(path, "write"):
            fig.savefig(path, format=format or "png")
            return path
        out = Path(path)
        fig.savefig(out, format=format)
        return out
    finally:
        plt.close(fig)


def plot_transmissibility(
    curves: Mapping[str, SystemParameters],
    path: str | Path | BinaryIO,
    *,
    dof: str | Sequence[str] = "head",
    band_hz: tuple[float, float] = (0.1, 30.0),
    points: int = 1000,
    title: str | None = None,
    peaks: bool = True,
    reference: Reference = "road",
    format: str | None = None,
) -> Path | BinaryIO:
    """Write a figure of ``|Z_dof / Z_ref|`` in dB for several parameter sets.

    Parameters
    ----------
    curves : mapping label -> SystemParameters
    path : str or Path or binary file
        Output file (PNG unless ``format`` or the suffix says otherwise).
    dof : str or sequence of str
        Degree(s) of freedom (default the head).
    band_hz : (float, float), Hz
    points : int
    title : str, optional
    peaks : bool
        Mark and label the local maxima (default True).
    reference : {"road", "floor"}
        Z0 (road) or Z6 (vehicle floor).
    format : {"png", "svg"}, optional
        Image format (default from the suffix, PNG for a file object).

    Returns
    -------
    Path or file
        What was written. Local maxima are marked with their frequency.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dofs = [dof] if isinstance(dof, str) else list(dof)
    ref = "0" if reference == "road" else "6"
    f = np.geomspace(band_hz[0], band_hz[1], points)
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=120)
    for label, params in curves.items():
        fr = frequency_response(params, f)
        for d in dofs:
            name = label if len(dofs) == 1 else f"{label}: {d}"
            (line,) = ax.semilogx(f, fr.db(d, reference), label=name)
            for pk in find_peaks(params, d, reference, band_hz=band_hz) if peaks else []:
                ax.plot(pk.frequency_hz, pk.level_db, "o", color=line.get_color())
                ax.annotate(
                    f"{pk.frequency_hz:.2f} Hz\n{pk.level_db:.2f} dB",
                    (pk.frequency_hz, pk.level_db),
                    textcoords="offset points",
                    xytext=(4, 6),
                    fontsize=7,
                    color=line.get_color(),
                )
    ax.axvline(4.0, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("frequency [Hz]")
    shown = dofs[0] if len(dofs) == 1 else "i"
    ax.set_ylabel(f"|Z_{shown} / Z_{ref}| [dB]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    what = "road" if reference == "road" else "vehicle floor"
    ax.set_title(title or f"{', '.join(dofs)} / {what} displacement transmissibility")
    fig.tight_layout()
    return _save(fig, path, format)


def plot_time_series(
    t: np.ndarray,
    series: Mapping[str, np.ndarray],
    path: str | Path | BinaryIO,
    *,
    ylabel: str = "",
    title: str = "",
    format: str | None = None,
) -> Path | BinaryIO:
    """Write a figure (PNG unless ``format`` says otherwise) of several time series
    against time (s)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4), dpi=120)
    for label, y in series.items():
        ax.plot(t, y, lw=0.8 if "r.m.s." not in label else 1.6, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    return _save(fig, path, format)


def plot_head_acceleration(
    t: np.ndarray,
    acceleration: np.ndarray,
    sample_rate: float,
    path: str | Path | BinaryIO,
    *,
    title: str = "",
    format: str | None = None,
) -> Path | BinaryIO:
    """The comfort time history: head acceleration (m/s^2) and its 1 s running r.m.s.
    of the Wk-weighted signal (ISO 2631-1), as ``seatopt simulate --plot`` draws it."""
    from optim.comfort.metrics import running_rms, weight_signal

    aw = weight_signal(acceleration, sample_rate)
    return plot_time_series(
        t,
        {
            "head acceleration": acceleration,
            "running r.m.s. (Wk, 1 s)": running_rms(aw, sample_rate),
        },
        path,
        ylabel="acceleration [m/s^2]",
        title=title,
        format=format,
    )


def ride_title(road_class: str, speed: float) -> str:
    """Title of a ride's time history."""
    return f"Head acceleration, class {road_class} road at {speed:g} m/s"


def plot_robust_comparison(comparison: Any, path: str | Path, *, title: str | None = None) -> Path:
    """Write a PNG of the nominal and robust optima over the population.

    Left: the objective of each occupant (worst over the scenarios) against
    body mass; right: the worst suspension travel against the half stroke.
    Occupants for whom a design is infeasible are marked with a cross, those
    it cannot carry (snap-through) are missing.

    Parameters
    ----------
    comparison : optim.robust.comparison.RobustComparison
    path : str or Path
    title : str, optional
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rp = comparison.problem
    act = rp.active_scenarios
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=120)
    for label, a, style in (
        ("nominal optimum", comparison.nominal_assessment, "o-"),
        ("robust optimum", comparison.robust_assessment, "s-"),
    ):
        if a is None:
            continue
        m = np.array(a.body_masses)
        # rows of occupants the design cannot carry are NaN (not drawn)
        j = a.objective[:, act].max(axis=1)
        t = a.travel[:, act, 0].max(axis=1) * 1e3
        bad = ~np.array(a.feasible)
        (line,) = a1.plot(m, j, style, label=label, ms=4)
        a1.plot(m[bad], j[bad], "x", color=line.get_color(), ms=9, mew=2)
        (line,) = a2.plot(m, t, style, label=label, ms=4)
        a2.plot(m[bad], t[bad], "x", color=line.get_color(), ms=9, mew=2)
    a2.axhline(rp.travel.suspension_stroke / 2 * 1e3, color="k", ls="--", lw=1, label="half stroke")
    ref = rp.population.reference(rp.base.preset)
    for ax in (a1, a2):
        ax.axvline(ref, color="grey", ls=":", lw=0.8)
        ax.set_xlabel("occupant body mass [kg]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    a1.set_ylabel(f"{rp.base.objective.kind}, worst over scenarios")
    a2.set_ylabel(f"suspension travel {rp.travel.sigmas:g} sigma [mm]")
    fig.suptitle(title or comparison.robust.objective_name, fontsize=10)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out


def plot_pareto(
    fronts: Mapping[str, np.ndarray],
    path: str | Path,
    *,
    reference: tuple[float, float] | None = None,
    xlabel: str = "comfort",
    title: str = "",
) -> Path:
    """Write a PNG of two-objective fronts (comfort against travel in mm).

    Parameters
    ----------
    fronts : mapping label -> ndarray (k, 2)
        (comfort, travel m) points of each front.
    path : str or Path
    reference : (float, float), optional
        Hypervolume reference point, drawn when given.
    xlabel, title : str
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    for (label, F), style in zip(fronts.items(), ("o-", "s", "^", "v"), strict=False):
        F = np.asarray(F, dtype=float)
        if F.size:
            F = F[np.argsort(F[:, 0])]
            ax.plot(F[:, 0], F[:, 1] * 1e3, style, label=label, ms=5)
    if reference is not None:
        ax.plot([reference[0]], [reference[1] * 1e3], "k+", ms=10, label="HV reference")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("worst suspension travel (sigmas x r.m.s.) [mm]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out

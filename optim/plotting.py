"""Plots of transmissibility (matplotlib, Agg backend, files only)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .model import SystemParameters
from .response import find_peaks, frequency_response

__all__ = ["plot_transmissibility", "plot_time_series"]


def plot_transmissibility(curves: Mapping[str, SystemParameters], path: str | Path, *,
                          dof: str = "head", band_hz: tuple[float, float] = (0.1, 30.0),
                          points: int = 1000, title: str | None = None,
                          peaks: bool = True) -> Path:
    """Write a PNG of ``|Z_dof / Z0|`` in dB for several parameter sets.

    Parameters
    ----------
    curves : mapping label -> SystemParameters
    path : str or Path
        Output PNG.
    dof : str
        Degree of freedom (default the head).
    band_hz : (float, float), Hz
    points : int
    title : str, optional
    peaks : bool
        Mark and label the local maxima (default True).

    Returns
    -------
    Path
        The file written. Local maxima are marked with their frequency.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = np.geomspace(band_hz[0], band_hz[1], points)
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=120)
    for label, params in curves.items():
        (line,) = ax.semilogx(f, frequency_response(params, f).db(dof), label=label)
        for pk in find_peaks(params, dof, band_hz=band_hz) if peaks else []:
            ax.plot(pk.frequency_hz, pk.level_db, "o", color=line.get_color())
            ax.annotate(f"{pk.frequency_hz:.2f} Hz\n{pk.level_db:.2f} dB",
                        (pk.frequency_hz, pk.level_db), textcoords="offset points",
                        xytext=(4, 6), fontsize=7, color=line.get_color())
    ax.axvline(4.0, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"|Z_{dof} / Z_0| [dB]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or f"{dof} / road displacement transmissibility")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out


def plot_time_series(t: np.ndarray, series: Mapping[str, np.ndarray], path: str | Path, *,
                     ylabel: str = "", title: str = "") -> Path:
    """Write a PNG of several time series against time (s)."""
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
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out

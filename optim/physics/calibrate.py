"""Parameter identification: fit model parameters within physical bounds.

[`identify`][optim.physics.calibrate.identify] is the general routine (bounded nonlinear least
squares, scipy's trust-region-reflective ``least_squares``, from several deterministic starts);
[`calibrate_to_study`][optim.physics.calibrate.calibrate_to_study] applies it to the study's
reported head/road peaks. Run ``seatopt calibrate`` to regenerate
[`optim.physics.presets.STUDY_CALIBRATED_FIT`][optim.physics.presets.STUDY_CALIBRATED_FIT]. A fit is
applied to a preset by [`optim.physics.presets.apply_fit`][optim.physics.presets.apply_fit], which
lives with the presets so that they need nothing from this module."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from optim.errors import InvalidInputError
from optim.physics.design import Preset
from optim.physics.presets import ISOLATOR_CONSTANTS, apply_fit
from optim.physics.response import find_peaks, frequency_response

__all__ = [
    "IdentificationResult",
    "identify",
    "study_residuals",
    "calibrate_to_study",
    "STUDY_TARGETS",
    "STUDY_BOUNDS",
]

#: The study's reported head/road peaks (its Fig. 3): frequencies in Hz and
#: the level difference second minus first, dB (-14.1768 - -16.8276).
STUDY_TARGETS = {"f1_hz": 1.39, "f2_hz": 3.98, "level_difference_db": 2.6508}

#: Free parameters of the study calibration and their physical bounds:
#: vehicle suspension stiffness and damping of a passenger-car quarter
#: (Gillespie 1992: body bounce 1-1.5 Hz, damping ratio up to about 0.5 on
#: 300-400 kg), the isolator damper, and the buttock tissue of the seated
#: human (the range spanned by published lumped seated-human models,
#: e.g. Wan & Schimmels 1995, Boileau & Rakheja 1998: k2 30-150 kN/m,
#: c2 200-3000 N s/m).
STUDY_BOUNDS: dict[str, tuple[float, float]] = {
    "k6": (10_000.0, 60_000.0),
    "c6": (300.0, 4_000.0),
    "horizontal_damping": (20.0, 2_000.0),
    "k2": (30_000.0, 150_000.0),
    "c2": (200.0, 3_000.0),
}


@dataclass(frozen=True, slots=True, kw_only=True)
class IdentificationResult:
    """Outcome of [`identify`][optim.physics.calibrate.identify].

    Attributes
    ----------
    success : bool
    values : dict
        Fitted value of every free parameter, SI units.
    bounds : dict
        The bounds used.
    residuals : ndarray
        Weighted residuals at the solution.
    cost : float
        ``0.5 * sum(residuals**2)``.
    nfev : int
        Residual evaluations over all starts.
    message : str
    """

    success: bool
    values: dict[str, float]
    bounds: dict[str, tuple[float, float]]
    residuals: np.ndarray
    cost: float
    nfev: int
    message: str


def identify(
    preset: Preset,
    residual: Callable[[Preset], np.ndarray],
    bounds: Mapping[str, tuple[float, float]],
    *,
    starts: int = 5,
    screen: int = 200,
    seed: int = 0,
    max_nfev: int = 3000,
) -> IdentificationResult:
    """Fit free parameters of a preset to minimise a residual vector.

    Each free parameter is scaled to [0, 1] over its bounds (log-scaled when
    the bounds span more than a decade). A seeded uniform sample of
    ``screen`` points is scored by the residual and bounded least squares
    (trust-region reflective) runs from the ``starts`` best.

    Parameters
    ----------
    preset : Preset
        Starting preset; parameters not in ``bounds`` stay fixed.
    residual : callable
        ``residual(preset) -> 1-D array`` of weighted residuals.
    bounds : mapping name -> (low, high)
    starts : int
        Number of local fits (>= 1).
    screen : int
        Size of the screening sample (>= starts).
    seed : int
        Seed of the start sampler.
    max_nfev : int
        Residual evaluations allowed per local fit.

    Returns
    -------
    IdentificationResult
    """
    names = list(bounds)
    lo = np.array([bounds[n][0] for n in names], dtype=float)
    hi = np.array([bounds[n][1] for n in names], dtype=float)
    if not names or np.any(~np.isfinite(lo)) or np.any(~np.isfinite(hi)) or np.any(lo >= hi):
        raise InvalidInputError(
            "bounds: expected finite (low, high) with low < high", field="bounds"
        )
    if starts < 1 or screen < starts:
        raise InvalidInputError(
            f"starts, screen: expected 1 <= starts <= screen, got {starts}, {screen}",
            field="starts",
        )
    logs = (lo > 0) & (hi / np.where(lo > 0, lo, 1.0) > 10.0)
    a = np.where(logs, np.log(np.where(logs, lo, 1.0)), lo)
    b = np.where(logs, np.log(np.where(logs, hi, 1.0)), hi)

    def unscale(u: np.ndarray) -> np.ndarray:
        v = a + u * (b - a)
        v[logs] = np.exp(v[logs])
        return v

    def fun(u: np.ndarray) -> np.ndarray:
        vals = dict(zip(names, unscale(u), strict=True))
        return np.asarray(residual(apply_fit(preset, vals)), dtype=float)

    rng = np.random.default_rng(seed)
    scored = []
    for u in rng.uniform(0.0, 1.0, (screen, len(names))):
        try:
            scored.append((float(np.sum(fun(u) ** 2)), u))
        except InvalidInputError:
            continue  # an infeasible corner (e.g. snap-through)
    scored.sort(key=lambda t: t[0])
    u0s = [u for _, u in scored[:starts]]
    best, nfev = None, screen
    for u0 in u0s:
        try:
            sol = least_squares(
                fun,
                u0,
                bounds=(0.0, 1.0),
                x_scale=1.0,
                xtol=1e-12,
                ftol=1e-12,
                gtol=1e-12,
                diff_step=1e-7,
                max_nfev=max_nfev,
            )
        except InvalidInputError:
            continue  # a start in an infeasible corner (e.g. snap-through)
        nfev += sol.nfev
        if best is None or sol.cost < best.cost:
            best = sol
    if best is None:
        return IdentificationResult(
            success=False,
            values={},
            bounds=dict(bounds),
            residuals=np.array([]),
            cost=float("inf"),
            nfev=nfev,
            message="every start was infeasible",
        )
    values = {n: float(v) for n, v in zip(names, unscale(best.x), strict=True)}
    return IdentificationResult(
        success=bool(best.success),
        values=values,
        bounds=dict(bounds),
        residuals=best.fun,
        cost=float(best.cost),
        nfev=nfev,
        message=str(best.message),
    )


def study_residuals(preset: Preset, targets: Mapping[str, float] = STUDY_TARGETS) -> np.ndarray:
    """Smooth residuals for the study's head/road peaks.

    ``[d ln|T|/d ln f at f1, the same at f2, (dB(f2) - dB(f1)) - target]``, weighted so that 0.01 Hz
    of peak shift and 0.05 dB of level weigh alike. Zero slope is necessary for a maximum;
    [`calibrate_to_study`][optim.physics.calibrate.calibrate_to_study] checks afterwards that both
    are genuine local maxima."""
    f1, f2, dl = targets["f1_hz"], targets["f2_hz"], targets["level_difference_db"]
    eps = 1e-4
    f = np.array([f1 * (1 - eps), f1, f1 * (1 + eps), f2 * (1 - eps), f2, f2 * (1 + eps)])
    db = frequency_response(preset.parameters, f).db("head")
    slope1 = (db[2] - db[0]) / (2 * eps)
    slope2 = (db[5] - db[3]) / (2 * eps)
    # A slope of s dB per unit ln f moves a peak of curvature ~100 dB by s/100
    # in ln f; weight 1/0.01 Hz of shift.
    return np.array(
        [slope1 / (100 * 0.01 / f1), slope2 / (100 * 0.01 / f2), (db[4] - db[1] - dl) / 0.05]
    )


def calibrate_to_study(
    preset: Preset,
    *,
    starts: int = 5,
    screen: int = 200,
    seed: int = 0,
    regularisation: float = 1e-3,
) -> IdentificationResult:
    """Identify [`STUDY_BOUNDS`][optim.physics.calibrate.STUDY_BOUNDS] so the head/road peaks match
    the study.

    Five parameters for three targets leave a family of exact fits; a small
    penalty ``regularisation * ln(v / v_preset)`` on each free parameter picks
    the fit closest (in log terms) to the starting preset's values, which
    makes the result unique and reproducible.

    Parameters
    ----------
    preset : Preset
        Usually the ``literature`` preset.
    regularisation : float
        Weight of the log-deviation penalty relative to the target residuals.

    Returns
    -------
    IdentificationResult
        ``success`` also requires both targets to be refined local maxima
        within 0.02 Hz and the level difference within 0.1 dB.
    """
    ref = {
        n: (
            preset.isolator.horizontal_damping
            if n in ISOLATOR_CONSTANTS
            else getattr(preset.parameters, n)
        )
        for n in STUDY_BOUNDS
    }

    def residual(p: Preset) -> np.ndarray:
        cur = [
            p.isolator.horizontal_damping if n in ISOLATOR_CONSTANTS else getattr(p.parameters, n)
            for n in STUDY_BOUNDS
        ]
        reg = regularisation * np.log(np.array(cur) / np.array(list(ref.values())))
        return np.concatenate([study_residuals(p), reg])

    res = identify(preset, residual, STUDY_BOUNDS, starts=starts, screen=screen, seed=seed)
    if not res.values:
        return res
    fitted = apply_fit(preset, res.values)
    peaks = find_peaks(fitted.parameters, "head", band_hz=(0.5, 10.0))
    ok = len(peaks) >= 2
    msg = res.message
    if ok:
        p1 = min(peaks, key=lambda p: abs(p.frequency_hz - STUDY_TARGETS["f1_hz"]))
        p2 = min(peaks, key=lambda p: abs(p.frequency_hz - STUDY_TARGETS["f2_hz"]))
        ok = (
            abs(p1.frequency_hz - STUDY_TARGETS["f1_hz"]) <= 0.02
            and abs(p2.frequency_hz - STUDY_TARGETS["f2_hz"]) <= 0.02
            and abs(p2.level_db - p1.level_db - STUDY_TARGETS["level_difference_db"]) <= 0.1
        )
    if not ok:
        msg = f"{msg}; the fitted curve does not have both target peaks"
    return dataclasses.replace(res, success=res.success and ok, message=msg)

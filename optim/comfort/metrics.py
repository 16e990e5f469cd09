"""Whole-body vibration evaluation: ISO 2631-1 weightings and exposure metrics.

Frequency weightings (ISO 2631-1:1997 Annex A; ISO 8041-1:2017 formulae) as
products of a high-pass and a low-pass band limit, an acceleration-velocity
transition and an upward step, ``H = H_h H_l H_t H_s`` with ``p = j 2 pi f``:

* ``H_h = 1 / (1 + w1/(Q1 p) + (w1/p)^2)``, ``H_l = 1 / (1 + p/(Q2 w2) + (p/w2)^2)``
* ``H_t = K (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2)``
* ``H_s = (w5/w6)^2 (1 + p/(Q5 w5) + (p/w5)^2) / (1 + p/(Q6 w6) + (p/w6)^2)``

Sampled signals are weighted exactly in the frequency domain (zero-padded real FFT times the analog
``H(f)``, magnitude and phase), which is within the ISO 8041-1 tolerance up to 80 Hz at every sample
rate of at least [`MIN_SAMPLE_RATE`][optim.comfort.metrics.MIN_SAMPLE_RATE], unlike an unwarped
bilinear filter (14 % low at 80 Hz when sampled at 500 Hz).

Weightings (ISO 2631-1:1997 Table 1 and Annex A; parameters of ISO 8041-1
formulae 1-5): ``Wk`` vertical (z) on the seat surface, ``Wd`` horizontal
(x, y), ``Wc`` fore-and-aft (x) on the seat back, ``We`` rotational (rad/s^2),
``Wj`` vertical under the head of a recumbent person, ``Wf`` motion sickness
(0.1-0.5 Hz); ``Wb`` is BS 6841's vertical weighting. Where ``f3`` is
infinite the transition stage has no numerator zero, and ``Wj`` (``f3 = f4``
infinite) has no transition stage at all.

Measured signals (ISO 2631-1 5.4 asks for signal conditioning without DC): an accelerometer offset
(e.g. gravity, 9.81 m/s^2) or a slow drift would otherwise leak through the weighting's start and
end transients and inflate every metric. [`weight_signal`][optim.comfort.metrics.weight_signal]
therefore removes, by default, the least squares straight line (``offset="detrend"``; ``"mean"``
removes only the mean, ``"keep"`` leaves the signal as given) before weighting. Start transient: the
zero-padded FFT treats the record as zero before its first sample and after its last
(``edges="pad"``), so after the offset removal what remains is the weighting's response to the
signal's own first values, which decays with the 0.4 Hz band limit (time constant about 0.4 s);
``edges="periodic"`` avoids it for records of whole periods. The running r.m.s. likewise counts the
signal as zero before the record starts (ISO 2631-1 6.3.1).

Evaluation quantities (ISO 2631-1 clause 6): weighted r.m.s. ``a_w``,
running r.m.s. (linear or exponential, tau = 1 s) and its maximum MTVV,
VDV ``(int a_w^4 dt)^(1/4)``, ISO 2631-1's estimated VDV
``eVDV = 1.4 a_w T^(1/4)`` (6.3.3, equation 10) and, separately named, the
Gaussian VDV ``(3 T)^(1/4) a_w`` (exact for a stationary Gaussian ``a_w(t)``,
whose fourth moment is ``3 sigma^4``), crest factor, the ratios that call for the
additional methods (MTVV / a_w > 1.5, VDV / (a_w T^(1/4)) > 1.75), the
daily exposure ``A(8) = a_w sqrt(T / 8 h)``, times to reach the EU
Directive 2002/44/EC action (0.5 m/s^2, VDV 9.1 m/s^1.75) and limit
(1.15 m/s^2, VDV 21 m/s^1.75) values, the Annex C comfort reactions, and
SEAT (ISO 10326-1) from seat and base signals or from a transmissibility.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from optim.errors import InvalidInputError
from optim.validation import check_positive

__all__ = [
    "Weighting",
    "OffsetMode",
    "WEIGHTINGS",
    "MIN_SAMPLE_RATE",
    "EU_ACTION",
    "EU_LIMIT",
    "WEIGHTING_USE",
    "OFFSET_MODES",
    "EVDV_FACTOR",
    "weighting",
    "weight_signal",
    "remove_offset",
    "estimated_vdv",
    "gaussian_vdv",
    "running_rms",
    "ComfortMetrics",
    "comfort_metrics",
    "a8",
    "time_to_reach",
    "comfort_reaction",
    "seat_from_signals",
    "weighted_rms_from_psd",
    "seat_from_transmissibility",
]

Weighting = Literal["Wk", "Wd", "Wb", "Wc", "We", "Wj", "Wf"]
OffsetMode = Literal["detrend", "mean", "keep"]

_INF = math.inf
# f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K (ISO 2631-1:1997 Table A.2 / ISO 8041-1:2017
# Table 2; BS 6841:1987 for Wb). Infinite f3: no transition zero; infinite f4: no
# transition stage; infinite f5, f6: no upward step.
_PARAMS: dict[str, tuple[float, ...]] = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, _INF, 0.0, _INF, 0.0, 1.0),
    "Wb": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
    "Wc": (0.4, 100.0, 8.0, 8.0, 0.63, _INF, 0.0, _INF, 0.0, 1.0),
    "We": (0.4, 100.0, 1.0, 1.0, 0.63, _INF, 0.0, _INF, 0.0, 1.0),
    "Wj": (0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0),
    "Wf": (0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0),
}
#: The frequency weightings' names, ISO 2631-1's and BS 6841's Wb: Wk, Wd, Wb, Wc, We, Wj, Wf.
WEIGHTINGS: tuple[str, ...] = tuple(_PARAMS)

#: What each weighting is for (ISO 2631-1:1997 Table 1; BS 6841 for Wb).
WEIGHTING_USE: dict[str, str] = {
    "Wk": "z, seat surface (health, comfort, perception)",
    "Wd": "x and y, seat surface (health, comfort, perception)",
    "Wb": "z, seat surface (BS 6841; ISO 2631-4 railways)",
    "Wc": "x, seat back (health, comfort)",
    "We": "rotational rx, ry, rz, seat surface (comfort), rad/s^2",
    "Wj": "vertical under the head, recumbent (comfort)",
    "Wf": "z, motion sickness (0.1-0.5 Hz)",
}

#: Offset handling of measured signals: remove a fitted line, the mean, or nothing.
OFFSET_MODES: tuple[str, ...] = ("detrend", "mean", "keep")

#: Constant of ISO 2631-1's estimated VDV, ``eVDV = 1.4 a_w T^(1/4)`` (6.3.3, eq. 10).
EVDV_FACTOR = 1.4

#: Lowest sample rate accepted for weighting, Hz: the weightings are
#: specified up to 80 Hz, so the Nyquist frequency must exceed it with margin.
MIN_SAMPLE_RATE = 200.0

#: Largest acceleration sample accepted, m/s^2 (about 100,000 g; larger
#: values are a units mistake, and their fourth powers would overflow).
MAX_ACCELERATION = 1e6

#: EU Directive 2002/44/EC whole-body exposure action values: A(8) m/s^2, VDV m/s^1.75.
EU_ACTION = {"a8": 0.5, "vdv": 9.1}
#: EU Directive 2002/44/EC whole-body exposure limit values.
EU_LIMIT = {"a8": 1.15, "vdv": 21.0}

_EIGHT_HOURS = 8 * 3600.0

# ISO 2631-1 Annex C (bands overlap)
_COMFORT = [
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
]


def weighting(f: np.ndarray | float, kind: Weighting = "Wk") -> np.ndarray:
    """Complex frequency weighting ``H(j 2 pi f)`` of ISO 2631-1.

    Parameters
    ----------
    f : array_like, Hz
        Frequencies (>= 0; ``H(0) = 0``).
    kind : {"Wk", "Wd", "Wb", "Wc", "We", "Wj", "Wf"}
        See [`WEIGHTING_USE`][optim.comfort.metrics.WEIGHTING_USE].

    Examples
    --------
    >>> round(abs(complex(weighting(4.0, "Wk"))), 3)
    0.967
    >>> round(abs(complex(weighting(0.16, "Wf"))), 3)
    1.006
    """
    if kind not in _PARAMS:
        raise InvalidInputError(
            f"weighting: expected one of {', '.join(WEIGHTINGS)}, got {kind!r}", field="weighting"
        )
    f1, f2, f3, f4, q4, f5, q5, f6, q6, K = _PARAMS[kind]
    f = np.asarray(f, dtype=float)
    p = 2j * np.pi * f
    w1, w2, w3, w4 = (2 * np.pi * x for x in (f1, f2, f3, f4))
    q1 = q2 = 1 / math.sqrt(2)
    with np.errstate(divide="ignore", invalid="ignore"):
        hh = np.where(f > 0, 1 / (1 + w1 / (q1 * p) + (w1 / p) ** 2), 0)
    hl = 1 / (1 + p / (q2 * w2) + (p / w2) ** 2)
    ht: float | np.ndarray
    hs: float | np.ndarray
    if math.isinf(f4):
        ht = K
    else:
        zero = 1.0 if math.isinf(f3) else 1 + p / w3
        ht = K * zero / (1 + p / (q4 * w4) + (p / w4) ** 2)
    if math.isinf(f5):
        hs = 1.0
    else:
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        hs = (
            (w5 / w6) ** 2
            * (1 + p / (q5 * w5) + (p / w5) ** 2)
            / (1 + p / (q6 * w6) + (p / w6) ** 2)
        )
    return hh * hl * ht * hs


def _signal(a: np.ndarray, fs: float, name: str = "signal") -> tuple[np.ndarray, float]:
    a = np.asarray(a, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise InvalidInputError(
            f"{name}: expected a 1-D signal of at least 2 samples, got shape {a.shape}", field=name
        )
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name}: expected finite samples, got NaN or inf", field=name)
    peak = float(np.max(np.abs(a)))
    if peak > MAX_ACCELERATION:
        raise InvalidInputError(
            f"{name}: expected accelerations within +-{MAX_ACCELERATION:g} m/s^2, got a "
            f"sample of {peak:g}",
            field=name,
        )
    fs = check_positive("sample_rate", fs)
    return a, fs


def remove_offset(a: np.ndarray, offset: OffsetMode = "detrend") -> np.ndarray:
    """A signal without its offset (and drift), m/s^2.

    Parameters
    ----------
    a : array_like, m/s^2
    offset : {"detrend", "mean", "keep"}
        ``detrend`` subtracts the least-squares straight line (a constant
        offset and a linear drift), ``mean`` the mean, ``keep`` nothing.

    Examples
    --------
    >>> remove_offset(np.array([1.0, 2.0, 3.0])).round(12).tolist()
    [0.0, 0.0, 0.0]
    >>> remove_offset(np.array([1.0, 2.0, 3.0]), "mean").tolist()
    [-1.0, 0.0, 1.0]
    """
    a = np.asarray(a, dtype=float)
    if offset == "keep":
        return a
    if offset == "mean":
        return a - a.mean()
    if offset == "detrend":
        t = np.arange(a.size) - (a.size - 1) / 2.0  # centred: slope and mean decouple
        slope = float(t @ (a - a.mean()) / (t @ t)) if a.size > 1 else 0.0
        return a - a.mean() - slope * t
    raise InvalidInputError(
        f"offset: expected one of {', '.join(OFFSET_MODES)}, got {offset!r}", field="offset"
    )


def _resolve_offset(offset: OffsetMode | None, edges: str) -> OffsetMode:
    # A record taken as one period has no drift to remove (a fitted line would
    # add a sawtooth), and its mean is removed by the weighting itself (H(0) = 0).
    if offset is None:
        return "mean" if edges == "periodic" else "detrend"
    return offset


def weight_signal(
    a: np.ndarray,
    fs: float,
    kind: Weighting = "Wk",
    edges: Literal["pad", "periodic"] = "pad",
    offset: OffsetMode | None = None,
) -> np.ndarray:
    """Frequency-weighted acceleration, m/s^2, by exact FFT weighting.

    ``edges="pad"`` (default, for measured signals) zero-pads to at least twice the length, so the
    weighting's impulse response does not wrap around (the signal is taken as zero outside the
    record, which adds start and end transients). ``edges="periodic"`` treats the record as one
    period (exact for periodic signals sampled over whole periods). ``offset`` is removed first, see
    [`remove_offset`][optim.comfort.metrics.remove_offset] and the module notes on the start
    transient; the default ``None`` is ``detrend`` with ``edges="pad"`` and ``mean`` with
    ``edges="periodic"`` (a periodic record has no drift, and a fitted line would add a sawtooth).

    Raises
    ------
    InvalidInputError
        For an empty or non-finite signal, ``fs < MIN_SAMPLE_RATE`` or an
        unknown ``edges`` or ``offset``.
    """
    a, fs = _signal(a, fs)
    a = remove_offset(a, _resolve_offset(offset, edges))
    if fs < MIN_SAMPLE_RATE:
        raise InvalidInputError(
            f"sample_rate: expected at least {MIN_SAMPLE_RATE} Hz for the {kind} weighting "
            f"(defined to 80 Hz), got {fs}",
            field="sample_rate",
        )
    n = a.size
    if edges == "periodic":
        m = n
    elif edges == "pad":
        m = 1 << int(np.ceil(np.log2(2 * n)))
    else:
        raise InvalidInputError(
            f"edges: expected 'pad' or 'periodic', got {edges!r}", field="edges"
        )
    spec = np.fft.rfft(a, m) * weighting(np.fft.rfftfreq(m, 1 / fs), kind)
    return np.fft.irfft(spec, m)[:n]


def running_rms(
    aw: np.ndarray,
    fs: float,
    tau: float = 1.0,
    method: Literal["linear", "exponential"] = "exponential",
) -> np.ndarray:
    """Running r.m.s. of a weighted signal (ISO 2631-1 6.3.1), m/s^2.

    ``linear`` (equation 6): ``sqrt((1/tau) int_{t - tau}^{t} a^2(s) ds)``,
    always divided by ``tau``: before the record starts the signal counts as
    zero, so a shock at the first sample gives the same value as the same
    shock later on. ``exponential`` (equation 7):
    ``sqrt((1/tau) int a^2(s) exp((s - t)/tau) ds)`` integrated exactly for a
    piecewise-constant ``a^2``, from zero before the record.

    Parameters
    ----------
    aw : array_like, m/s^2
        Weighted acceleration.
    fs : float, Hz
    tau : float, s
        Integration time (ISO 2631-1: 1 s).
    method : {"linear", "exponential"}

    Examples
    --------
    A 0.5 s burst of 2 m/s^2 at the start: ``2 sqrt(0.5 / 1) = 1.414``.

    >>> a = np.r_[np.full(50, 2.0), np.zeros(150)]
    >>> round(float(running_rms(a, 100.0, 1.0, "linear").max()), 3)
    1.414
    """
    aw, fs = _signal(aw, fs, "aw")
    tau = check_positive("tau", tau)
    a2 = aw**2
    if method == "linear":
        w = max(int(round(tau * fs)), 1)
        c = np.concatenate([[0.0], np.cumsum(a2)])
        idx = np.arange(1, a2.size + 1)
        lo = np.maximum(idx - w, 0)
        return np.sqrt(np.maximum(c[idx] - c[lo], 0.0) / w)
    if method == "exponential":
        from scipy.signal import lfilter

        alpha = math.exp(-1.0 / (tau * fs))
        return np.sqrt(lfilter([1 - alpha], [1.0, -alpha], a2))
    raise InvalidInputError(
        f"method: expected 'linear' or 'exponential', got {method!r}", field="method"
    )


def estimated_vdv(aw: float, duration: float) -> float:
    """ISO 2631-1's estimated VDV, ``eVDV = 1.4 a_w T^(1/4)``, m/s^1.75
    (ISO 2631-1:1997 6.3.3, equation 10; for crest factors below 6).

    >>> round(estimated_vdv(1.0, 16.0), 6)
    2.8
    """
    return EVDV_FACTOR * float(aw) * check_positive("duration", duration) ** 0.25


def gaussian_vdv(aw: float, duration: float) -> float:
    """VDV of a stationary Gaussian weighted signal, ``(3 T)^(1/4) a_w``, m/s^1.75.

    Exact in the limit of a long record: the fourth moment of a zero-mean
    Gaussian is ``3 sigma^4``, so ``int a^4 dt -> 3 a_w^4 T``. It is 6 %
    below [`estimated_vdv`][optim.comfort.metrics.estimated_vdv] (``3^(1/4) = 1.316`` against 1.4).

    >>> round(gaussian_vdv(1.0, 27.0), 6)
    3.0
    """
    return (3.0 * check_positive("duration", duration)) ** 0.25 * float(aw)


def a8(aw: float, duration: float) -> float:
    """Daily exposure ``A(8) = a_w sqrt(T / 8 h)``, m/s^2, for ``duration`` in s."""
    return float(aw) * math.sqrt(check_positive("duration", duration) / _EIGHT_HOURS)


def time_to_reach(aw: float, value: float) -> float:
    """Exposure time, s, at constant ``a_w`` to reach an ``A(8)`` value:
    ``8 h (value / a_w)^2`` (infinite for ``a_w = 0``)."""
    value = check_positive("value", value)
    return math.inf if aw <= 0 else _EIGHT_HOURS * (value / aw) ** 2


def comfort_reaction(aw: float) -> list[str]:
    """ISO 2631-1 Annex C reactions for a weighted r.m.s. (bands overlap)."""
    return [label for lo, hi, label in _COMFORT if lo <= aw < hi or (aw == hi == math.inf)]


@dataclass(frozen=True, slots=True)
class ComfortMetrics:
    """ISO 2631-1 quantities of one weighted signal.

    Attributes
    ----------
    weighting : str
    aw : float, m/s^2
        Weighted r.m.s.
    vdv : float, m/s^1.75
        Vibration dose value of the record, ``(int a_w^4 dt)^(1/4)``.
    evdv : float, m/s^1.75
        ISO 2631-1's estimated VDV of the record, ``1.4 a_w T^(1/4)``.
    mtvv : float, m/s^2
        Maximum of the running r.m.s.
    crest_factor : float
    mtvv_ratio : float
        MTVV / a_w (> 1.5: additional methods advised).
    vdv_ratio : float
        VDV / (a_w T^(1/4)) (> 1.75: additional methods advised).
    additional_methods : bool
        Crest factor > 9 or either ratio above its threshold.
    duration : float, s
        Signal duration.
    daily_duration : float, s
        Exposure per day used for A(8) and the daily VDV.
    a8 : float, m/s^2
    vdv_daily : float, m/s^1.75
        ``VDV (daily_duration / duration)^(1/4)``.
    evdv_daily : float, m/s^1.75
        ``1.4 a_w daily_duration^(1/4)``.
    hours_to_action, hours_to_limit : float, h
        Exposure to reach the EU action / limit A(8) at this ``a_w``.
    hours_to_action_vdv, hours_to_limit_vdv : float, h
        The same for the VDV values.
    comfort : list of str
        Annex C reactions.
    offset : str
        What was removed before weighting (``detrend``, ``mean``, ``keep``,
        or ``none`` for an already weighted signal).
    """

    weighting: str
    aw: float
    vdv: float
    evdv: float
    mtvv: float
    crest_factor: float
    mtvv_ratio: float
    vdv_ratio: float
    additional_methods: bool
    duration: float
    daily_duration: float
    a8: float
    vdv_daily: float
    evdv_daily: float
    hours_to_action: float
    hours_to_limit: float
    hours_to_action_vdv: float
    hours_to_limit_vdv: float
    comfort: list[str]
    offset: str


def comfort_metrics(
    a: np.ndarray,
    fs: float,
    *,
    kind: Weighting = "Wk",
    daily_duration: float = _EIGHT_HOURS,
    weighted: bool = False,
    running: Literal["linear", "exponential"] = "exponential",
    edges: Literal["pad", "periodic"] = "pad",
    offset: OffsetMode | None = None,
) -> ComfortMetrics:
    """ISO 2631-1 evaluation of an acceleration signal.

    Parameters
    ----------
    a : array_like, m/s^2
        Acceleration (unweighted unless ``weighted``).
    fs : float, Hz
    kind : {"Wk", "Wd", "Wb", "Wc", "We", "Wj", "Wf"}
    daily_duration : float, s
        Daily exposure for A(8) and the daily VDV (default 8 h).
    weighted : bool
        ``a`` is already frequency weighted (then ``offset`` is not applied:
        a weighting removes DC by construction).
    running : {"linear", "exponential"}
        Running r.m.s. for the MTVV.
    edges : {"pad", "periodic"}
        See [`weight_signal`][optim.comfort.metrics.weight_signal].
    offset : {"detrend", "mean", "keep"} or None
        Offset and drift removal before weighting, see
        [`remove_offset`][optim.comfort.metrics.remove_offset]; ``None`` (default): ``detrend`` with
        ``edges="pad"``, ``mean`` with ``edges="periodic"``.

    Examples
    --------
    An accelerometer that also reads gravity gives the metrics of the
    vibration alone:

    >>> t = np.arange(0, 20, 1 / 500)
    >>> x = np.sin(2 * np.pi * 4 * t)
    >>> m0, m1 = comfort_metrics(x, 500.0), comfort_metrics(x + 9.81, 500.0)
    >>> abs(m1.aw / m0.aw - 1) < 1e-9
    True
    """
    a, fs = _signal(a, fs)
    T_day = check_positive("daily_duration", daily_duration)
    if weighted:
        aw_t, removed = a, "none"
    else:
        removed = _resolve_offset(offset, edges)
        aw_t = weight_signal(a, fs, kind, edges, removed)
    T = a.size / fs
    aw = float(np.sqrt(np.mean(aw_t**2)))
    vdv = float((np.sum(aw_t**4) / fs) ** 0.25)
    mtvv = float(running_rms(aw_t, fs, 1.0, running).max())
    cf = float(np.max(np.abs(aw_t)) / aw) if aw > 0 else math.inf
    mr = mtvv / aw if aw > 0 else math.inf
    vr = vdv / (aw * T**0.25) if aw > 0 else math.inf
    vdv_day = vdv * (T_day / T) ** 0.25

    def vdv_hours(value: float) -> float:
        return math.inf if vdv <= 0 else T * (value / vdv) ** 4 / 3600

    return ComfortMetrics(
        weighting=kind,
        aw=aw,
        vdv=vdv,
        evdv=estimated_vdv(aw, T),
        mtvv=mtvv,
        crest_factor=cf,
        mtvv_ratio=mr,
        vdv_ratio=vr,
        additional_methods=bool(cf > 9 or mr > 1.5 or vr > 1.75),
        duration=T,
        daily_duration=T_day,
        a8=a8(aw, T_day),
        vdv_daily=vdv_day,
        evdv_daily=estimated_vdv(aw, T_day),
        hours_to_action=time_to_reach(aw, EU_ACTION["a8"]) / 3600,
        hours_to_limit=time_to_reach(aw, EU_LIMIT["a8"]) / 3600,
        hours_to_action_vdv=vdv_hours(EU_ACTION["vdv"]),
        hours_to_limit_vdv=vdv_hours(EU_LIMIT["vdv"]),
        comfort=comfort_reaction(aw),
        offset=removed,
    )


def seat_from_signals(
    seat: np.ndarray,
    base: np.ndarray,
    fs: float,
    kind: Weighting = "Wk",
    offset: OffsetMode = "detrend",
) -> float:
    """SEAT = a_w(seat) / a_w(base) (ISO 10326-1), from two accelerations.

    Both signals have ``offset`` removed before weighting (see
    [`remove_offset`][optim.comfort.metrics.remove_offset]).
    """
    s, fs = _signal(seat, fs, "signal")
    b, _ = _signal(base, fs, "base_signal")
    if s.size != b.size:
        raise InvalidInputError(
            f"base_signal: expected {s.size} samples like the seat signal, got {b.size}",
            field="base_signal",
        )
    ab = float(np.sqrt(np.mean(weight_signal(b, fs, kind, offset=offset) ** 2)))
    if ab == 0:
        raise InvalidInputError(
            "base_signal: expected a non-zero base vibration", field="base_signal"
        )
    return float(np.sqrt(np.mean(weight_signal(s, fs, kind, offset=offset) ** 2))) / ab


def _trapz(y: np.ndarray, x: np.ndarray) -> float:
    return float(np.sum((y[1:] + y[:-1]) * np.diff(x)) / 2)


def weighted_rms_from_psd(
    f: np.ndarray, transmissibility: np.ndarray, input_psd: np.ndarray, kind: Weighting = "Wk"
) -> float:
    """Weighted r.m.s. acceleration from a displacement transmissibility and an
    input displacement PSD, m/s^2: ``sqrt(int |H|^2 (2 pi f)^4 G W^2 df)``.

    Parameters
    ----------
    f : ndarray, Hz
        Integration grid (trapezoidal rule).
    transmissibility : ndarray
        ``|Z_dof / Z_input|`` (or complex) on ``f``.
    input_psd : ndarray, m^2/Hz
        One-sided displacement PSD of the input on ``f``.
    kind : weighting, see [`WEIGHTINGS`][optim.comfort.metrics.WEIGHTINGS]
    """
    f = np.asarray(f, float)
    g = (
        np.abs(transmissibility) ** 2
        * (2 * np.pi * f) ** 4
        * np.asarray(input_psd, float)
        * np.abs(weighting(f, kind)) ** 2
    )
    return math.sqrt(_trapz(g, f))


def seat_from_transmissibility(
    f: np.ndarray, seat_over_base: np.ndarray, base_psd: np.ndarray, kind: Weighting = "Wk"
) -> float:
    """SEAT from a seat/base transmissibility and the base acceleration PSD:
    ``sqrt(int |T|^2 G W^2 df / int G W^2 df)``."""
    f = np.asarray(f, float)
    w2 = np.abs(weighting(f, kind)) ** 2 * np.asarray(base_psd, float)
    return math.sqrt(_trapz(np.abs(seat_over_base) ** 2 * w2, f) / _trapz(w2, f))

"""ISO 2631-1 weightings and metrics (reference values: ISO 2631-1:1997
Table 3 as transcribed; analytic sine and Gaussian identities; EU Directive
2002/44/EC worked numbers)."""

import math

import numpy as np
import pytest

from optim import InvalidInputError
from optim.comfort.metrics import (
    MIN_SAMPLE_RATE,
    a8,
    comfort_metrics,
    comfort_reaction,
    running_rms,
    seat_from_signals,
    time_to_reach,
    weight_signal,
    weighting,
)

F = [
    0.5,
    0.63,
    0.8,
    1,
    1.25,
    1.6,
    2,
    2.5,
    3.15,
    4,
    5,
    6.3,
    8,
    10,
    12.5,
    16,
    20,
    25,
    31.5,
    40,
    50,
    63,
    80,
]
# ISO 2631-1:1997 Table 3, |W| x 1000 at the nominal one-third-octave frequencies
WK = [
    418,
    459,
    477,
    482,
    484,
    494,
    531,
    631,
    804,
    967,
    1039,
    1054,
    1036,
    988,
    902,
    768,
    636,
    513,
    405,
    314,
    246,
    186,
    132,
]
WD = [
    853,
    944,
    992,
    1011,
    1008,
    968,
    890,
    776,
    642,
    512,
    409,
    323,
    253,
    212,
    161,
    125,
    100,
    80.0,
    63.2,
    49.4,
    38.8,
    29.5,
    21.1,
]


def test_wk_matches_iso_table():
    np.testing.assert_allclose(np.abs(weighting(F, "Wk")) * 1000, WK, rtol=5e-3)


def test_wd_matches_iso_table_except_the_10hz_misprint():
    got = np.abs(weighting(F, "Wd")) * 1000
    i10 = F.index(10)
    mask = np.arange(len(F)) != i10
    np.testing.assert_allclose(got[mask], np.array(WD)[mask], rtol=5e-3)
    assert got[i10] == pytest.approx(201.7, abs=0.1)  # the analog value; Table 3 prints 212


def test_weighting_limits_and_phase():
    assert weighting(0.0, "Wk") == 0
    assert abs(weighting(1e-3, "Wk")) < 1e-4 and abs(weighting(1e4, "Wk")) < 1e-3
    assert np.iscomplexobj(weighting([4.0], "Wb"))


@pytest.mark.parametrize("fs", [200.0, 500.0, 1000.0, 2000.0])
def test_digital_weighting_within_iso8041_tolerance(fs):
    # gain of the sampled weighting on sines, central part of the record,
    # against the analog |W|: ISO 8041-1 allows +12 % / -11 %.
    t = np.arange(0, 40.0, 1 / fs)
    for f in F:
        y = weight_signal(np.sin(2 * np.pi * f * t), fs, "Wk")
        mid = slice(int(10 * fs), int(30 * fs))
        gain = np.sqrt(2 * np.mean(y[mid] ** 2))
        ratio = gain / abs(weighting(f, "Wk"))
        assert 0.89 <= ratio <= 1.12, (fs, f, ratio)
        assert ratio == pytest.approx(1.0, abs=5e-3), (fs, f, ratio)


@pytest.mark.parametrize("f", [0.5, 1.0, 4.0, 16.0, 80.0])
def test_sine_identities(f):
    fs, T, A = 500.0, 60.0, 1.7
    t = np.arange(0, T, 1 / fs)
    m = comfort_metrics(A * np.sin(2 * np.pi * f * t), fs, edges="periodic")
    assert m.aw == pytest.approx(abs(weighting(f, "Wk")) * A / math.sqrt(2), rel=1e-6)
    assert m.crest_factor == pytest.approx(math.sqrt(2), rel=1e-3)
    assert m.vdv / (m.aw * T**0.25) == pytest.approx(1.1067, rel=5e-3)


def test_gaussian_vdv_ratio():
    fs, T = 500.0, 600.0
    x = np.random.default_rng(0).standard_normal(int(fs * T))
    m = comfort_metrics(x, fs, weighted=True)
    assert m.vdv / (m.aw * T**0.25) == pytest.approx(1.316, rel=0.03)


def test_running_rms_and_mtvv():
    fs = 500.0
    t = np.arange(0, 20.0, 1 / fs)
    a = np.where((t > 10) & (t < 12), 3.0, 0.5)  # a 2 s burst
    lin = running_rms(a, fs, 1.0, "linear")
    assert lin.max() == pytest.approx(3.0, rel=1e-9)
    assert lin[int(5 * fs)] == pytest.approx(0.5)
    exp = running_rms(a, fs, 1.0, "exponential")
    assert exp[int(12 * fs) - 1] == pytest.approx(
        math.sqrt(9 - (9 - 0.25) * math.exp(-2.0)), rel=2e-3
    )
    m = comfort_metrics(a, fs, weighted=True, running="linear")
    assert m.mtvv == pytest.approx(3.0) and m.mtvv_ratio > 1.5 and m.additional_methods


def test_eu_exposure_worked_numbers():
    # standards.md / Directive 2002/44/EC: a_w = 0.8 m/s^2 reaches the action
    # value 0.5 m/s^2 after 3.125 h; A(8) = a_w sqrt(T / 8 h).
    assert time_to_reach(0.8, 0.5) / 3600 == pytest.approx(3.125)
    assert a8(1.0, 2 * 3600) == pytest.approx(0.5)
    assert a8(0.5, 8 * 3600) == pytest.approx(0.5)
    assert time_to_reach(1.15, 1.15) / 3600 == pytest.approx(8.0)
    m = comfort_metrics(np.full(1000, 0.8), 500.0, weighted=True, daily_duration=3.125 * 3600)
    assert m.a8 == pytest.approx(0.5) and m.hours_to_action == pytest.approx(3.125)


def test_comfort_bands_overlap_as_in_annex_c():
    assert comfort_reaction(0.2) == ["not uncomfortable"]
    assert comfort_reaction(0.55) == ["a little uncomfortable", "fairly uncomfortable"]
    assert comfort_reaction(0.9) == ["fairly uncomfortable", "uncomfortable"]
    assert comfort_reaction(2.2) == ["very uncomfortable", "extremely uncomfortable"]
    assert comfort_reaction(5.0) == ["extremely uncomfortable"]


def test_seat_from_signals():
    fs = 500.0
    t = np.arange(0, 30, 1 / fs)
    base = np.sin(2 * np.pi * 4 * t)
    assert seat_from_signals(0.6 * base, base, fs) == pytest.approx(0.6, rel=1e-9)


@pytest.mark.parametrize(
    "call,field",
    [
        (lambda: comfort_metrics(np.array([]), 500.0), "signal"),
        (lambda: comfort_metrics(np.array([1.0, np.nan]), 500.0), "signal"),
        (lambda: comfort_metrics(np.array([1e300, -1e300]), 500.0), "signal"),
        (lambda: comfort_metrics(np.ones(100), MIN_SAMPLE_RATE / 2), "sample_rate"),
        (lambda: weighting(1.0, "Wz"), "weighting"),
        (lambda: seat_from_signals(np.ones(10), np.ones(9), 500.0), "base_signal"),
    ],
)
def test_bad_comfort_inputs(call, field):
    with pytest.raises(InvalidInputError) as info:
        call()
    assert info.value.field == field


# -- running r.m.s. per ISO 2631-1 6.3.1 (divide by tau; zero before the record) --------


def _half_sine(t0, fs=500.0, T=60.0, d=0.1, A=10.0):
    t = np.arange(0, T, 1 / fs)
    return np.where((t >= t0) & (t < t0 + d), A * np.sin(np.pi * (t - t0) / d), 0.0)


def test_mtvv_of_a_shock_does_not_depend_on_when_it_happens():
    fs = 500.0
    # closed form for a half sine of amplitude A and duration d <= tau:
    # int a^2 = A^2 d / 2, so MTVV = A sqrt(d / (2 tau)) = 10 sqrt(0.05) = 2.236
    for t0 in (0.0, 30.0):
        m = comfort_metrics(_half_sine(t0), fs, weighted=True, running="linear")
        assert m.mtvv == pytest.approx(10 * math.sqrt(0.1 / 2), rel=1e-3), t0
    # through the weighting too: the same within 0.1 % (the FFT weighting's small
    # acausal ringing before a shock at t = 0 falls outside the record; mean removal,
    # because a fitted line depends on where the shock sits); before the fix the
    # shock at t = 0 read 7.75 against 2.24 weighted directly.
    at0, at30 = (
        comfort_metrics(_half_sine(t0), fs, running="linear", offset="mean").mtvv
        for t0 in (0.0, 30.0)
    )
    assert at0 == pytest.approx(at30, rel=1e-3)


@pytest.mark.parametrize("method", ["linear", "exponential"])
def test_running_rms_counts_zero_before_the_record(method):
    fs = 500.0
    a = _half_sine(0.0, fs, T=10.0)
    padded = np.r_[np.zeros(int(5 * fs)), a]
    np.testing.assert_allclose(
        running_rms(a, fs, 1.0, method),
        running_rms(padded, fs, 1.0, method)[int(5 * fs) :],
        rtol=1e-12,
        atol=1e-12,
    )


def test_linear_running_rms_of_a_sine_closed_form():
    # a(t) = A sin(w t): (1/tau) int_0^t a^2 = A^2/(2 tau) (t - sin(2 w t)/(2 w)) for
    # t < tau, and A^2/2 once the window holds whole periods (tau = 1 s, f = 2 Hz).
    fs, A, f = 1000.0, 1.3, 2.0
    t = np.arange(1, int(3 * fs) + 1) / fs  # sample k closes the interval ((k-1)/fs, k/fs]
    a = A * np.sin(2 * np.pi * f * (t - 0.5 / fs))  # midpoint rule
    got = running_rms(a, fs, 1.0, "linear")
    w = 2 * np.pi * f
    early = t < 1.0
    ref = np.where(early, A**2 / 2 * (t - np.sin(2 * w * t) / (2 * w)), A**2 / 2)
    np.testing.assert_allclose(got**2, ref, rtol=1e-3, atol=1e-5)


@pytest.mark.parametrize("start", [0.0, 4.0])
def test_linear_running_rms_of_a_rectangular_burst(start):
    # amplitude B for D < tau: the window holding the whole burst gives B sqrt(D / tau)
    fs, B, D = 1000.0, 2.0, 0.25
    t = np.arange(0, 8.0, 1 / fs)
    a = np.where((t >= start) & (t < start + D), B, 0.0)
    r = running_rms(a, fs, 1.0, "linear")
    assert r.max() == pytest.approx(B * math.sqrt(D / 1.0), rel=1e-9)
    assert r[int((start + 2.0) * fs)] == 0.0  # the burst has left the window


# -- offset and drift ------------------------------------------------------------------


def _seat_like(seed=3, fs=500.0, T=30.0, sigma=0.5):
    from scipy.signal import butter, sosfilt

    rng = np.random.default_rng(seed)
    y = sosfilt(
        butter(4, [1.0, 20.0], btype="band", fs=fs, output="sos"), rng.standard_normal(int(fs * T))
    )
    return y * sigma / y.std()


DRIFTS = {
    "gravity": lambda t: 9.81 + 0 * t,
    "gravity+linear drift": lambda t: 9.81 + 0.02 * t,
    "gravity+slow wander": lambda t: 9.81 + 0.5 * np.sin(2 * np.pi * 0.02 * t + 0.3),
    "gravity+quadratic drift": lambda t: 9.81 + 0.5 * (t / 30) ** 2,
}


@pytest.mark.parametrize("offset", ["detrend", "mean"])
@pytest.mark.parametrize("extra", list(DRIFTS))
def test_offset_and_drift_do_not_change_the_metrics(offset, extra):
    fs = 500.0
    x = _seat_like(fs=fs)
    t = np.arange(x.size) / fs
    add = DRIFTS[extra](t)
    ref, got = comfort_metrics(x, fs), comfort_metrics(x + add, fs, offset=offset)
    for name in ("aw", "vdv", "mtvv", "crest_factor"):
        assert getattr(got, name) == pytest.approx(getattr(ref, name), rel=0.01), name
    assert got.additional_methods == ref.additional_methods
    assert got.offset == offset


def test_offset_kept_on_request_corrupts_the_metrics():
    fs = 500.0
    x = _seat_like(fs=fs)
    ref, kept = comfort_metrics(x, fs), comfort_metrics(x + 9.81, fs, offset="keep")
    # the 9.81 m/s^2 step at each end of the zero-padded record passes the weighting
    assert kept.vdv > 2 * ref.vdv and kept.mtvv > 2 * ref.mtvv
    assert kept.offset == "keep"


def test_remove_offset_forms():
    from optim.comfort.metrics import remove_offset

    t = np.linspace(0, 1, 101)
    np.testing.assert_allclose(remove_offset(3 + 2 * t), 0, atol=1e-12)
    np.testing.assert_allclose(remove_offset(3 + 2 * t, "mean"), 2 * t - 1, atol=1e-12)
    np.testing.assert_array_equal(remove_offset(3 + 2 * t, "keep"), 3 + 2 * t)
    with pytest.raises(InvalidInputError) as info:
        remove_offset(t, "median")
    assert info.value.field == "offset"


# -- VDV estimates ---------------------------------------------------------------------


def test_evdv_and_gaussian_vdv_are_named_apart():
    from optim.comfort.metrics import estimated_vdv, gaussian_vdv

    # ISO 2631-1 6.3.3 eq. (10): eVDV = 1.4 a_w T^(1/4); Gaussian: (3T)^(1/4) a_w
    assert estimated_vdv(0.5, 8 * 3600) == pytest.approx(1.4 * 0.5 * 28800**0.25)
    assert gaussian_vdv(0.5, 8 * 3600) == pytest.approx(3**0.25 * 0.5 * 28800**0.25)
    assert gaussian_vdv(1.0, 100.0) / estimated_vdv(1.0, 100.0) == pytest.approx(
        3**0.25 / 1.4
    )  # 0.940: the Gaussian value is 6 % below the standard's estimate
    fs, T = 500.0, 600.0
    m = comfort_metrics(np.random.default_rng(0).standard_normal(int(fs * T)), fs, weighted=True)
    assert m.evdv == pytest.approx(1.4 * m.aw * T**0.25)
    assert m.evdv_daily == pytest.approx(1.4 * m.aw * (8 * 3600) ** 0.25)
    assert m.vdv == pytest.approx(gaussian_vdv(m.aw, T), rel=0.03)  # measured, Gaussian


# -- Wc, We, Wj, Wf --------------------------------------------------------------------

# ISO 2631-1:1997 Table 3, Wf column (|W| x 1000) at nominal one-third-octave frequencies
WF_F = [0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63]
WF = [695, 895, 1006, 992, 854, 619, 384, 224, 116]


def test_wf_matches_iso_table():
    np.testing.assert_allclose(np.abs(weighting(WF_F, "Wf")) * 1000, WF, rtol=5e-3)


def _butterworth_limits(f, f1=0.4, f2=100.0):
    # |H_h H_l| of the second-order Butterworth band limits: closed form
    return 1 / np.sqrt(1 + (f1 / f) ** 4) / np.sqrt(1 + (f / f2) ** 4)


def test_wc_we_closed_forms_at_the_transition():
    # at f = f3 = f4 the transition stage is |1 + j| / |j / Q4| = sqrt(2) Q4 = 0.8910
    for kind, f in (("Wc", 8.0), ("We", 1.0), ("Wd", 2.0)):
        assert abs(weighting(f, kind)) == pytest.approx(
            math.sqrt(2) * 0.63 * _butterworth_limits(f), rel=1e-9
        ), kind
    # well above f4 the transition falls as f3 / f (acceleration -> velocity): We ~ 1/f
    assert abs(weighting(20.0, "We")) * 20.0 == pytest.approx(1.0, rel=0.01)
    assert abs(weighting(31.5, "Wc")) * 31.5 / 8.0 == pytest.approx(1.0, rel=0.03)


def test_wj_step_limits():
    # no transition stage; the upward step goes from (f5/f6)^2 = (3.75/5.32)^2 at low
    # frequency to 1 at high frequency
    lo, hi = abs(weighting(0.3, "Wj")), abs(weighting(25.0, "Wj"))
    assert lo == pytest.approx((3.75 / 5.32) ** 2 * _butterworth_limits(0.3), rel=0.01)
    assert hi == pytest.approx(_butterworth_limits(25.0), rel=0.01)


def _polynomial_weighting(f, f1, f2, f3, f4, q4, f5, q5, f6, q6):
    # An independent transcription of the parameters (janiex/SimulinkMatlab,
    # Matlab/ISO2631.m: Wf, Wc, We, Wj cases), built as s-polynomials in the
    # form that code uses rather than from optim.comfort.metrics's product formula.
    s = 2j * np.pi * np.asarray(f, float)
    w = [2 * np.pi * x for x in (f1, f2, f3, f4, f5, f6)]
    band = (
        s**2
        / (s**2 + math.sqrt(2) * w[0] * s + w[0] ** 2)
        / (s**2 / w[1] ** 2 + math.sqrt(2) * s / w[1] + 1)
    )
    trans = (
        1.0
        if math.isinf(f4)
        else ((1.0 if math.isinf(f3) else s / w[2] + 1) / (s**2 / w[3] ** 2 + s / (q4 * w[3]) + 1))
    )
    step = (
        1.0
        if math.isinf(f5)
        else ((s**2 + w[4] / q5 * s + w[4] ** 2) / (s**2 + w[5] / q6 * s + w[5] ** 2))
    )
    return band * trans * step


@pytest.mark.parametrize(
    "kind,params",
    [
        ("Wc", (0.4, 100, 8.0, 8.0, 0.63, math.inf, 0, math.inf, 0)),
        ("We", (0.4, 100, 1.0, 1.0, 0.63, math.inf, 0, math.inf, 0)),
        ("Wj", (0.4, 100, math.inf, math.inf, 1, 3.75, 0.91, 5.32, 0.91)),
        ("Wf", (0.08, 0.63, math.inf, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80)),
    ],
)
def test_new_weightings_match_an_independent_transcription(kind, params):
    f = np.geomspace(0.02, 80, 200)
    np.testing.assert_allclose(weighting(f, kind), _polynomial_weighting(f, *params), rtol=1e-10)

"""ISO 2631-1 weightings and metrics (reference values: ISO 2631-1:1997
Table 3 as transcribed; analytic sine and Gaussian identities; EU Directive
2002/44/EC worked numbers)."""

import math

import numpy as np
import pytest

from optim import InvalidInputError
from optim.comfort import (
    MIN_SAMPLE_RATE, a8, comfort_metrics, comfort_reaction, running_rms, seat_from_signals,
    time_to_reach, weight_signal, weighting,
)

F = [0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5,
     40, 50, 63, 80]
# ISO 2631-1:1997 Table 3, |W| x 1000 at the nominal one-third-octave frequencies
WK = [418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988, 902, 768,
      636, 513, 405, 314, 246, 186, 132]
WD = [853, 944, 992, 1011, 1008, 968, 890, 776, 642, 512, 409, 323, 253, 212, 161, 125, 100,
      80.0, 63.2, 49.4, 38.8, 29.5, 21.1]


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
        math.sqrt(9 - (9 - 0.25) * math.exp(-2.0)), rel=2e-3)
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


@pytest.mark.parametrize("call,field", [
    (lambda: comfort_metrics(np.array([]), 500.0), "signal"),
    (lambda: comfort_metrics(np.array([1.0, np.nan]), 500.0), "signal"),
    (lambda: comfort_metrics(np.array([1e300, -1e300]), 500.0), "signal"),
    (lambda: comfort_metrics(np.ones(100), MIN_SAMPLE_RATE / 2), "sample_rate"),
    (lambda: weighting(1.0, "Wz"), "weighting"),
    (lambda: seat_from_signals(np.ones(10), np.ones(9), 500.0), "base_signal"),
])
def test_bad_comfort_inputs(call, field):
    with pytest.raises(InvalidInputError) as info:
        call()
    assert info.value.field == field

"""Independent checks: python-control's state-space evaluation and time simulation."""

import control
import numpy as np
import pytest

from optim import (
    TAGUCHI_RUN1, frequency_response, frequency_response_direct, get_preset, simulate, sine_input,
    state_space, transmissibility,
)


@pytest.mark.parametrize("preset", ["literature", "study-calibrated"])
@pytest.mark.parametrize("coupling", ["series", "parallel"])
def test_frequency_response_matches_python_control(preset, coupling):
    p = TAGUCHI_RUN1.parameters(get_preset(preset)).replace(coupling=coupling, c7=120.0)
    ss = state_space(p)
    sys = control.ss(ss.A, ss.B, ss.C, ss.D)
    f = np.geomspace(0.1, 20.0, 200)
    ref = sys(2j * np.pi * f)[:7, 0, :]
    ours = frequency_response(p, f).road[0]
    assert np.max(np.abs(ours - ref) / np.abs(ref)) < 1e-9
    # velocity outputs are j w times the displacement
    vel = sys(2j * np.pi * f)[7:14, 0, :]
    np.testing.assert_allclose(vel, 2j * np.pi * f * ours, rtol=1e-9)
    # Above 20 Hz the responses fall to ~1e-6 and the first-order evaluation
    # C (jwI - A)^-1 B loses digits to cancellation (3.6e-9 at 50 Hz for the
    # viscera); the second-order dense solve still agrees with ours to 1e-13.
    f = np.geomspace(20.0, 80.0, 40)
    ref = sys(2j * np.pi * f)[:7, 0, :]
    ours = frequency_response(p, f).road[0]
    assert np.max(np.abs(ours - ref) / np.abs(ref)) < 1e-7
    direct = frequency_response_direct(p, f).road[0]
    assert np.max(np.abs(ours - direct) / np.abs(direct)) < 1e-12


@pytest.mark.parametrize("freq", [1.0, 4.0, 10.0])
@pytest.mark.parametrize("method", ["foh", "zoh"])
def test_sine_steady_state_amplitude_matches_transmissibility(run1_params, freq, method):
    dt = 1e-3
    t, road = sine_input(freq, 0.01, 25.0, dt)
    r = simulate(run1_params, road, dt, method=method)
    keep = t > 18.0
    H = transmissibility(run1_params, [freq], "head")[0]
    amp = np.ptp(r.displacement[4, keep]) / 2 / 0.01
    acc = np.ptp(r.head_acceleration()[keep]) / 2 / (0.01 * (2 * np.pi * freq) ** 2)
    assert amp == pytest.approx(H, rel=5e-3)
    assert acc == pytest.approx(H, rel=5e-3)


def test_wheel_acceleration_includes_tyre_damper_feedthrough(run1_params):
    p = run1_params.replace(c7=300.0)
    dt, freq = 5e-4, 4.0
    t, road = sine_input(freq, 0.01, 20.0, dt)
    r = simulate(p, road, dt)
    keep = t > 14.0
    H = transmissibility(p, [freq], "wheel")[0]
    acc = np.ptp(r.acceleration[6, keep]) / 2 / (0.01 * (2 * np.pi * freq) ** 2)
    assert acc == pytest.approx(H, rel=5e-3)

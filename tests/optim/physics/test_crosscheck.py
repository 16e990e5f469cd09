"""Independent checks: python-control's state-space evaluation and time simulation."""

import control
import numpy as np
import pytest
from scipy.linalg import matrix_balance

from optim import (
    TAGUCHI_RUN1,
    frequency_response,
    get_preset,
    simulate,
    sine_input,
    state_space,
    transmissibility,
)


@pytest.mark.parametrize("preset", ["literature", "study-calibrated"])
@pytest.mark.parametrize("coupling", ["series", "parallel"])
def test_frequency_response_matches_python_control(preset, coupling):
    p = TAGUCHI_RUN1.parameters(get_preset(preset)).replace(coupling=coupling, c7=120.0)
    ss = state_space(p)
    # python-control evaluates C (jwI - A)^-1 B + D on our first-order
    # realisation. Positions and velocities differ in scale by w, so above
    # 20 Hz the unbalanced evaluation loses digits (3.6e-9 at 50 Hz on the
    # viscera); a diagonal similarity (scipy's matrix_balance) leaves the
    # transfer function unchanged and restores them.
    Ab, T = matrix_balance(ss.A, permute=False)
    Ti = np.linalg.inv(T)
    sys = control.ss(Ab, Ti @ ss.B, ss.C @ T, ss.D)
    f = np.geomspace(0.1, 80.0, 300)
    ref = sys(2j * np.pi * f)
    ours = frequency_response(p, f).road[0]
    assert np.max(np.abs(ours - ref[:7, 0, :]) / np.abs(ref[:7, 0, :])) < 1e-9
    # velocity outputs are j w times the displacement
    np.testing.assert_allclose(ref[7:14, 0, :], 2j * np.pi * f * ours, rtol=1e-9)
    raw = control.ss(ss.A, ss.B, ss.C, ss.D)(2j * np.pi * f[f <= 20.0])[:7, 0, :]
    assert np.max(np.abs(ours[:, f <= 20.0] - raw) / np.abs(raw)) < 1e-9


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

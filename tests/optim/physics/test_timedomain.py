import numpy as np
import pytest

from optim import InvalidInputError, half_sine_bump, simulate


def test_constant_road_settles_to_rigid_lift(run1_params):
    dt = 2e-3
    road = np.full(15000, 0.02)
    road[0] = 0.0
    r = simulate(run1_params, road, dt)
    np.testing.assert_allclose(r.displacement[:, -1], 0.02, rtol=1e-6)
    np.testing.assert_allclose(r.acceleration[:, -1], 0.0, atol=1e-6)


def test_velocity_is_derivative_of_displacement(run1_params):
    dt = 1e-3
    t, road = half_sine_bump(0.05, 0.5, 10.0, 3.0, dt)
    r = simulate(run1_params, road, dt)
    dz = np.gradient(r.displacement[4], dt)
    np.testing.assert_allclose(dz[5:-5], r.velocity[4, 5:-5], atol=2e-3 * np.abs(dz).max())
    da = np.gradient(r.velocity[4], dt)
    np.testing.assert_allclose(da[5:-5], r.acceleration[4, 5:-5], atol=2e-3 * np.abs(da).max())


def test_half_sine_bump_shape():
    t, z = half_sine_bump(0.05, 1.0, 10.0, 1.0, 1e-3, start=0.2)
    assert z.max() == pytest.approx(0.05, rel=1e-6)
    assert t[np.argmax(z)] == pytest.approx(0.25, abs=1e-3)
    assert np.all(z[t < 0.2] == 0) and np.all(z[t > 0.3 + 1e-9] == 0)


@pytest.mark.parametrize(
    "road,dt,field",
    [
        (np.array([0.0]), 1e-3, "road"),
        (np.array([0.0, np.nan]), 1e-3, "road"),
        (np.zeros(10), -1.0, "dt"),
    ],
)
def test_bad_time_inputs(run1_params, road, dt, field):
    with pytest.raises(InvalidInputError) as info:
        simulate(run1_params, road, dt)
    assert info.value.field == field


def test_series_time_model_needs_interface_damping(run1_params):
    with pytest.raises(InvalidInputError, match="c2 \\+ c2c"):
        simulate(run1_params.replace(c2=0.0, c2c=0.0), np.zeros(10), 1e-3)


@pytest.mark.parametrize("preset", ["literature", "study-calibrated"])
@pytest.mark.parametrize("method", ["foh", "zoh"])
@pytest.mark.parametrize("signal", ["road", "bump"])
def test_modal_propagation_is_dlsims_recursion(preset, method, signal, monkeypatch):
    """The modal path (diagonalised Ad, one lfilter per mode, blocks with carried
    state, the subnormal guard) reproduces scipy's dlsim sample by sample; the
    block size is shrunk so the record spans several blocks, and the bump's
    response decays for 11 s towards zero (where the guard acts)."""
    import optim
    from optim.comfort.road import road_profile
    from optim.physics import timedomain as td

    params = optim.resolve_parameters(preset)
    dt = 1 / 400
    if signal == "road":
        road = road_profile("C", speed=20.0, duration=12.0, sample_rate=400, seed=3).height
    else:
        _, road = half_sine_bump(0.05, 0.5, 10.0, 12.0, dt, start=0.2)
    monkeypatch.setattr(td, "BLOCK", 1000)  # 4,800 samples: 5 blocks
    modal = simulate(params, road, dt, method=method)
    monkeypatch.setattr(td, "MAX_MODAL_CONDITION", 0.0)  # forces scipy's dlsim
    reference = simulate(params, road, dt, method=method)
    for name in ("displacement", "velocity", "acceleration"):
        a, b = getattr(modal, name), getattr(reference, name)
        scale = np.abs(b).max(axis=1, keepdims=True)
        assert np.abs(a - b).max(axis=1).max() <= 1e-9 * scale.max()
        assert np.all(np.abs(a - b) <= 1e-9 * scale)

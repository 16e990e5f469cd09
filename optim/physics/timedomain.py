"""Time response of the 7-DOF model to a sampled road displacement.

The continuous state-space model of
[`optim.physics.model.state_space`][optim.physics.model.state_space] is discretised exactly for a
piecewise-linear (first-order hold, default) or piecewise-constant (zero-order hold) road between
samples with ``scipy.signal.cont2discrete``, and propagated in modal coordinates: the discrete state
matrix is diagonalised once, each mode is a first-order recursion run by ``scipy.signal.lfilter``
(compiled, block by block with its state carried over), and the outputs are the modes' real
combination. This is the same recursion as ``scipy.signal.dlsim`` (tested to 1e-9 of the response's
peak), about 30x faster on long records because dlsim steps in a Python loop; a state matrix whose
eigenvectors are too ill-conditioned for that (never seen on the presets) is propagated by dlsim
instead."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.signal import cont2discrete, dlsim, lfilter

from optim.errors import Cancelled, InvalidInputError
from optim.physics.model import SystemParameters, dof_index, state_space
from optim.validation import check_nonnegative, check_positive

__all__ = ["TimeResponse", "simulate", "sine_input", "half_sine_bump"]

#: Samples per block of the modal propagation (bounds its temporary memory).
BLOCK = 1 << 15
#: Largest condition number of the eigenvector matrix used for the modal path.
MAX_MODAL_CONDITION = 1e6
#: Offset of the modes' input, relative to the road's peak (see
#: [`_propagate`][optim.physics.timedomain._propagate]).
_SUBNORMAL_GUARD = 1e-150


@dataclass(frozen=True, slots=True)
class TimeResponse:
    """Response of every DOF to a road signal.

    Attributes
    ----------
    time : ndarray, shape (N,), s
    road : ndarray, shape (N,), m
    displacement : ndarray, shape (7, N), m
    velocity : ndarray, shape (7, N), m/s
    acceleration : ndarray, shape (7, N), m/s^2
    """

    time: np.ndarray
    road: np.ndarray
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray

    def head_acceleration(self) -> np.ndarray:
        """Vertical head acceleration z5'', m/s^2."""
        return self.acceleration[dof_index("head")]


def _signal(name: str, x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2 or not np.all(np.isfinite(x)):
        raise InvalidInputError(
            f"{name}: expected a 1-D array of at least 2 finite samples", field=name
        )
    return x


def simulate(
    params: SystemParameters,
    road: np.ndarray,
    dt: float,
    method: Literal["foh", "zoh"] = "foh",
    *,
    should_stop: Callable[[], bool] | None = None,
) -> TimeResponse:
    """Simulate the model from rest under a sampled road displacement.

    Parameters
    ----------
    params : SystemParameters
    road : array_like, shape (N,), m
        Road displacement z0 at times ``k * dt``.
    dt : float, s
        Sample interval.
    method : {"foh", "zoh"}
        Hold between samples: first-order (exact for a piecewise-linear
        road, default) or zero-order.
    should_stop : callable, optional
        Checked between blocks of 32,768 samples; True raises
        [`Cancelled`][optim.errors.Cancelled].

    Returns
    -------
    TimeResponse
        Accelerations come from the state equation; the wheel's adds the
        tyre-damper term ``(c7/m7) z0'`` with ``z0'`` from central
        differences (zero when ``c7 = 0``).
    """
    u = _signal("road", road)
    dt = check_positive("dt", dt)
    if method not in ("foh", "zoh"):
        raise InvalidInputError(f"method: expected 'foh' or 'zoh', got {method!r}", field="method")
    ss = state_space(params)
    Cout = np.vstack([ss.C, ss.Ca])
    Dout = np.vstack([ss.D, ss.Da])
    Ad, Bd, Cd, Dd, _ = cont2discrete((ss.A, ss.B, Cout, Dout), dt, method=method)
    y = _propagate(Ad, Bd, Cd, Dd, u, should_stop)
    if y is None:
        _, y, _ = dlsim((Ad, Bd, Cd, Dd, dt), u[:, None])
        y = y.T
    acc = y[14:21].copy()
    if np.any(ss.feedthrough):
        acc += ss.feedthrough[:, None] * np.gradient(u, dt)[None, :]
    t = np.arange(u.size) * dt
    return TimeResponse(time=t, road=u, displacement=y[:7], velocity=y[7:14], acceleration=acc)


def _propagate(
    Ad: np.ndarray,
    Bd: np.ndarray,
    Cd: np.ndarray,
    Dd: np.ndarray,
    u: np.ndarray,
    should_stop: Callable[[], bool] | None = None,
) -> np.ndarray | None:
    """Outputs ``y[:, k] = Cd x_k + Dd u_k`` of ``x_{k+1} = Ad x_k + Bd u_k`` from
    ``x_0 = 0`` (single input), shape (outputs, N); None when ``Ad`` is not safely
    diagonalisable."""
    lam, V = np.linalg.eig(Ad)
    if not np.all(np.isfinite(lam)) or np.linalg.cond(V) > MAX_MODAL_CONDITION:
        return None
    b = np.linalg.solve(V, Bd[:, 0].astype(complex))  # input of each mode
    # A real Ad has its complex modes in exactly conjugate pairs (LAPACK's real
    # eigensolver): one of each pair, counted twice, gives the real output.
    keep = lam.imag >= 0
    lam, b = lam[keep], b[keep]
    W = (Cd @ V)[:, keep] * np.where(lam.imag > 0, 2.0, 1.0)
    Wr, Wi = np.ascontiguousarray(W.real), np.ascontiguousarray(W.imag)
    # A decaying tail (a bump, then a flat road) would reach subnormal numbers,
    # which the FPU computes ~100x slower (a 600 s bump record: 9 s instead of
    # 1 s). The modes' input is raised by 1e-150 of the road's peak, which keeps
    # every state far above them and moves the outputs by ~1e-150 of their peak.
    floor = _SUBNORMAL_GUARD * float(np.max(np.abs(u)))
    y = np.empty((Cd.shape[0], u.size))
    zi = np.zeros((lam.size, 1), dtype=complex)
    z = np.empty((lam.size, min(BLOCK, u.size)), dtype=complex)
    for a in range(0, u.size, BLOCK):
        if should_stop is not None and should_stop():
            raise Cancelled("the time simulation was cancelled")
        ub = u[a : a + BLOCK]
        zb = z[:, : ub.size]
        ug = ub + floor
        for i in range(lam.size):  # z_i[k+1] = lam_i z_i[k] + b_i u[k]
            zb[i], zi[i] = lfilter([0.0, b[i]], [1.0, -lam[i]], ug, zi=zi[i])
        y[:, a : a + ub.size] = Wr @ zb.real - Wi @ zb.imag + Dd[:, :1] * ub[None, :]
    return y


def sine_input(
    frequency_hz: float, amplitude: float, duration: float, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sampled sine road ``amplitude * sin(2 pi f t)``.

    Parameters
    ----------
    frequency_hz : float, Hz
    amplitude : float, m
    duration : float, s
    dt : float, s

    Returns
    -------
    time, road : ndarray, s and m
    """
    f = check_positive("frequency_hz", frequency_hz)
    check_nonnegative("amplitude", amplitude)
    n = _samples(duration, dt)
    t = np.arange(n) * dt
    return t, amplitude * np.sin(2 * np.pi * f * t)


def half_sine_bump(
    height: float, length: float, speed: float, duration: float, dt: float, start: float = 0.5
) -> tuple[np.ndarray, np.ndarray]:
    """Road displacement of a half-sine bump crossed at constant speed.

    Parameters
    ----------
    height : float, m
        Bump height.
    length : float, m
        Bump length along the road.
    speed : float, m/s
        Vehicle speed (> 0).
    duration : float, s
        Signal length.
    dt : float, s
    start : float, s
        Time at which the wheel reaches the bump.

    Returns
    -------
    time, road : ndarray, s and m
    """
    check_nonnegative("height", height)
    check_positive("length", length)
    v = check_positive("speed", speed)
    check_nonnegative("start", start)
    n = _samples(duration, dt)
    t = np.arange(n) * dt
    tau = (t - start) * v / length
    z = np.where((tau >= 0) & (tau <= 1), height * np.sin(np.pi * np.clip(tau, 0, 1)), 0.0)
    return t, z


def _samples(duration: float, dt: float, max_samples: int = 10_000_000) -> int:
    duration = check_positive("duration", duration)
    dt = check_positive("dt", dt)
    n = int(round(duration / dt)) + 1
    if n > max_samples:
        raise InvalidInputError(
            f"duration/dt: expected at most {max_samples} samples, got {n}", field="duration"
        )
    return n

"""Ride comfort of a design on an ISO 8608 road, by PSD and by simulation.

* [`ride_comfort`][optim.comfort.ride.ride_comfort] (frequency domain, no simulation): the weighted
  r.m.s. head (or any DOF) acceleration
  ``a_w^2 = int |Z_dof/Z0|^2 (2 pi f)^4 Gq(f) W(f)^2 df`` over the road's
  band ``[n1 v, n2 v]``, with A(8), two estimates of the daily VDV (there
  is no signal to integrate): ISO 2631-1's estimated VDV
  ``eVDV = 1.4 a_w T^(1/4)`` (6.3.3) and the Gaussian value
  ``(3 T)^(1/4) a_w`` (exact for the Gaussian response of this linear model
  to a Gaussian road, 6 % below the eVDV), the Annex C reactions, and SEAT
  of the seat over the vehicle floor.
* [`simulate_ride`][optim.comfort.ride.simulate_ride] (time domain): a seeded road profile through
  the model's exact discretisation, then the ISO 2631-1 metrics of the simulated head acceleration.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from optim.comfort.metrics import (
    EU_ACTION,
    EU_LIMIT,
    ComfortMetrics,
    Weighting,
    a8,
    comfort_metrics,
    comfort_reaction,
    estimated_vdv,
    gaussian_vdv,
    seat_from_transmissibility,
    time_to_reach,
    weighted_rms_from_psd,
)
from optim.comfort.road import DEFAULT_BAND, RoadProfile, road_profile, temporal_psd
from optim.errors import Cancelled
from optim.physics.model import SystemParameters, dof_index
from optim.physics.response import frequency_grid, frequency_response
from optim.physics.timedomain import TimeResponse, simulate
from optim.validation import check_positive

__all__ = ["RideComfort", "ride_comfort", "RideSimulation", "simulate_ride"]


@dataclass(frozen=True, slots=True)
class RideComfort:
    """Frequency-domain ride comfort on a road.

    Attributes
    ----------
    road_class : str
    speed : float, m/s
    weighting : str
    dof : str
    aw : float, m/s^2
        Weighted r.m.s. acceleration of the DOF.
    a8 : float, m/s^2
        Daily exposure for ``daily_duration``.
    evdv : float, m/s^1.75
        ISO 2631-1's estimated VDV ``1.4 a_w T^(1/4)`` over ``daily_duration``.
    vdv_gaussian : float, m/s^1.75
        The Gaussian VDV ``(3 T)^(1/4) a_w`` over ``daily_duration``.
    hours_to_action, hours_to_limit : float, h
    comfort : list of str
    seat : float
        SEAT of the seat (m1) over the vehicle floor (m6).
    daily_duration : float, s
    band_hz : (float, float)
        Integration band, Hz.
    """

    road_class: str
    speed: float
    weighting: str
    dof: str
    aw: float
    a8: float
    evdv: float
    vdv_gaussian: float
    hours_to_action: float
    hours_to_limit: float
    comfort: list[str]
    seat: float
    daily_duration: float
    band_hz: tuple[float, float]


def _band_hz(speed: float, band: tuple[float, float], f_max: float) -> tuple[float, float]:
    return band[0] * speed, min(band[1] * speed, f_max)


def ride_comfort(
    params: SystemParameters,
    road_class: str = "C",
    speed: float = 20.0,
    *,
    kind: Weighting = "Wk",
    dof: int | str = "head",
    daily_duration: float = 8 * 3600.0,
    band: tuple[float, float] = DEFAULT_BAND,
    points: int = 4000,
    f_max: float = 80.0,
) -> RideComfort:
    """Weighted acceleration, A(8), VDV estimates and SEAT from the road PSD.

    Parameters
    ----------
    params : SystemParameters
    road_class : {"A", ..., "H"}
    speed : float, m/s
    kind : weighting, see [`optim.comfort.metrics.WEIGHTINGS`][optim.comfort.metrics.WEIGHTINGS]
    dof : DOF whose acceleration is evaluated (default the head).
    daily_duration : float, s
    band : (float, float), cycles/m
        Road wavenumber band (default ISO 8608's 0.011-2.83).
    points : int
        Log grid for the integral.
    f_max : float, Hz
        Upper integration limit (the weightings are defined to 80 Hz).
    """
    v = check_positive("speed", speed)
    T = check_positive("daily_duration", daily_duration)
    lo, hi = _band_hz(v, band, f_max)
    f = frequency_grid(lo, hi, points)
    fr = frequency_response(params, f)
    g = temporal_psd(f, v, road_class)
    name = (
        dof
        if isinstance(dof, str)
        else ("seat", "pelvis", "upper_body", "viscera", "head", "vehicle_body", "wheel")[
            dof_index(dof)
        ]
    )
    aw = weighted_rms_from_psd(f, fr.complex(dof), g, kind)
    base_acc_psd = (2 * np.pi * f) ** 4 * np.abs(fr.complex("vehicle_body")) ** 2 * g
    seat = seat_from_transmissibility(f, fr.complex("seat", "floor"), base_acc_psd, kind)
    return RideComfort(
        road_class=road_class,
        speed=v,
        weighting=kind,
        dof=name,
        aw=aw,
        a8=a8(aw, T),
        evdv=estimated_vdv(aw, T),
        vdv_gaussian=gaussian_vdv(aw, T),
        hours_to_action=time_to_reach(aw, EU_ACTION["a8"]) / 3600,
        hours_to_limit=time_to_reach(aw, EU_LIMIT["a8"]) / 3600,
        comfort=comfort_reaction(aw),
        seat=seat,
        daily_duration=T,
        band_hz=(lo, hi),
    )


@dataclass(frozen=True, slots=True)
class RideSimulation:
    """A simulated ride: the road, the response and the head metrics.

    ``start`` is the first sample after the settling lead-in; the metrics
    cover the samples from there on.
    """

    road: RoadProfile
    response: TimeResponse
    metrics: ComfortMetrics
    start: int

    @property
    def time(self):
        """Time from the end of the lead-in, s."""
        return self.road.time[self.start :] - self.road.time[self.start]

    @property
    def head_acceleration(self):
        """Head acceleration after the lead-in, m/s^2."""
        return self.response.head_acceleration()[self.start :]


def simulate_ride(
    params: SystemParameters,
    road_class: str = "C",
    speed: float = 20.0,
    *,
    duration: float = 120.0,
    sample_rate: float = 400.0,
    method: Literal["harmonics", "filtered-noise"] = "harmonics",
    seed: int = 0,
    kind: Weighting = "Wk",
    daily_duration: float = 8 * 3600.0,
    settle: float = 10.0,
    should_stop: Callable[[], bool] | None = None,
) -> RideSimulation:
    """Simulate the head acceleration on a generated road and evaluate it.

    Parameters
    ----------
    params : SystemParameters
    road_class, speed, duration, sample_rate, method, seed
        See [`optim.comfort.road.road_profile`][optim.comfort.road.road_profile]; ``settle`` seconds
        of lead-in are simulated and discarded (start-up transient of the model).
    kind : weighting
    daily_duration : float, s
    settle : float, s
    should_stop : callable, optional
        Checked after the road, during the simulation (see
        [`optim.physics.timedomain.simulate`][optim.physics.timedomain.simulate]) and before the
        metrics; True raises [`Cancelled`][optim.errors.Cancelled].
    """

    def check() -> None:
        if should_stop is not None and should_stop():
            raise Cancelled("the ride simulation was cancelled")

    check_positive("duration", duration)
    settle = max(float(settle), 0.0)
    road = road_profile(
        road_class,
        speed=speed,
        duration=duration + settle,
        sample_rate=sample_rate,
        method=method,
        seed=seed,
    )
    check()
    resp = simulate(params, road.height, 1.0 / sample_rate, should_stop=should_stop)
    check()
    k0 = int(round(settle * sample_rate))
    acc = resp.head_acceleration()[k0:]
    metrics = comfort_metrics(acc, sample_rate, kind=kind, daily_duration=daily_duration)
    return RideSimulation(road=road, response=resp, metrics=metrics, start=k0)

"""Objectives of design optimisation and experiments, one definition.

An [`Objective`][optim.problem.objectives.Objective] names a scalar response of the model:

* ``at_frequency``: the head/road magnitude at a frequency (the study's 4 Hz);
* ``band_peak``: its peak over a band (default 0.5-20 Hz);
* ``weighted_rms``: the ISO 2631-1 weighted r.m.s. acceleration of the DOF
  on an ISO 8608 road at a speed, from the road PSD (m/s^2);
* ``vdv``: ISO 2631-1's estimated VDV ``eVDV = 1.4 a_w T^(1/4)`` over the
  daily duration (6.3.3; m/s^1.75);
* ``a8``: the daily exposure ``a_w sqrt(T / 8 h)`` (m/s^2).

The three comfort objectives are monotone in ``a_w^2``, a weighted sum of ``|Z_dof/Z0|^2`` over a
frequency grid ([`Objective.quadrature`][optim.problem.objectives.Objective.quadrature]), so the NLP
keeps exact gradients. [`objective_values`][optim.problem.objectives.objective_values] evaluates any
objective exactly for a batch of parameter sets (band peaks refined on the exact model)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from optim.comfort.metrics import EVDV_FACTOR, Weighting, weighting
from optim.comfort.road import DEFAULT_BAND, class_gd0, temporal_psd
from optim.errors import InvalidInputError
from optim.physics.model import DOF_NAMES, FLOOR_DOF, SystemParameters
from optim.physics.response import band_peak, frequency_grid, frequency_response, response_arrays
from optim.validation import check_positive

__all__ = [
    "ObjectiveKind",
    "OBJECTIVE_KINDS",
    "COMFORT_KINDS",
    "Objective",
    "STUDY_OBJECTIVE",
    "objective_values",
    "screening_values",
]

#: Kind of an objective.
ObjectiveKind = Literal["at_frequency", "band_peak", "weighted_rms", "vdv", "a8"]
OBJECTIVE_KINDS: tuple[str, ...] = get_args(ObjectiveKind)
COMFORT_KINDS: tuple[str, ...] = ("weighted_rms", "vdv", "a8")


@dataclass(frozen=True, slots=True, kw_only=True)
class Objective:
    """A scalar response of the model to minimise (or record).

    Parameters
    ----------
    kind : {"at_frequency", "band_peak", "weighted_rms", "vdv", "a8"}
        ``|Z_dof / Z_ref|`` at ``frequency_hz``; its maximum over
        ``band_hz`` (the true, refined band peak); or, on the road
        ``road_class`` at ``speed``, the weighted r.m.s. acceleration ``a_w``
        of the DOF (m/s^2), ISO 2631-1's estimated VDV ``1.4 a_w T^(1/4)``
        (m/s^1.75) or the daily exposure ``A(8) = a_w sqrt(T / 8 h)`` (m/s^2),
        with ``T = daily_duration``.
    frequency_hz : float, Hz
        Target frequency (default the study's 4 Hz).
    band_hz : (float, float), Hz
        Band of the peak objective (default 0.5-20 Hz).
    dof : str
        Degree of freedom (default the head).
    reference : {"road", "floor"}
    grid_points : int
        Log-spaced frequencies on which optimisers impose the band peak
        (active peaks are then refined on the exact model), or of the
        comfort integral.
    road_class : {"A", ..., "H"}
        ISO 8608 class of the comfort objectives (default C).
    speed : float, m/s
        Vehicle speed of the comfort objectives (default 20).
    weighting : str
        ISO 2631-1 weighting, one of
        [`optim.comfort.metrics.WEIGHTINGS`][optim.comfort.metrics.WEIGHTINGS] (default Wk,
        vertical).
    daily_duration : float, s
        Exposure per day for ``vdv`` and ``a8`` (default 8 h).
    """

    kind: ObjectiveKind = "at_frequency"
    frequency_hz: float = 4.0
    band_hz: tuple[float, float] = (0.5, 20.0)
    dof: str = "head"
    reference: Literal["road", "floor"] = "road"
    grid_points: int = 200
    road_class: str = "C"
    speed: float = 20.0
    weighting: Weighting = "Wk"
    daily_duration: float = 8 * 3600.0

    def __post_init__(self) -> None:
        if self.kind not in OBJECTIVE_KINDS:
            raise InvalidInputError(
                f"objective.kind: expected one of {', '.join(OBJECTIVE_KINDS)}, got {self.kind!r}",
                field="objective.kind",
            )
        if not (np.isfinite(self.frequency_hz) and self.frequency_hz > 0):
            raise InvalidInputError(
                f"objective.frequency_hz: expected > 0, got {self.frequency_hz}",
                field="objective.frequency_hz",
            )
        try:
            frequency_grid(self.band_hz[0], self.band_hz[1], max(int(self.grid_points), 2))
        except InvalidInputError as exc:
            raise InvalidInputError(
                f"objective.band_hz: {exc}", field="objective.band_hz"
            ) from None
        if self.dof not in DOF_NAMES:
            raise InvalidInputError(
                f"objective.dof: expected one of {list(DOF_NAMES)}, got {self.dof!r}",
                field="objective.dof",
            )
        if self.reference not in ("road", "floor"):
            raise InvalidInputError(
                f"objective.reference: expected 'road' or 'floor', got {self.reference!r}",
                field="objective.reference",
            )
        if not 10 <= int(self.grid_points) <= 5000:
            raise InvalidInputError(
                f"objective.grid_points: expected 10..5000, got {self.grid_points}",
                field="objective.grid_points",
            )
        if self.kind in COMFORT_KINDS:
            if self.reference != "road":
                raise InvalidInputError(
                    "objective.reference: expected 'road' for a comfort objective",
                    field="objective.reference",
                )
            try:
                class_gd0(self.road_class)
                check_positive("speed", self.speed)
                check_positive("daily_duration", self.daily_duration)
                weighting(1.0, self.weighting)
            except InvalidInputError as exc:
                raise InvalidInputError(
                    f"objective.{exc.field}: {exc}", field=f"objective.{exc.field}"
                ) from None

    def grid(self) -> np.ndarray:
        """The band's log-spaced grid, Hz."""
        return frequency_grid(self.band_hz[0], self.band_hz[1], int(self.grid_points))

    def describe(self) -> str:
        """Human-readable name."""
        what = f"|Z_{self.dof}/Z_{'0' if self.reference == 'road' else '6'}|"
        if self.kind == "at_frequency":
            return f"{what} at {self.frequency_hz:g} Hz"
        if self.kind == "band_peak":
            return f"peak {what} over {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz"
        road = (
            f"{self.dof} acceleration, {self.weighting}, class {self.road_class} road at "
            f"{self.speed:g} m/s"
        )
        if self.kind == "weighted_rms":
            return f"weighted r.m.s. {road}, m/s^2"
        hours = f"{self.daily_duration / 3600:g} h"
        return (
            f"eVDV over {hours}, {road}, m/s^1.75"
            if self.kind == "vdv"
            else f"A(8) for {hours}, {road}, m/s^2"
        )

    def band(self) -> tuple[float, float]:
        """The comfort integral's band, Hz: ISO 8608 0.011-2.83 cycles/m at
        the speed, capped at 80 Hz."""
        return DEFAULT_BAND[0] * self.speed, min(DEFAULT_BAND[1] * self.speed, 80.0)

    def quadrature(self) -> tuple[np.ndarray, np.ndarray]:
        """Frequencies (Hz) and weights ``c`` with ``a_w^2 = sum c |Z/Z0|^2``.

        The road band ([`band`][optim.problem.objectives.Objective.band]) on a log grid of
        ``max(grid_points, 400)`` points; weights by
        [`weights_on`][optim.problem.objectives.Objective.weights_on]."""
        lo, hi = self.band()
        f = frequency_grid(lo, hi, max(int(self.grid_points), 400))
        return f, self.weights_on(f)

    def weights_on(self, f: np.ndarray) -> np.ndarray:
        """Weights ``c`` of the comfort integral on an increasing grid ``f`` (Hz): trapezoidal over
        the nodes inside [`band`][optim.problem.objectives.Objective.band] (zero outside) times ``(2
        pi f)^4 Gq(f) |W(f)|^2``."""
        f = np.asarray(f, dtype=float)
        tw = self.trapezoid_on(f)
        c = np.zeros(f.size)
        m = tw > 0
        c[m] = (
            tw[m]
            * (2 * np.pi * f[m]) ** 4
            * temporal_psd(f[m], self.speed, self.road_class)
            * np.abs(weighting(f[m], self.weighting)) ** 2
        )
        return c

    def trapezoid_on(self, f: np.ndarray) -> np.ndarray:
        """Trapezoidal weights of the nodes of ``f`` (Hz, increasing) inside
        [`band`][optim.problem.objectives.Objective.band]; zero outside it."""
        f = np.asarray(f, dtype=float)
        lo, hi = self.band()
        inside = (f >= lo * (1 - 1e-12)) & (f <= hi * (1 + 1e-12))
        idx = np.flatnonzero(inside)
        tw = np.zeros(f.size)
        if idx.size >= 2:
            df = np.diff(f[idx])
            tw[idx[:-1]] += df / 2
            tw[idx[1:]] += df / 2
        return tw

    def from_aw(self, aw: np.ndarray | float) -> np.ndarray | float:
        """The comfort objective from the weighted r.m.s. ``a_w``."""
        if self.kind == "vdv":
            return EVDV_FACTOR * self.daily_duration**0.25 * aw
        if self.kind == "a8":
            return aw * np.sqrt(self.daily_duration / (8 * 3600.0))
        return aw


#: The study's objective: head/road magnitude at 4 Hz.
STUDY_OBJECTIVE = Objective()


def objective_values(params: Sequence[SystemParameters], objective: Objective) -> np.ndarray:
    """The objective of each parameter set (exact; band peaks refined)."""
    params = list(params)
    if not params:
        return np.zeros(0)
    if objective.kind == "at_frequency":
        fr = frequency_response(params, [objective.frequency_hz])
        return np.atleast_2d(fr.magnitude(objective.dof, objective.reference))[:, 0]
    if objective.kind in COMFORT_KINDS:
        f, c = objective.quadrature()
        m = np.atleast_2d(frequency_response(params, f).magnitude(objective.dof))
        return np.asarray(objective.from_aw(np.sqrt((m**2) @ c)))
    return np.array(
        [
            band_peak(
                p,
                objective.dof,
                objective.reference,
                objective.band_hz,
                points=max(int(objective.grid_points), 400),
            ).magnitude
            for p in params
        ]
    )


def screening_values(
    P: Mapping[str, np.ndarray | float], coupling: str, objective: Objective
) -> np.ndarray:
    """The objective of parameter arrays in one batched evaluation.

    Exact for ``at_frequency`` and the comfort kinds; for ``band_peak`` the maximum over the
    objective's log grid ([`Objective.grid`][optim.problem.objectives.Objective.grid]), a lower
    bound of the refined peak that [`objective_values`][optim.problem.objectives.objective_values]
    returns. Used to screen thousands of designs before a local search.

    Parameters
    ----------
    P : mapping name -> array of shape (B,) or float
        The 23 numeric parameters
        ([`optim.physics.response.response_arrays`][optim.physics.response.response_arrays]).
    coupling : {"series", "parallel"}
    objective : Objective

    Returns
    -------
    ndarray, shape (B,)
    """
    i = DOF_NAMES.index(objective.dof)
    if objective.kind == "at_frequency":
        f = np.array([objective.frequency_hz])
    elif objective.kind in COMFORT_KINDS:
        f, c = objective.quadrature()
    else:
        f = objective.grid()
    z = response_arrays(P, f, coupling)
    with np.errstate(divide="ignore", invalid="ignore"):
        m = np.abs(z[:, i] if objective.reference == "road" else z[:, i] / z[:, FLOOR_DOF])
    if objective.kind == "at_frequency":
        return m[:, 0]
    if objective.kind in COMFORT_KINDS:
        return np.asarray(objective.from_aw(np.sqrt((m**2) @ c)))
    return m.max(axis=1)

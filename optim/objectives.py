"""Objectives of design optimisation and experiments, one definition.

An :class:`Objective` names a scalar response of the model: the head/road
magnitude at a frequency (the study's 4 Hz), or its peak over a band
(default 0.5-20 Hz). :func:`objective_values` evaluates it exactly for a
batch of parameter sets (band peaks refined on the exact model).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .errors import InvalidInputError
from .model import DOF_NAMES, SystemParameters
from .response import band_peak, frequency_grid, frequency_response

__all__ = ["OBJECTIVE_KINDS", "Objective", "STUDY_OBJECTIVE", "objective_values"]

ObjectiveKind = Literal["at_frequency", "band_peak"]
OBJECTIVE_KINDS: tuple[str, ...] = ("at_frequency", "band_peak")


@dataclass(frozen=True, slots=True, kw_only=True)
class Objective:
    """A scalar response of the model to minimise (or record).

    Parameters
    ----------
    kind : {"at_frequency", "band_peak"}
        ``|Z_dof / Z_ref|`` at ``frequency_hz``, or its maximum over
        ``band_hz`` (the true, refined band peak).
    frequency_hz : float, Hz
        Target frequency (default the study's 4 Hz).
    band_hz : (float, float), Hz
        Band of the peak objective (default 0.5-20 Hz).
    dof : str
        Degree of freedom (default the head).
    reference : {"road", "floor"}
    grid_points : int
        Log-spaced frequencies on which optimisers impose the band peak
        (active peaks are then refined on the exact model).
    """

    kind: ObjectiveKind = "at_frequency"
    frequency_hz: float = 4.0
    band_hz: tuple[float, float] = (0.5, 20.0)
    dof: str = "head"
    reference: Literal["road", "floor"] = "road"
    grid_points: int = 200

    def __post_init__(self) -> None:
        if self.kind not in OBJECTIVE_KINDS:
            raise InvalidInputError(
                f"objective.kind: expected one of {', '.join(OBJECTIVE_KINDS)}, got "
                f"{self.kind!r}", field="objective.kind")
        if not (np.isfinite(self.frequency_hz) and self.frequency_hz > 0):
            raise InvalidInputError(
                f"objective.frequency_hz: expected > 0, got {self.frequency_hz}",
                field="objective.frequency_hz")
        try:
            frequency_grid(self.band_hz[0], self.band_hz[1], max(int(self.grid_points), 2))
        except InvalidInputError as exc:
            raise InvalidInputError(f"objective.band_hz: {exc}",
                                    field="objective.band_hz") from None
        if self.dof not in DOF_NAMES:
            raise InvalidInputError(f"objective.dof: expected one of {list(DOF_NAMES)}, got "
                                    f"{self.dof!r}", field="objective.dof")
        if self.reference not in ("road", "floor"):
            raise InvalidInputError(
                f"objective.reference: expected 'road' or 'floor', got {self.reference!r}",
                field="objective.reference")
        if not 10 <= int(self.grid_points) <= 5000:
            raise InvalidInputError(
                f"objective.grid_points: expected 10..5000, got {self.grid_points}",
                field="objective.grid_points")

    def grid(self) -> np.ndarray:
        """The band's log-spaced grid, Hz."""
        return frequency_grid(self.band_hz[0], self.band_hz[1], int(self.grid_points))

    def describe(self) -> str:
        """Human-readable name."""
        what = f"|Z_{self.dof}/Z_{'0' if self.reference == 'road' else '6'}|"
        if self.kind == "at_frequency":
            return f"{what} at {self.frequency_hz:g} Hz"
        return f"peak {what} over {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz"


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
    return np.array([band_peak(p, objective.dof, objective.reference, objective.band_hz,
                               points=max(int(objective.grid_points), 400)).magnitude
                     for p in params])

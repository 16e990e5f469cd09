"""Designs of experiments evaluated on the physics model.

Maps run matrices over a subset of the seven design variables (actual
units) to :class:`~optim.design.Design` objects, evaluates a response for
all runs in one batched frequency response, and flags runs that cannot be
built.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .design import DESIGN_VARIABLES, TAGUCHI_RUN1, Design, Preset
from .errors import InfeasibleDesignError, InvalidInputError
from .response import band_peak, frequency_grid, frequency_response

__all__ = ["Response", "ResponseSpec", "designs_from_runs", "evaluate_runs"]

Response = Literal["at_frequency", "band_peak"]


@dataclass(frozen=True, slots=True, kw_only=True)
class ResponseSpec:
    """Which response of the model a run yields.

    Parameters
    ----------
    kind : {"at_frequency", "band_peak"}
        ``|Z5/Z0|`` of the head at ``frequency_hz`` (the study's 4 Hz), or
        its maximum over ``band_hz``.
    frequency_hz : float, Hz
    band_hz : (float, float), Hz
    dof : str
        Degree of freedom (default the head).
    reference : {"road", "floor"}
    """

    kind: Response = "at_frequency"
    frequency_hz: float = 4.0
    band_hz: tuple[float, float] = (0.5, 20.0)
    dof: str = "head"
    reference: Literal["road", "floor"] = "road"

    def __post_init__(self) -> None:
        if self.kind not in ("at_frequency", "band_peak"):
            raise InvalidInputError(
                f"response.kind: expected 'at_frequency' or 'band_peak', got {self.kind!r}",
                field="response.kind")
        frequency_grid(self.band_hz[0], self.band_hz[1], 2)  # validates the band
        if not (np.isfinite(self.frequency_hz) and self.frequency_hz > 0):
            raise InvalidInputError(
                f"response.frequency_hz: expected > 0, got {self.frequency_hz}",
                field="response.frequency_hz")


def designs_from_runs(names: Sequence[str], Z: np.ndarray, base: Design = TAGUCHI_RUN1
                      ) -> list[Design | InfeasibleDesignError]:
    """One Design per run; variables not in ``names`` come from ``base``.

    Runs whose values are out of a variable's domain come back as the
    :class:`InfeasibleDesignError` that explains why.
    """
    names = list(names)
    unknown = [n for n in names if n not in DESIGN_VARIABLES]
    if unknown:
        raise InvalidInputError(
            f"factors: expected names among {', '.join(DESIGN_VARIABLES)}, got {unknown}",
            field="factors")
    Z = np.atleast_2d(np.asarray(Z, dtype=float))
    if Z.shape[1] != len(names):
        raise InvalidInputError(f"runs: expected {len(names)} columns, got {Z.shape[1]}",
                                field="runs")
    out: list[Design | InfeasibleDesignError] = []
    for row in Z:
        try:
            out.append(base.replace(**dict(zip(names, map(float, row), strict=True))))
        except InvalidInputError as exc:
            out.append(InfeasibleDesignError(str(exc), field=exc.field))
    return out


def evaluate_runs(names: Sequence[str], Z: np.ndarray, preset: Preset,
                  spec: ResponseSpec = ResponseSpec(), base: Design = TAGUCHI_RUN1
                  ) -> tuple[np.ndarray, list[str | None]]:
    """Evaluate every run of a design on the model.

    Parameters
    ----------
    names : sequence of str
        Design variables of the columns of ``Z``.
    Z : ndarray, shape (runs, len(names))
        Actual values (SI; theta in degrees).
    preset : Preset
    spec : ResponseSpec
    base : Design
        Values of the variables not varied.

    Returns
    -------
    y : ndarray, shape (runs,)
        The response; NaN for a run that cannot be built.
    reasons : list of str or None
        Why each infeasible run failed (None when it was evaluated).
    """
    designs = designs_from_runs(names, Z, base)
    params, idx, reasons = [], [], []
    for i, d in enumerate(designs):
        if isinstance(d, InfeasibleDesignError):
            reasons.append(str(d))
            continue
        try:
            params.append(d.parameters(preset))
            idx.append(i)
            reasons.append(None)
        except InvalidInputError as exc:
            reasons.append(str(exc))
    y = np.full(len(designs), np.nan)
    if params:
        if spec.kind == "at_frequency":
            fr = frequency_response(params, [spec.frequency_hz])
            y[idx] = fr.magnitude(spec.dof, spec.reference)[:, 0]
        else:
            y[idx] = [band_peak(p, spec.dof, spec.reference, spec.band_hz).magnitude
                      for p in params]
    return y, reasons


"""One-call evaluation of a design or parameter set: everything
``POST /v1/evaluate`` reports for it."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from optim.errors import InvalidInputError
from optim.physics.design import Design
from optim.physics.model import DOF_NAMES, Matrices, SystemParameters, assemble
from optim.physics.presets import get_preset
from optim.physics.response import (
    FrequencyResponse,
    Modes,
    Peak,
    Reference,
    band_peak,
    find_peaks,
    frequency_response,
    modes,
    value_at,
)

__all__ = ["OUTPUTS", "Evaluation", "evaluate", "resolve_parameters"]

#: Optional outputs of [`evaluate`][optim.physics.evaluate.evaluate].
OUTPUTS = ("transmissibility", "peaks", "modes", "matrices")


@dataclass(frozen=True, slots=True)
class Evaluation:
    """Everything [`evaluate`][optim.physics.evaluate.evaluate] computed (unrequested parts are
    None).

    Attributes
    ----------
    parameters : SystemParameters
        The effective 7-DOF parameters.
    response : FrequencyResponse or None
    peaks : list of Peak or None
        Local maxima of the chosen DOF's transmissibility over the grid band.
    band_peak : Peak or None
        Largest value over the grid band.
    target : Peak or None
        Value at ``target_hz`` (the study's 4 Hz).
    modes : Modes or None
    matrices : Matrices or None
    """

    parameters: SystemParameters
    response: FrequencyResponse | None
    peaks: list[Peak] | None
    band_peak: Peak | None
    target: Peak | None
    modes: Modes | None
    matrices: Matrices | None


def resolve_parameters(
    preset: str = "study-calibrated",
    design: Design | None = None,
    parameters: SystemParameters | None = None,
) -> SystemParameters:
    """Effective parameters from a preset, a design on a preset, or explicit ones.

    Raises
    ------
    InvalidInputError
        If both ``design`` and ``parameters`` are given, or the preset is unknown.
    InfeasibleDesignError
        If the design cannot be built or carry the driver.
    """
    if design is not None and parameters is not None:
        raise InvalidInputError(
            "design, parameters: expected at most one of them, got both", field="parameters"
        )
    if parameters is not None:
        return parameters
    p = get_preset(preset)
    return design.parameters(p) if design is not None else p.parameters


def evaluate(
    params: SystemParameters,
    frequencies: np.ndarray,
    *,
    outputs: Iterable[str] = OUTPUTS,
    dof: int | str = "head",
    reference: Reference = "road",
    target_hz: float = 4.0,
) -> Evaluation:
    """Frequency response, peaks, modes and matrices of one parameter set.

    Parameters
    ----------
    params : SystemParameters
    frequencies : ndarray, Hz
        Grid; its positive range is the peak-search band.
    outputs : iterable of str
        Subset of [`OUTPUTS`][optim.physics.evaluate.OUTPUTS].
    dof : int or str
        DOF whose peaks are reported (default the head).
    reference : {"road", "floor"}
        Reference of the reported peaks.
    target_hz : float, Hz
        Frequency of the reported target value (default 4 Hz).
    """
    outs = set(outputs)
    unknown = outs - set(OUTPUTS)
    if unknown:
        raise InvalidInputError(
            f"outputs: expected a subset of {list(OUTPUTS)}, got {sorted(unknown)}", field="outputs"
        )
    if dof not in DOF_NAMES and not isinstance(dof, int):
        raise InvalidInputError(f"dof: expected one of {list(DOF_NAMES)}, got {dof!r}", field="dof")
    f = np.asarray(frequencies, dtype=float)
    response = frequency_response(params, f) if "transmissibility" in outs else None
    peaks = bp = target = None
    if "peaks" in outs:
        band = (max(float(f.min()), 1e-3), float(f.max()))
        peaks = find_peaks(params, dof, reference, band_hz=band)
        bp = band_peak(params, dof, reference, band_hz=band)
        target = value_at(params, target_hz, dof, reference)
    return Evaluation(
        parameters=params,
        response=response,
        peaks=peaks,
        band_peak=bp,
        target=target,
        modes=modes(params) if "modes" in outs else None,
        matrices=assemble(params) if "matrices" in outs else None,
    )

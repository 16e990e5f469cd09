"""Figures: transmissibility and ride plots as PNG or SVG."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from service.schemas.comfort import SimulateRequest
from service.schemas.common import (
    STRICT,
    DesignIn,
    DofName,
    Hz,
    ParametersIn,
    PresetName,
    ReferenceName,
    RequestModel,
)
from service.schemas.model import HEAD_ONLY

__all__ = ["FigureFormat", "TransmissibilityFigureRequest", "RideFigureRequest"]

# -- figures -------------------------------------------------------------------------

FigureFormat = Literal["png", "svg"]


class TransmissibilityFigureRequest(RequestModel):
    """A transmissibility figure of a preset, a design on it, or explicit parameters."""

    model_config = STRICT
    preset: PresetName = Field(
        "study-calibrated", description="Preset supplying every parameter the design does not set."
    )
    design: DesignIn | None = Field(None, description="Design variables.")
    parameters: ParametersIn | None = Field(
        None, description="Explicit 7-DOF parameters (exclusive with `design`)."
    )
    dofs: list[DofName] = Field(
        default_factory=lambda: list(HEAD_ONLY),
        min_length=1,
        max_length=7,
        description="DOFs drawn.",
    )
    reference: ReferenceName = Field("road", description="Z_i/Z0 (road) or Z_i/Z6 (vehicle floor).")
    band_hz: tuple[Hz, Hz] = Field((0.1, 30.0), description="Frequency axis (low, high), Hz.")
    format: FigureFormat = Field("png", description="PNG or SVG.")


class RideFigureRequest(SimulateRequest):
    """The comfort time history of a simulation (the body of /v1/simulate and a format)."""

    format: FigureFormat = Field("png", description="PNG or SVG.")

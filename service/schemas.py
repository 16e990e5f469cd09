"""Pydantic request and response models of the HTTP API (SI units)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "DesignIn", "ParametersIn", "GridIn", "EvaluateRequest", "PeakOut", "CurveOut",
    "ModeOut", "MatricesOut", "EvaluateResponse", "Health", "Problem",
]

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)

DofName = Literal["seat", "pelvis", "upper_body", "viscera", "head", "vehicle_body", "wheel"]
OutputName = Literal["transmissibility", "peaks", "modes", "matrices"]


class DesignIn(BaseModel):
    """The seven structural design variables."""

    model_config = _STRICT
    beam_length: float = Field(gt=0, description="Honeycomb inclined beam length l = m, m.")
    vertical_length: float = Field(gt=0, description="Honeycomb vertical connection d, m.")
    horizontal_length: float = Field(ge=0, description="Honeycomb horizontal connection L, m.")
    wall_thickness: float = Field(gt=0, description="Honeycomb wall thickness t, m.")
    bar_length: float = Field(gt=0, description="Isolator bar length l_d, m.")
    spring_stiffness: float = Field(gt=0, description="Isolator horizontal spring k, N/m.")
    theta_deg: float = Field(gt=0, lt=180, description="Isolator assembly angle theta, degrees.")


def _mass(name: str) -> float:
    return Field(gt=0, description=f"Mass {name}, kg.")


def _stiff(name: str) -> float:
    return Field(gt=0, description=f"Stiffness {name}, N/m.")


def _damp(name: str) -> float:
    return Field(ge=0, description=f"Damping coefficient {name}, N s/m.")


class ParametersIn(BaseModel):
    """Explicit 7-DOF parameters (all required)."""

    model_config = _STRICT
    m1: float = _mass("m1, seat structure and cushion")
    m2: float = _mass("m2, pelvis")
    m3: float = _mass("m3, upper body")
    m4: float = _mass("m4, viscera")
    m5: float = _mass("m5, head")
    m6: float = _mass("m6, quarter-vehicle body")
    m7: float = _mass("m7, wheel and tyre")
    k1: float = _stiff("k1, seat suspension")
    k2: float = _stiff("k2, pelvis tissue")
    k2c: float = _stiff("k2c, cushion")
    k3: float = _stiff("k3, pelvis-upper body")
    k4: float = _stiff("k4, viscera")
    k5: float = _stiff("k5, neck")
    k6: float = _stiff("k6, vehicle suspension")
    k7: float = _stiff("k7, tyre")
    c1: float = _damp("c1, seat suspension")
    c2: float = _damp("c2, pelvis tissue")
    c2c: float = _damp("c2c, cushion")
    c3: float = _damp("c3, pelvis-upper body")
    c4: float = _damp("c4, viscera")
    c5: float = _damp("c5, neck")
    c6: float = _damp("c6, vehicle suspension")
    c7: float = _damp("c7, tyre")
    coupling: Literal["series", "parallel"] = Field(
        "series", description="Cushion and pelvis tissue in series (exact) or in parallel.")


class GridIn(BaseModel):
    """Frequency grid."""

    model_config = _STRICT
    start_hz: float = Field(0.1, gt=0, description="First frequency, Hz.")
    stop_hz: float = Field(30.0, gt=0, description="Last frequency, Hz (> start_hz).")
    points: int = Field(500, ge=2, description="Number of points, 2 to the service limit "
                        "(default 20,000).")
    spacing: Literal["log", "linear"] = Field("log", description="Grid spacing.")


class EvaluateRequest(BaseModel):
    """Evaluate a preset, a design on a preset, or explicit parameters."""

    model_config = _STRICT
    preset: Literal["literature", "study-calibrated"] = Field(
        "study-calibrated", description="Preset supplying every parameter the design does "
        "not set (ignored when `parameters` is given).")
    design: DesignIn | None = Field(None, description="Design variables; k1, c1, k2c, c2c "
                                    "follow from the component models.")
    parameters: ParametersIn | None = Field(None, description="Explicit 7-DOF parameters "
                                            "(exclusive with `design`).")
    grid: GridIn = Field(default_factory=GridIn, description="Frequency grid, Hz.")
    outputs: list[OutputName] = Field(
        default_factory=lambda: ["transmissibility", "peaks", "modes", "matrices"],
        description="Parts of the response to compute.")
    peak_dof: DofName = Field("head", description="DOF whose peaks are reported.")
    peak_reference: Literal["road", "floor"] = Field(
        "road", description="Peaks of Z_dof/Z0 (road) or Z_dof/Z6 (vehicle floor).")
    target_hz: float = Field(4.0, gt=0, description="Frequency of the reported target "
                             "value, Hz (the study's 4 Hz).")


class PeakOut(BaseModel):
    """A transmissibility value at a frequency."""

    frequency_hz: float = Field(description="Frequency, Hz.")
    magnitude: float = Field(description="|Z_dof / Z_ref|, dimensionless.")
    level_db: float = Field(description="20 log10 of the magnitude, dB.")


class CurveOut(BaseModel):
    """Transmissibility of one DOF over the grid."""

    magnitude: list[float] = Field(description="|Z_i / Z_ref|, dimensionless.")
    level_db: list[float] = Field(description="20 log10 |Z_i / Z_ref|, dB.")
    phase_deg: list[float] = Field(description="Phase of Z_i / Z_ref, degrees.")


class ModeOut(BaseModel):
    """One oscillatory mode."""

    natural_frequency_hz: float = Field(description="Undamped natural frequency, Hz.")
    damped_frequency_hz: float = Field(description="Damped natural frequency, Hz.")
    damping_ratio: float = Field(description="Damping ratio, dimensionless.")
    shape_magnitude: dict[str, float] = Field(description="|displacement| per DOF, "
                                              "largest = 1.")
    shape_phase_deg: dict[str, float] = Field(description="Phase per DOF, degrees.")


class MatricesOut(BaseModel):
    """M z'' + C z' + K z = F z0 + G z0'."""

    coordinates: list[str] = Field(description="Row names: z1..z7, then zc (series).")
    M: list[list[float]] = Field(description="Mass matrix, kg.")
    C: list[list[float]] = Field(description="Damping matrix, N s/m.")
    K: list[list[float]] = Field(description="Stiffness matrix, N/m.")
    F: list[float] = Field(description="Road displacement input vector, N/m.")
    G: list[float] = Field(description="Road velocity input vector, N s/m.")


class EvaluateResponse(BaseModel):
    """Result of /v1/evaluate."""

    preset: str | None = Field(description="Preset used, null for explicit parameters.")
    parameters: dict[str, float | str] = Field(description="Effective 7-DOF parameters, SI.")
    frequencies_hz: list[float] | None = Field(description="Grid, Hz.")
    road: dict[str, CurveOut] | None = Field(description="Z_i / Z0 per DOF.")
    floor: dict[str, CurveOut] | None = Field(description="Z_i / Z6 per DOF.")
    peaks: list[PeakOut] | None = Field(description="Local maxima of the peak DOF.")
    band_peak: PeakOut | None = Field(description="Largest value over the grid band.")
    target: PeakOut | None = Field(description="Value at target_hz.")
    modes: list[ModeOut] | None = Field(description="Oscillatory modes.")
    matrices: MatricesOut | None = Field(description="System matrices.")


class Health(BaseModel):
    """Liveness."""

    status: Literal["ok"] = Field(description="Always 'ok' when the service answers.")
    version: str = Field(description="seatopt version.")


class Problem(BaseModel):
    """RFC 9457 problem details."""

    type: str = Field(description="Problem type URI.")
    title: str = Field(description="Short summary.")
    status: int = Field(description="HTTP status.")
    detail: str = Field(description="What went wrong.")
    errors: list[dict] = Field(default_factory=list,
                               description="Per-field errors: field, message.")

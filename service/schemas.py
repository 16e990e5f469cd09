"""Pydantic request and response models of the HTTP API (SI units)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from optim.comfort.exposure import Purpose
from optim.comfort.metrics import OffsetMode, Weighting
from optim.doe.designs import AlphaRule, CubeKind
from optim.doe.taguchi import SNKind
from optim.solvers.nlp import DEFAULT_BASINS, DEFAULT_SCREENING, DEFAULT_STARTS

__all__ = [
    "DesignIn",
    "ParametersIn",
    "GridIn",
    "EvaluateRequest",
    "PeakOut",
    "CurveOut",
    "ModeOut",
    "MatricesOut",
    "EvaluateResponse",
    "Health",
    "Problem",
]

_STRICT = ConfigDict(extra="forbid", allow_inf_nan=False)


class _In(BaseModel):
    """A request model: unknown fields are refused; a body with very many refuses them
    in one error (a per-field error each would cost seconds for 300,000 of them)."""

    model_config = _STRICT

    @model_validator(mode="before")
    @classmethod
    def _few_unknown_fields(cls, data: Any) -> Any:
        if isinstance(data, dict) and len(data) > len(cls.model_fields) + _MANY_UNKNOWN:
            unknown = [k for k in data if k not in cls.model_fields]
            if len(unknown) > _MANY_UNKNOWN:
                raise PydanticCustomError(
                    "extra_forbidden",
                    "{n} unknown fields, e.g. {names}",
                    {"n": len(unknown), "names": ", ".join(map(str, unknown[:5]))},
                )
        return data


_MANY_UNKNOWN = 50


class _Out(BaseModel):
    """A response model: a number field never carries NaN or infinity (building one
    with such a value fails, and the service answers 422 `not-finite`)."""

    model_config = ConfigDict(allow_inf_nan=False)


#: Request numbers are strict: a JSON number (an integer is a valid float), never a
#: boolean or a numeric string, as the schema says.
Num = Annotated[float, Field(strict=True)]


def _whole(v: Any) -> Any:
    """JSON Schema's integer includes 466.0; booleans and strings stay refused."""
    return int(v) if isinstance(v, float) and v.is_integer() else v


Int = Annotated[int, BeforeValidator(_whole), Field(strict=True)]
#: A measured response or run value: bounded so that squares and sums stay finite.
Measured = Annotated[float, Field(strict=True, ge=-1e100, le=1e100)]
#: An acceleration sample, m/s^2 (bounded so that fourth powers stay finite).
Accel = Annotated[float, Field(strict=True, ge=-1e6, le=1e6)]
#: A frequency, Hz.
Hz = Annotated[float, Field(strict=True, gt=0, le=10_000)]
Seed = Annotated[int, Field(strict=True, ge=0, le=2**32 - 1), BeforeValidator(_whole)]

DofName = Literal["seat", "pelvis", "upper_body", "viscera", "head", "vehicle_body", "wheel"]
OutputName = Literal["transmissibility", "peaks", "modes", "matrices"]
ReferenceName = Literal["road", "floor"]

# defaults of the list fields (typed, so that their default factories are)
_BOTH_REFERENCES: tuple[ReferenceName, ...] = ("road", "floor")
_ALL_OUTPUTS: tuple[OutputName, ...] = ("transmissibility", "peaks", "modes", "matrices")
_HEAD: tuple[DofName, ...] = ("head",)


class DesignIn(_In):
    """The seven structural design variables."""

    model_config = _STRICT
    beam_length: Num = Field(
        ge=1e-6, le=1.0, description="Honeycomb inclined beam length l = m, m."
    )
    vertical_length: Num = Field(ge=1e-6, le=1.0, description="Honeycomb vertical connection d, m.")
    horizontal_length: Num = Field(
        ge=0, le=1.0, description="Honeycomb horizontal connection L, m."
    )
    wall_thickness: Num = Field(ge=1e-6, le=1.0, description="Honeycomb wall thickness t, m.")
    bar_length: Num = Field(ge=1e-6, le=1.0, description="Isolator bar length l_d, m.")
    spring_stiffness: Num = Field(ge=1e-6, le=1e9, description="Isolator horizontal spring k, N/m.")
    theta_deg: Num = Field(gt=0, lt=180, description="Isolator assembly angle theta, degrees.")


def _mass(name: str) -> float:
    return Field(ge=1e-6, le=1e6, description=f"Mass {name}, kg.")


def _stiff(name: str) -> float:
    return Field(ge=1e-6, le=1e12, description=f"Stiffness {name}, N/m.")


def _damp(name: str) -> float:
    return Field(ge=0, le=1e10, description=f"Damping coefficient {name}, N s/m.")


class ParametersIn(_In):
    """Explicit 7-DOF parameters (all required)."""

    model_config = _STRICT
    m1: Num = _mass("m1, seat structure and cushion")
    m2: Num = _mass("m2, pelvis")
    m3: Num = _mass("m3, upper body")
    m4: Num = _mass("m4, viscera")
    m5: Num = _mass("m5, head")
    m6: Num = _mass("m6, quarter-vehicle body")
    m7: Num = _mass("m7, wheel and tyre")
    k1: Num = _stiff("k1, seat suspension")
    k2: Num = _stiff("k2, pelvis tissue")
    k2c: Num = _stiff("k2c, cushion")
    k3: Num = _stiff("k3, pelvis-upper body")
    k4: Num = _stiff("k4, viscera")
    k5: Num = _stiff("k5, neck")
    k6: Num = _stiff("k6, vehicle suspension")
    k7: Num = _stiff("k7, tyre")
    c1: Num = _damp("c1, seat suspension")
    c2: Num = _damp("c2, pelvis tissue")
    c2c: Num = _damp("c2c, cushion")
    c3: Num = _damp("c3, pelvis-upper body")
    c4: Num = _damp("c4, viscera")
    c5: Num = _damp("c5, neck")
    c6: Num = _damp("c6, vehicle suspension")
    c7: Num = _damp("c7, tyre")
    coupling: Literal["series", "parallel"] = Field(
        "series", description="Cushion and pelvis tissue in series (exact) or in parallel."
    )


class GridIn(_In):
    """Frequency grid."""

    model_config = _STRICT
    start_hz: Num = Field(0.1, gt=0, le=10_000, description="First frequency, Hz.")
    stop_hz: Num = Field(30.0, gt=0, le=10_000, description="Last frequency, Hz (> start_hz).")
    points: Int = Field(
        500, ge=2, description="Number of points, 2 to the service limit (default 20,000)."
    )
    spacing: Literal["log", "linear"] = Field("log", description="Grid spacing.")


class EvaluateRequest(_In):
    """Evaluate a preset, a design on a preset, or explicit parameters."""

    model_config = _STRICT
    preset: Literal["literature", "study-calibrated"] = Field(
        "study-calibrated",
        description="Preset supplying every parameter the design does "
        "not set (ignored when `parameters` is given).",
    )
    design: DesignIn | None = Field(
        None, description="Design variables; k1, c1, k2c, c2c follow from the component models."
    )
    parameters: ParametersIn | None = Field(
        None, description="Explicit 7-DOF parameters (exclusive with `design`)."
    )
    grid: GridIn = Field(default_factory=GridIn, description="Frequency grid, Hz.")
    dofs: list[DofName] | None = Field(
        None,
        min_length=1,
        description="DOFs whose transmissibility curves are returned (default all seven).",
    )
    references: list[ReferenceName] = Field(
        default_factory=lambda: list(_BOTH_REFERENCES),
        min_length=1,
        description="Curves returned: Z_i/Z0 (road), Z_i/Z6 (floor) or both.",
    )
    outputs: list[OutputName] = Field(
        default_factory=lambda: list(_ALL_OUTPUTS),
        description="Parts of the response to compute.",
    )
    peak_dof: DofName = Field("head", description="DOF whose peaks are reported.")
    peak_reference: Literal["road", "floor"] = Field(
        "road", description="Peaks of Z_dof/Z0 (road) or Z_dof/Z6 (vehicle floor)."
    )
    target_hz: Num = Field(
        4.0,
        gt=0,
        le=10_000,
        description="Frequency of the reported target value, Hz (the study's 4 Hz).",
    )
    road: RoadIn | None = Field(
        None,
        description="If given, ISO 2631-1 comfort of the head on this road (frequency domain).",
    )


class PeakOut(_Out):
    """A transmissibility value at a frequency."""

    frequency_hz: float = Field(description="Frequency, Hz.")
    magnitude: float = Field(description="|Z_dof / Z_ref|, dimensionless.")
    level_db: float = Field(description="20 log10 of the magnitude, dB.")


class CurveOut(_Out):
    """Transmissibility of one DOF over the grid."""

    magnitude: list[float] = Field(description="|Z_i / Z_ref|, dimensionless.")
    level_db: list[float] = Field(description="20 log10 |Z_i / Z_ref|, dB.")
    phase_deg: list[float] = Field(description="Phase of Z_i / Z_ref, degrees.")


class ModeOut(_Out):
    """One oscillatory mode."""

    natural_frequency_hz: float = Field(description="Undamped natural frequency, Hz.")
    damped_frequency_hz: float = Field(description="Damped natural frequency, Hz.")
    damping_ratio: float = Field(description="Damping ratio, dimensionless.")
    shape_magnitude: dict[str, float] = Field(description="|displacement| per DOF, largest = 1.")
    shape_phase_deg: dict[str, float] = Field(description="Phase per DOF, degrees.")


class MatricesOut(_Out):
    """M z'' + C z' + K z = F z0 + G z0'."""

    coordinates: list[str] = Field(description="Row names: z1..z7, then zc (series).")
    M: list[list[float]] = Field(description="Mass matrix, kg.")
    C: list[list[float]] = Field(description="Damping matrix, N s/m.")
    K: list[list[float]] = Field(description="Stiffness matrix, N/m.")
    F: list[float] = Field(description="Road displacement input vector, N/m.")
    G: list[float] = Field(description="Road velocity input vector, N s/m.")


class EvaluateResponse(_Out):
    """Result of /v1/evaluate."""

    preset: str | None = Field(description="Preset used, null for explicit parameters.")
    parameters: dict[str, float | str] = Field(description="Effective 7-DOF parameters, SI.")
    frequencies_hz: list[float] | None = Field(description="Grid, Hz.")
    road: dict[str, CurveOut] | None = Field(
        description="Z_i / Z0 per requested DOF (null unless `road` is in `references`)."
    )
    floor: dict[str, CurveOut] | None = Field(
        description="Z_i / Z6 per requested DOF (null unless `floor` is in `references`)."
    )
    peaks: list[PeakOut] | None = Field(description="Local maxima of the peak DOF.")
    band_peak: PeakOut | None = Field(description="Largest value over the grid band.")
    target: PeakOut | None = Field(description="Value at target_hz.")
    modes: list[ModeOut] | None = Field(description="Oscillatory modes.")
    matrices: MatricesOut | None = Field(description="System matrices.")
    comfort: ComfortOut | None = Field(None, description="Comfort on the requested road.")


class Health(_Out):
    """Liveness."""

    status: Literal["ok"] = Field(description="Always 'ok' when the service answers.")
    version: str = Field(description="seatopt version.")


class ProblemField(_Out):
    """One failing field."""

    field: str = Field(
        description="Dotted path into the request, e.g. `factors.0.high`, "
        "`design.theta_deg`; `body` for the whole body."
    )
    message: str = Field(description="What is wrong with it.")


class Problem(_Out):
    """RFC 9457 problem details (`application/problem+json`)."""

    type: str = Field(
        description="Problem type URI, https://seatopt.dev/problems/<kind> "
        "with kind one of validation, domain, not-finite, bad-request, "
        "not-found, method-not-allowed, conflict, body-too-large, "
        "too-many-requests, solver, internal."
    )
    title: str = Field(description="Short summary.")
    status: int = Field(description="HTTP status.")
    detail: str = Field(description="What went wrong.")
    errors: list[ProblemField] = Field(
        default_factory=list, description="Per-field errors (at most SEATOPT_MAX_ERRORS)."
    )


# -- design of experiments ---------------------------------------------------------

SolveStatus = Literal[
    "optimal", "acceptable", "infeasible", "max_iterations", "time_limit", "failed", "cancelled"
]

DesignVariable = Literal[
    "beam_length",
    "vertical_length",
    "horizontal_length",
    "wall_thickness",
    "bar_length",
    "spring_stiffness",
    "theta_deg",
]


class FactorIn(_In):
    """A factor with bounds in actual units."""

    model_config = _STRICT
    name: str = Field(
        min_length=1,
        description="Factor name; a design variable "
        "(beam_length, ..., theta_deg) when the design is evaluated on the model.",
    )
    low: Num = Field(
        ge=-1e12, le=1e12, description="Lower bound, actual units (SI; theta in degrees)."
    )
    high: Num = Field(ge=-1e12, le=1e12, description="Upper bound, actual units (> low).")
    units: str = Field("", description="Units label.")


class ResponseIn(_In):
    """Model response for each run."""

    model_config = _STRICT
    kind: Literal["at_frequency", "band_peak"] = Field(
        "at_frequency", description="|Z_dof/Z_ref| at frequency_hz, or its maximum over band."
    )
    frequency_hz: Num = Field(4.0, gt=0, le=10_000, description="Frequency, Hz (the study's 4 Hz).")
    band_hz: tuple[Hz, Hz] = Field((0.5, 20.0), description="Band (low, high), Hz.")
    dof: DofName = Field("head", description="Degree of freedom.")
    reference: Literal["road", "floor"] = Field("road", description="Reference motion.")


class ModelEvaluationIn(_In):
    """Evaluate every run on the physics model."""

    model_config = _STRICT
    preset: Literal["literature", "study-calibrated"] = Field(
        "study-calibrated", description="Preset supplying the non-design parameters."
    )
    response: ResponseIn = Field(default_factory=ResponseIn, description="Response.")
    base_design: DesignIn | None = Field(
        None,
        description="Values of the design variables not varied (default the study's "
        "Taguchi run 1).",
    )


class DoeRequest(_In):
    """Build a design; optionally evaluate it on the model."""

    model_config = _STRICT
    kind: Literal["ccd", "full-factorial", "box-behnken", "lhs"] = Field(
        "ccd", description="Design family."
    )
    factors: list[FactorIn] = Field(min_length=1, max_length=10, description="Factors with bounds.")
    ccd_kind: Literal["circumscribed", "inscribed", "face-centred"] = Field(
        "circumscribed", description="CCD variant."
    )
    alpha: AlphaRule | Num = Field(
        "rotatable",
        description="CCD axial distance rule or value, coded units: rotatable "
        "F^(1/4) (F cube runs), orthogonal, spherical sqrt(k), practical k^(1/4) "
        "(Design-Expert), face 1.",
    )
    cube: CubeKind = Field(
        "full",
        description="CCD cube: the full 2^k, or for 5 to 8 factors the resolution V "
        "fraction (main effects and two-factor interactions unaliased).",
    )
    center: Int = Field(
        6,
        ge=0,
        le=50,
        description="Centre points (CCD, Box-Behnken). "
        "Box-Behnken designs exist for 3, 4, 5, 6, 7, 9 and 10 factors "
        "here (Box & Behnken 1960).",
    )
    bounds_at: Literal["factorial", "axial"] = Field(
        "factorial", description="Whether the bounds are the CCD's +-1 or +-alpha levels."
    )
    levels: Literal[2, 3] = Field(2, description="Full-factorial levels.")
    runs: Int = Field(20, ge=2, le=10_000, description="Latin hypercube runs.")
    seed: Seed = Field(0, description="Latin hypercube seed.")
    evaluate: ModelEvaluationIn | None = Field(
        None, description="Evaluate each run on the model (factor names must be design variables)."
    )


class DoeResponse(_Out):
    """A design in coded and actual units."""

    factors: list[str] = Field(description="Factor names, column order.")
    coded: list[list[float]] = Field(description="Coded runs, (z - centre) / half-range.")
    actual: list[list[float]] = Field(description="Runs in actual units.")
    alpha: float | None = Field(description="CCD axial distance, coded units.")
    responses: list[float | None] | None = Field(
        description="Model response per run (null where the run cannot be built)."
    )
    infeasible: list[str | None] | None = Field(description="Why a run could not be built.")
    violated: list[list[str]] | None = Field(
        None,
        description="Design constraints (optim.problem.constraints defaults) each run violates.",
    )


class AnovaRequest(_In):
    """Fit a response surface to supplied runs, or to a design evaluated on the model."""

    model_config = _STRICT
    order: Literal["linear", "2fi", "quadratic", "cubic"] = Field(
        "quadratic", description="Model order."
    )
    factors: list[FactorIn] | None = Field(
        None,
        description="Factors (for coding and actual-unit coefficients); required with "
        "`runs` unless `coded` is true.",
    )
    runs: list[list[Measured]] | None = Field(
        None, description="Runs, one row per run (actual units, or coded)."
    )
    coded: bool = Field(False, description="Whether `runs` are already coded.")
    responses: list[Measured] | None = Field(
        None, description="Measured response per run, its own units."
    )
    design: DoeRequest | None = Field(
        None,
        description="Instead of runs: build this design and evaluate it on the model "
        "(its `evaluate` block, or the defaults).",
    )


class AnovaRowOut(_Out):
    """An ANOVA source; F and p are null when not estimable."""

    source: str = Field(description="Source of variation.")
    ss: float = Field(description="Sum of squares, response units squared.")
    df: int = Field(description="Degrees of freedom.")
    ms: float | None = Field(description="Mean square.")
    f: float | None = Field(description="F value, dimensionless.")
    p: float | None = Field(description="p value (Prob > F), dimensionless.")


class CoefficientOut(_Out):
    """Coded coefficient."""

    term: str = Field(description="Term name.")
    estimate: float = Field(description="Coefficient, coded units.")
    std_error: float | None = Field(
        description="Standard error; null when no residual degrees of freedom remain."
    )
    ci_low: float | None = Field(
        description="95 % confidence interval, low; null when not estimable."
    )
    ci_high: float | None = Field(
        description="95 % confidence interval, high; null when not estimable."
    )
    vif: float | None = Field(description="Variance inflation factor, dimensionless.")
    actual: float | None = Field(description="Coefficient of the same term in actual units.")


class FitStatisticsOut(_Out):
    """Design-Expert fit statistics."""

    std_dev: float = Field(description="Residual standard deviation.")
    mean: float = Field(description="Mean response, response units.")
    cv_percent: float | None = Field(
        description="Coefficient of variation, %; null when the mean response is zero (see notes)."
    )
    r2: float | None = Field(
        description="R^2, dimensionless; null when the responses do not vary (see notes)."
    )
    adj_r2: float | None = Field(
        description="Adjusted R^2, dimensionless; null when undefined (see notes)."
    )
    pred_r2: float | None = Field(description="Predicted R^2, dimensionless.")
    press: float | None = Field(description="PRESS, response units squared.")
    adequate_precision: float | None = Field(
        description="Adequate precision (signal to noise), dimensionless."
    )


class SequentialOut(_Out):
    """Sequential model sum of squares row."""

    source: str = Field(description="e.g. 'Quadratic vs 2FI'.")
    ss: float = Field(description="Added sum of squares.")
    df: int = Field(description="Added degrees of freedom.")
    f: float | None = Field(description="F value, dimensionless.")
    p: float | None = Field(description="p value, dimensionless.")
    aliased: bool = Field(description="The model is aliased in this design.")
    lack_of_fit_p: float | None = Field(description="Lack-of-fit p of this order, dimensionless.")
    suggested: bool = Field(description="Suggested model.")


class CanonicalOut(_Out):
    """Canonical analysis of a quadratic."""

    nature: str = Field(description="minimum, maximum, saddle or ridge.")
    stationary_point_coded: list[float] | None = Field(description="Coded stationary point.")
    stationary_response: float | None = Field(
        description="Predicted response there, response units."
    )
    eigenvalues: list[float] = Field(description="Eigenvalues of the quadratic form.")


class AnovaResponse(_Out):
    """Fit and ANOVA."""

    factors: list[str] = Field(description="Factor names.")
    responses: list[float] = Field(description="Responses fitted.")
    coefficients: list[CoefficientOut] = Field(description="Coefficients.")
    anova: list[AnovaRowOut] = Field(description="ANOVA table (Type III partial SS).")
    notes: list[str] = Field(description="What could not be estimated and why.")
    fit_statistics: FitStatisticsOut = Field(description="Fit statistics.")
    sequential: list[SequentialOut] = Field(description="Sequential model sums of squares.")
    leverage: list[float] = Field(description="Leverage per run.")
    cooks_distance: list[float] | None = Field(description="Cook's distance per run.")
    externally_studentized: list[float] | None = Field(
        description="Externally studentised residual per run."
    )
    canonical: CanonicalOut | None = Field(description="Canonical analysis (quadratic).")


class TaguchiFactorIn(_In):
    """A factor of an orthogonal-array experiment."""

    model_config = _STRICT
    name: str = Field(
        min_length=1, description="Factor name (a design variable when evaluated on the model)."
    )
    levels: list[Measured] = Field(
        min_length=2, max_length=3, description="Level values, actual units."
    )
    column: Annotated[int, Field(strict=True, ge=0), BeforeValidator(_whole)] | None = Field(
        None, description="0-based array column (default: in order)."
    )


class TaguchiRequest(_In):
    """Analyse an orthogonal-array experiment."""

    model_config = _STRICT
    array: Literal["L4", "L8", "L9", "L12", "L16", "L18", "L27"] = Field(
        "L8", description="Orthogonal array."
    )
    factors: list[TaguchiFactorIn] = Field(min_length=1, description="Factors and levels.")
    responses: list[list[Measured]] | None = Field(
        None, description="Measured responses, one list (replicates) per run."
    )
    evaluate: ModelEvaluationIn | None = Field(
        None, description="Evaluate the runs on the model instead."
    )
    kind: SNKind = Field(
        "smaller",
        description="S/N ratio: smaller, larger, nominal (10 log(ybar^2/s^2)), "
        "nominal-taguchi (Taguchi's 10 log((Sm - Ve)/(n Ve))), nominal-variance "
        "(-10 log s^2).",
    )
    pool: Literal["auto"] | list[str] | None = Field(
        "auto", description="Factors pooled into the error."
    )


class LevelTableOut(_Out):
    """Response table of one factor."""

    factor: str = Field(description="Factor name.")
    means: list[float] = Field(description="Mean response per level.")
    sn_db: list[float] = Field(description="Mean S/N per level, dB.")
    delta_mean: float = Field(description="Max - min of the level means, response units.")
    delta_sn_db: float = Field(description="Max - min of the level S/N, dB.")
    rank_mean: int = Field(description="Rank by delta of means (1 = strongest).")
    rank_sn: int = Field(description="Rank by delta of S/N.")
    effect: float | None = Field(
        description="mean(level 2) - mean(level 1), two levels, response units."
    )
    best_level: int = Field(description="0-based level with the best S/N.")


class TaguchiAnovaOut(_Out):
    """Taguchi ANOVA source."""

    source: str = Field(description="Factor, 'Error (pooled)' or 'Total'.")
    ss: float = Field(description="Sum of squares.")
    df: int = Field(description="Degrees of freedom.")
    ms: float | None = Field(description="Mean square.")
    f: float | None = Field(description="F value, dimensionless.")
    p: float | None = Field(description="p value, dimensionless.")
    pure_ss: float = Field(
        description="Pure sum of squares SS - df Ve (error: SS_e + "
        "df_factors Ve; 0 for a pooled factor)."
    )
    contribution_percent: float = Field(
        description="Taguchi's percent contribution, 100 pure SS / SS_T, %."
    )
    raw_percent: float = Field(description="Raw share, 100 SS / SS_T, %.")
    pooled: bool = Field(description="Pooled into the error.")


class TaguchiResponse(_Out):
    """Taguchi analysis."""

    levels: list[list[int]] = Field(description="0-based level of each factor per run.")
    values: list[list[float]] = Field(description="Factor values per run.")
    responses: list[list[float]] = Field(description="Responses per run.")
    sn_db: list[float] = Field(description="S/N per run, dB.")
    tables: list[LevelTableOut] = Field(description="Response tables.")
    anova: list[TaguchiAnovaOut] = Field(description="ANOVA.")
    optimum_levels: dict[str, int] = Field(description="0-based best level per factor.")
    predicted_mean: float = Field(description="Additive prediction at the optimum.")
    predicted_sn_db: float = Field(description="Additive S/N prediction, dB.")
    best_run: int = Field(description="0-based run with the best S/N.")
    confirmation: float | None = Field(
        description="Model response at the predicted optimum "
        "(model evaluation only), response units."
    )
    notes: list[str] = Field(description="Notes.")


# -- optimisation -------------------------------------------------------------------


class ObjectiveIn(_In):
    """Objective of the optimisation."""

    model_config = _STRICT
    kind: Literal["at_frequency", "band_peak", "weighted_rms", "vdv", "a8"] = Field(
        "at_frequency",
        description="|Z_dof/Z_ref| at frequency_hz; its peak over band_hz; "
        "or, on `road`, the ISO 2631-1 weighted r.m.s. acceleration (m/s^2), its VDV "
        "(m/s^1.75) or A(8) (m/s^2) over daily_duration_h.",
    )
    frequency_hz: Num = Field(4.0, gt=0, le=10_000, description="Target frequency, Hz.")
    band_hz: tuple[Hz, Hz] = Field((0.5, 20.0), description="Band (low, high), Hz.")
    dof: DofName = Field("head", description="Degree of freedom.")
    reference: Literal["road", "floor"] = Field("road", description="Reference motion.")
    grid_points: Int = Field(200, ge=10, le=2000, description="Grid of the band-peak epigraph.")
    road: RoadIn = Field(
        default_factory=lambda: RoadIn(), description="Road of the comfort objectives."
    )
    weighting: WeightingName = Field("Wk", description="Weighting of the comfort objectives.")
    daily_duration_h: Num = Field(8.0, gt=0, le=24, description="Daily exposure, h.")


class ConstraintsIn(_In):
    """Design constraint settings (defaults documented in optim.problem.constraints)."""

    model_config = _STRICT
    mode: Literal["full", "model-validity"] = Field(
        "full",
        description="`full`: every design constraint; `model-validity`: only walls "
        "apart and a stable isolator (like the study's RSM and Taguchi).",
    )
    min_wall_thickness: Num = Field(0.8e-3, gt=0, description="Smallest wall t, m.")
    min_feature_size: Num = Field(0.8e-3, gt=0, description="Smallest d and L, m.")
    max_thickness_ratio: Num = Field(0.5, gt=0, description="Largest t/l, dimensionless.")
    max_slenderness: Num = Field(20.0, gt=0, description="Largest l/t, dimensionless.")
    min_wall_gap: Num = Field(0.05, ge=0, description="Smallest d/l + 2 sin(phi).")
    min_load_margin: Num = Field(
        0.1, ge=0, lt=1, description="Smallest 1 - W/F_max, dimensionless."
    )
    stroke: Num = Field(0.03, gt=0, description="Largest suspension static deflection, m.")
    max_cushion_compression: Num = Field(
        0.25, gt=0, description="Largest cushion static compression / height."
    )


class OptimiseRequest(_In):
    """Optimise the cushion and suspension geometry."""

    model_config = _STRICT
    method: Literal["nlp", "ga", "rsm-qp", "taguchi"] = Field(
        "nlp", description="CasADi/IPOPT NLP, pymoo GA, RSM quadratic by QP, or Taguchi."
    )
    preset: Literal["literature", "study-calibrated"] = Field(
        "study-calibrated", description="Preset supplying the non-design parameters."
    )
    objective: ObjectiveIn = Field(default_factory=ObjectiveIn, description="Objective.")
    free: list[DesignVariable] | None = Field(
        None, description="Variables to optimise (default all seven)."
    )
    bounds: dict[DesignVariable, tuple[Num, Num]] = Field(
        default_factory=dict,
        description="(low, high) per free variable, SI (theta in "
        "degrees); defaults documented in optim.problem.constraints.DEFAULT_BOUNDS.",
    )
    fixed: DesignIn | None = Field(
        None, description="Values of the variables not free (default the study's Taguchi run 1)."
    )
    constraints: ConstraintsIn = Field(
        default_factory=ConstraintsIn, description="Constraint settings."
    )
    supported_mass: Num | None = Field(
        None,
        gt=0,
        description="Mass carried by the six isolators, kg (default the preset's 120 kg).",
    )
    seed: Seed = Field(0, description="Seed of the multistart sample or the GA.")
    starts: Int = Field(
        DEFAULT_STARTS,
        ge=0,
        le=64,
        description="NLP Latin-hypercube starts after the screened ones.",
    )
    basins: Int = Field(
        DEFAULT_BASINS,
        ge=0,
        le=64,
        description="NLP starts from distinct basins of the screening sample.",
    )
    screening: Int = Field(
        DEFAULT_SCREENING,
        ge=0,
        le=65_536,
        description="Designs screened by the NLP's global phase (a seeded "
        "Sobol sample, rounded up to a power of two; 0: none).",
    )
    pop_size: Int = Field(40, ge=4, le=400, description="GA population.")
    generations: Int = Field(60, ge=1, le=1000, description="GA generations.")
    time_limit_s: Num = Field(
        60.0,
        gt=0,
        le=86_400,
        description="Solver wall-time limit, s (at most the service limit, default 120 s).",
    )


class ConstraintOut(_Out):
    """A constraint at the solution."""

    name: str = Field(description="Constraint name; `bound:<variable>` for bounds.")
    value: float | None = Field(
        description="Constrained quantity, its own units (m, m/m, "
        "dimensionless margins; null if infinite)."
    )
    bound: float = Field(description="Bound, the constrained quantity's units.")
    sense: Literal["<=", ">="] = Field(description="value sense bound.")
    satisfied: bool = Field(description="Holds.")
    active: bool = Field(description="At its bound.")
    multiplier: float | None = Field(
        description="Lagrange multiplier (NLP), objective units per constraint unit."
    )


class StartOut(_Out):
    """One NLP start."""

    origin: Literal["initial", "screening", "hypercube"] = Field(
        description="Where the start came from: a given design, the global phase's "
        "screening sample, or the seeded Latin hypercube."
    )
    objective: float | None = Field(
        None, description="Objective at its solution, the objective's units."
    )
    status: str = Field(description="IPOPT's status mapped to a result status.")
    violation: float | None = Field(
        None, description="Largest normalised constraint violation, dimensionless."
    )
    iterations: int = Field(description="IPOPT iterations.")
    evaluations: int = Field(description="Model evaluations.")
    wall_time: float = Field(description="Wall time, s.")


class ScreeningOut(_Out):
    """The NLP's global phase: a seeded Sobol sample screened in one batch."""

    size: int = Field(description="Designs screened (a power of two; 0: none).")
    feasible: int = Field(description="Screened designs satisfying every constraint.")
    selected: int = Field(description="Distinct screened designs started from.")
    best: float | None = Field(
        None,
        description="Screened objective of the first start "
        "(band peak on the grid), the objective's units.",
    )
    separation: float = Field(
        description="Smallest r.m.s. distance between screened starts, scaled variables."
    )
    wall_time: float = Field(description="Wall time of the screening, s.")


class OptimumOut(_Out):
    """A distinct local optimum of the NLP's starts."""

    objective: float = Field(description="Objective, the objective's units.")
    count: int = Field(description="Starts that ended there.")


class SpreadOut(_Out):
    """Objective over the feasible starts."""

    best: float | None = Field(None, description="Best, the objective's units.")
    median: float | None = Field(None, description="Median, the objective's units.")
    worst: float | None = Field(None, description="Worst, the objective's units.")


class OptimiseStats(_Out):
    """Diagnostics of an optimisation; which fields appear depends on the method, and a
    method may add others (additional properties)."""

    model_config = ConfigDict(allow_inf_nan=False, extra="allow")
    screening: ScreeningOut | None = Field(None, description="NLP: the global phase.")
    starts: list[StartOut] | None = Field(None, description="NLP: each start.")
    starts_planned: dict[str, int] | None = Field(
        None, description="NLP: starts planned by origin (initial, screening, hypercube)."
    )
    feasible_starts: int | None = Field(None, description="NLP: starts ending feasible.")
    distinct_optima: list[OptimumOut] | None = Field(
        None,
        description="NLP: the distinct local optima (equal to 1e-6 relative are one), best first.",
    )
    lock_wait: float | None = Field(
        None,
        description="NLP: time waiting for the cached solver, counted against the time limit, s.",
    )
    stopped_by: str | None = Field(
        None, description="NLP/GA: what ended the run (starts, generations, time_limit, cancelled)."
    )
    spread: SpreadOut | None = Field(None, description="NLP: objective spread.")
    evaluations_to_best: int | None = Field(
        None, description="NLP: model evaluations until the best start finished."
    )
    violated: list[str] | None = Field(
        None, description="Constraints violated when nothing feasible was found."
    )
    history: list[Any] | None = Field(
        None, description="GA: best objective per generation, the objective's units."
    )
    pop_size: int | None = Field(None, description="GA: population.")
    generations: int | None = Field(None, description="GA: generations asked for.")
    generations_run: int | None = Field(None, description="GA: generations run.")
    seed: int | None = Field(None, description="GA: seed.")
    path: str | None = Field(
        None,
        description="RSM-QP: how the quadratic's optimum was found (convex QP, nonconvex case).",
    )
    reason: str | None = Field(None, description="RSM-QP: why that path.")
    duality_gap: float | None = Field(None, description="RSM-QP: duality gap, response units.")
    ccd_runs: int | None = Field(None, description="RSM-QP: runs of the CCD.")
    r2: float | None = Field(None, description="RSM-QP: R^2 of the fit, dimensionless.")
    array: str | None = Field(None, description="Taguchi: orthogonal array.")
    best_run: int | None = Field(None, description="Taguchi: 0-based best run.")
    best_run_value: float | None = Field(
        None, description="Taguchi: its response, the objective's units."
    )
    predicted_mean: float | None = Field(
        None,
        description="Taguchi: additive prediction at the optimum levels, the objective's units.",
    )
    confirmation: float | None = Field(
        None, description="Taguchi: model response at the predicted optimum, the objective's units."
    )
    effects: dict[str, float | None] | None = Field(
        None,
        description="Taguchi: mean(level 2) - mean(level 1) per variable, the objective's units.",
    )
    ranks: dict[str, int] | None = Field(None, description="Taguchi: rank per variable.")
    used: str | None = Field(None, description="Taguchi: best run or predicted optimum.")


class OptimiseResponse(_Out):
    """Result of an optimisation (200 also when infeasible or failed)."""

    method: Literal["nlp", "ga", "rsm-qp", "taguchi", "robust-nlp"] = Field(
        description="Method used (robust-nlp: the robust design NLP of /v1/robust)."
    )
    status: SolveStatus = Field(
        description="optimal, acceptable, infeasible, "
        "max_iterations, time_limit, failed or cancelled."
    )
    success: bool = Field(description="A feasible optimum was found.")
    design: DesignIn | None = Field(
        description="Design variables, SI (theta deg); can be "
        "posted back unchanged as `design` or `fixed`."
    )
    objective: float | None = Field(
        description="Objective on the model: |Z_dof/Z_ref| "
        "(dimensionless) for at_frequency and band_peak, m/s^2 "
        "for weighted_rms and a8, m/s^1.75 for vdv."
    )
    objective_name: str = Field(description="What the objective is.")
    constraints: list[ConstraintOut] = Field(description="Constraint table.")
    violated: list[str] = Field(description="Names of violated constraints.")
    message: str = Field(description="Solver message or reason.")
    iterations: int = Field(description="Iterations / generations.")
    evaluations: int = Field(description="Model evaluations.")
    wall_time: float = Field(description="Wall time, s.")
    stats: OptimiseStats = Field(
        description="Method-specific diagnostics: NLP multistart, "
        "GA population, RSM fit, Taguchi experiment."
    )


# -- comfort and simulation ----------------------------------------------------------

RoadClass = Literal["A", "B", "C", "D", "E", "F", "G", "H"]
WeightingName = Weighting


class RoadIn(_In):
    """An ISO 8608 road at a speed."""

    model_config = _STRICT
    road_class: RoadClass = Field("C", description="ISO 8608 class A (best) to H.")
    speed: Num = Field(20.0, ge=0.1, le=100, description="Vehicle speed, m/s.")


class ComfortOut(_Out):
    """ISO 2631-1 quantities of one weighted acceleration (by default the head's)."""

    weighting: str = Field(description="Frequency weighting.")
    aw: float = Field(description="Weighted r.m.s. acceleration, m/s^2.")
    vdv: float | None = Field(
        description="Vibration dose value of the record, "
        "(int a_w^4 dt)^(1/4), m/s^1.75 (null without a signal)."
    )
    mtvv: float | None = Field(
        description="Maximum transient vibration value: maximum of "
        "the 1 s running r.m.s., which counts the signal as zero "
        "before the record (ISO 2631-1 6.3.1), m/s^2."
    )
    crest_factor: float | None = Field(
        description="Crest factor (peak / r.m.s. of the weighted signal), dimensionless."
    )
    a8: float = Field(description="Daily exposure A(8), m/s^2.")
    vdv_daily: float | None = Field(
        description="VDV of the record scaled to the daily "
        "duration, m/s^1.75 (null without a signal)."
    )
    evdv_daily: float = Field(
        description="ISO 2631-1 estimated VDV, eVDV = 1.4 a_w "
        "T^(1/4), over the daily duration, m/s^1.75."
    )
    vdv_gaussian_daily: float | None = Field(
        None,
        description="Gaussian VDV (3 T)^(1/4) a_w over the daily duration, m/s^1.75 "
        "(exact for a Gaussian response; frequency-domain estimates only).",
    )
    hours_to_action: float | None = Field(
        description="Hours to the EU action value (A(8) 0.5 m/s^2); null if never."
    )
    hours_to_limit: float | None = Field(
        description="Hours to the EU limit value (A(8) 1.15 m/s^2); null if never."
    )
    comfort: list[str] = Field(description="ISO 2631-1 Annex C reactions (bands overlap).")
    additional_methods: bool | None = Field(
        description="Crest factor or ratios call for the additional methods."
    )
    seat: float | None = Field(description="SEAT, seat (m1) over floor (m6), dimensionless.")
    offset: str | None = Field(
        None,
        description="What was removed from the signal before weighting: detrend "
        "(least-squares line), mean, keep (nothing), none (already weighted); null "
        "without a signal.",
    )


class GuidanceZoneOut(_Out):
    """One form of the ISO 2631-1 Annex B health guidance caution zone."""

    form: Literal["B.1", "B.2"] = Field(
        description="B.1: a_w T^(1/2) constant; B.2: a_w T^(1/4) constant."
    )
    quantity: str = Field(description="A(8) (m/s^2) for B.1, eVDV (m/s^1.75) for B.2.")
    value: float = Field(description="The quantity for this exposure, its units.")
    lower: float = Field(
        description="Lower boundary of the zone (B.1 0.43 m/s^2, B.2 8.5 m/s^1.75)."
    )
    upper: float = Field(description="Upper boundary (B.1 0.87 m/s^2, B.2 17 m/s^1.75).")
    zone: Literal["below", "caution", "above"] = Field(
        description="below the zone; caution (potential health risks); above (health risks likely)."
    )


class ComfortResponse(ComfortOut):
    """ISO 2631-1 evaluation of uploaded signals.

    With `x`, `y`, `z` the top-level metrics are those of the dominant axis (largest
    k a_w), and `axes` holds every axis.
    """

    axes: dict[Literal["x", "y", "z"], ComfortOut] | None = Field(
        None, description="Metrics of each uploaded axis, with its weighting (x/y/z input)."
    )
    k_factors: dict[str, float] | None = Field(
        None,
        description="Multiplying factors k of the purpose, dimensionless (ISO 2631-1 "
        "7.2.3, 8.2.2).",
    )
    vibration_total_value: float | None = Field(
        None, description="a_v = (sum k_i^2 a_wi^2)^(1/2), m/s^2 (ISO 2631-1 6.5)."
    )
    dominant_axis: Literal["x", "y", "z"] | None = Field(
        None, description="Axis with the largest k a_w (x/y/z input)."
    )
    health_guidance: list[GuidanceZoneOut] | None = Field(
        None,
        description="ISO 2631-1 Annex B caution zones for the daily duration, both "
        "forms, on k a_w of the dominant axis (k = 1 for a single `signal`); health purpose "
        "only.",
    )


class ComfortRequest(_In):
    """Evaluate uploaded accelerations: one `signal`, or `x`, `y` and/or `z`.

    Before weighting, an offset or drift is removed from each signal as `offset` says
    (default: a least-squares straight line, which removes an accelerometer's gravity
    reading and a linear drift). The weighting is applied exactly in the frequency domain
    with the record taken as zero outside it; after the offset removal the remaining start
    transient is the weighting's response to the signal's own first values (decays with
    the 0.4 Hz band limit, about 0.4 s).
    """

    model_config = _STRICT
    signal: list[Accel] | None = Field(
        None,
        min_length=2,
        max_length=2_000_000,
        description="Acceleration samples, m/s^2, weighted with `weighting`.",
    )
    x: list[Accel] | None = Field(
        None, min_length=2, max_length=2_000_000, description="Fore-and-aft acceleration, m/s^2."
    )
    y: list[Accel] | None = Field(
        None, min_length=2, max_length=2_000_000, description="Lateral acceleration, m/s^2."
    )
    z: list[Accel] | None = Field(
        None, min_length=2, max_length=2_000_000, description="Vertical acceleration, m/s^2."
    )
    purpose: Purpose = Field(
        "health",
        description="With x/y/z: weightings and k factors (ISO 2631-1 Table 1, "
        "7.2.3, 8.2.2): health (Wd, Wd, Wk; k 1.4, 1.4, 1), comfort (seat surface, k 1), "
        "comfort-back (Wc, Wd, Wd; k 0.8, 0.5, 0.4), comfort-feet (Wk; k 0.25, 0.25, 0.4).",
    )
    sample_rate: Num = Field(gt=0, le=1e6, description="Sample rate, Hz (at least 200).")
    weighting: WeightingName = Field("Wk", description="ISO 2631-1 weighting of `signal`.")
    weighted: bool = Field(False, description="`signal` is already weighted (no offset removal).")
    offset: OffsetMode = Field(
        "detrend",
        description="Offset handling before weighting: detrend (remove the "
        "least-squares line: offset and linear drift), mean (remove the mean), keep.",
    )
    daily_duration_h: Num = Field(8.0, gt=0, le=24, description="Daily exposure, h.")
    base_signal: list[Accel] | None = Field(
        None,
        max_length=2_000_000,
        description="Seat-base acceleration for SEAT, m/s^2 (with `signal`).",
    )


class SimulateRequest(_In):
    """Simulate the head acceleration on a road or over a bump."""

    model_config = _STRICT
    preset: Literal["literature", "study-calibrated"] = Field(
        "study-calibrated", description="Preset."
    )
    design: DesignIn | None = Field(None, description="Design (default the preset's).")
    input: Literal["road", "bump"] = Field("road", description="Random road or half-sine bump.")
    road: RoadIn = Field(default_factory=RoadIn, description="Road class and speed.")
    bump_height: Num = Field(0.05, gt=0, le=0.5, description="Bump height, m.")
    bump_length: Num = Field(0.5, ge=0.01, le=20, description="Bump length, m.")
    duration: Num = Field(30.0, gt=0, le=600, description="Simulated time, s.")
    sample_rate: Num = Field(400.0, ge=200, le=5000, description="Sample rate, Hz.")
    method: Literal["harmonics", "filtered-noise"] = Field(
        "harmonics", description="Road generator."
    )
    seed: Seed = Field(0, description="Road seed.")
    weighting: WeightingName = Field("Wk", description="Weighting of the metrics.")
    daily_duration_h: Num = Field(8.0, gt=0, le=24, description="Daily exposure, h.")
    decimate: Int = Field(10, ge=1, le=1000, description="Return every n-th sample.")


class SimulateResponse(_Out):
    """Head acceleration series and its metrics."""

    time: list[float] = Field(description="Time, s (decimated).")
    road: list[float] = Field(description="Road displacement, m (decimated).")
    head_acceleration: list[float] = Field(description="Head acceleration, m/s^2 (decimated).")
    metrics: ComfortOut = Field(description="ISO 2631-1 metrics of the full-rate signal.")
    psd_metrics: ComfortOut | None = Field(
        description="Frequency-domain estimate on the same road (road input only)."
    )


# -- the study -----------------------------------------------------------------------


class StudyRequest(_In):
    """Run the end-to-end study on built-in defaults (``seatopt study``)."""

    model_config = _STRICT
    starts: Int = Field(
        DEFAULT_STARTS,
        ge=0,
        le=64,
        description="NLP Latin-hypercube starts of each NLP run (after its screened starts).",
    )
    seed: Seed = Field(0, description="Seed of the NLP multistart samples and the GAs.")


class MethodOut(_Out):
    """One row of the study's methods comparison, evaluated on the model."""

    method: str = Field(description="Method and settings.")
    design: DesignIn = Field(description="Design variables, SI (theta deg).")
    at_4hz: float = Field(description="|Z5/Z0| at 4 Hz, dimensionless.")
    band_peak: float = Field(description="Largest |Z5/Z0| over 0.5-20 Hz, dimensionless.")
    band_peak_hz: float = Field(description="Frequency of the band peak, Hz.")
    evaluations: int = Field(description="Model evaluations.")
    wall_time: float = Field(description="Wall time, s.")
    feasible: bool = Field(description="Every design constraint holds.")
    violated: list[str] = Field(description="Design constraints violated.")
    status: str = Field(description="Solver status, or `-` for a design that is not solved.")
    aw: float = Field(
        description="ISO 2631-1 weighted r.m.s. head acceleration (Wk) on a "
        "class C road at 20 m/s, m/s^2."
    )
    a8: float = Field(description="Daily exposure A(8) for 8 h, m/s^2.")


class StudyResponse(_Out):
    """The study's tables."""

    methods: list[MethodOut] = Field(description="Methods comparison.")
    report: str = Field(description="The plain-text report `seatopt study` prints.")


# -- jobs ----------------------------------------------------------------------------

JobStatus = Literal["queued", "running", "succeeded", "failed", "cancelled", "interrupted"]
JobKind = Literal["optimise", "study", "doe", "simulate", "robust", "pareto", "sweep"]
ProgressUnit = Literal["starts", "generations", "runs", "steps", "chunks"]


class _JobIn(_In):
    model_config = _STRICT


class OptimiseJobIn(_JobIn):
    """A POST /v1/optimise body as a job."""

    kind: Literal["optimise"] = Field(description="Operation.")
    request: OptimiseRequest = Field(
        default_factory=OptimiseRequest, description="The body of POST /v1/optimise."
    )


class StudyJobIn(_JobIn):
    """The study as a job."""

    kind: Literal["study"] = Field(description="Operation.")
    request: StudyRequest = Field(default_factory=StudyRequest, description="Study settings.")


class DoeJobIn(_JobIn):
    """A POST /v1/doe body as a job."""

    kind: Literal["doe"] = Field(description="Operation.")
    request: DoeRequest = Field(description="The body of POST /v1/doe.")


class SimulateJobIn(_JobIn):
    """A POST /v1/simulate body as a job."""

    kind: Literal["simulate"] = Field(description="Operation.")
    request: SimulateRequest = Field(
        default_factory=SimulateRequest, description="The body of POST /v1/simulate."
    )


class ProgressOut(_Out):
    """How far a job is."""

    done: int = Field(description="Units finished.")
    total: int = Field(
        description="Units in all (an upper bound: an NLP may stop early at its time limit)."
    )
    unit: ProgressUnit = Field(
        description="starts (NLP), generations (GA), runs (DOE) or steps (study, other methods)."
    )


class JobSummary(_Out):
    """A job without its request and result."""

    id: str = Field(description="Job id.")
    kind: JobKind = Field(description="Operation.")
    status: JobStatus = Field(
        description="queued, running, succeeded, failed, cancelled or "
        "interrupted (the server stopped during its last attempt)."
    )
    progress: ProgressOut = Field(description="Progress.")
    attempts: int = Field(description="Times the job was started.")
    message: str = Field(
        description="Why the job is in its state (re-queued, interrupted, "
        "how it was cancelled); empty otherwise."
    )
    created_at: str = Field(description="Submission time, ISO 8601 UTC.")
    started_at: str | None = Field(description="Start of the last attempt, ISO 8601 UTC.")
    finished_at: str | None = Field(description="End time, ISO 8601 UTC.")


class JobPage(_Out):
    """A page of jobs, newest first."""

    items: list[JobSummary] = Field(description="Jobs on this page.")
    next_cursor: str | None = Field(
        description="Pass as `cursor` for the next page; null on the last page."
    )


# -- service metadata ----------------------------------------------------------------


class VersionOut(_Out):
    """Versions of the service and its solvers."""

    seatopt: str = Field(description="seatopt version.")
    api: str = Field(description="API major version (path prefix).")
    python: str = Field(description="Python version.")
    numpy: str = Field(description="numpy version.")
    casadi: str = Field(description="CasADi version.")


class PresetOut(_Out):
    """A parameter preset."""

    name: Literal["literature", "study-calibrated"] = Field(description="Preset name.")
    parameters: dict[str, float | str] = Field(description="The 7-DOF parameters, SI.")
    design: DesignIn = Field(description="Its baseline design.")
    supported_mass: float = Field(description="Mass carried by the isolators, kg.")


for _model in (
    EvaluateRequest,
    EvaluateResponse,
    ObjectiveIn,
    OptimiseRequest,
    OptimiseStats,
    OptimiseResponse,
    Problem,
):
    _model.model_rebuild()


class DesignVariableOut(_Out):
    """A design variable of the design space."""

    name: DesignVariable = Field(description="Variable name (a `design` field).")
    symbol: str = Field(description="Symbol in the study.")
    units: str = Field(description="Units (SI; degrees for theta).")
    description: str = Field(description="What it is.")
    default_bounds: tuple[float, float] = Field(
        description="Default optimisation bounds (low, high), its units."
    )
    baseline: float = Field(description="Value in the study's Taguchi run 1, its units.")


class ConstraintDefOut(_Out):
    """A design constraint with its default bound."""

    name: str = Field(description="Constraint name, as in optimise results.")
    sense: Literal["<=", ">="] = Field(description="value sense bound.")
    bound: float = Field(description="Default bound (ConstraintsIn), its own units.")


class DesignSpaceOut(_Out):
    """The design space: variables, default bounds and constraints."""

    variables: list[DesignVariableOut] = Field(description="The seven design variables.")
    constraints: list[ConstraintDefOut] = Field(
        description="Design constraints at their default settings (study-calibrated preset)."
    )


# -- figures -------------------------------------------------------------------------

FigureFormat = Literal["png", "svg"]


class TransmissibilityFigureRequest(_In):
    """A transmissibility figure of a preset, a design on it, or explicit parameters."""

    model_config = _STRICT
    preset: Literal["literature", "study-calibrated"] = Field(
        "study-calibrated", description="Preset supplying every parameter the design does not set."
    )
    design: DesignIn | None = Field(None, description="Design variables.")
    parameters: ParametersIn | None = Field(
        None, description="Explicit 7-DOF parameters (exclusive with `design`)."
    )
    dofs: list[DofName] = Field(
        default_factory=lambda: list(_HEAD), min_length=1, max_length=7, description="DOFs drawn."
    )
    reference: Literal["road", "floor"] = Field(
        "road", description="Z_i/Z0 (road) or Z_i/Z6 (vehicle floor)."
    )
    band_hz: tuple[Hz, Hz] = Field((0.1, 30.0), description="Frequency axis (low, high), Hz.")
    format: FigureFormat = Field("png", description="PNG or SVG.")


class RideFigureRequest(SimulateRequest):
    """The comfort time history of a simulation (the body of /v1/simulate and a format)."""

    format: FigureFormat = Field("png", description="PNG or SVG.")

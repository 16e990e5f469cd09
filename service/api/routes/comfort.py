"""Ride comfort: ISO 2631-1 evaluation of signals and time-domain simulation."""

from __future__ import annotations

from fastapi import APIRouter, Request

from optim.comfort.signals import ACCELERATION_UNITS
from service.api.csvbody import CsvBody, CsvParam, csv_route, param_from_model
from service.api.deps import SettingsDep
from service.api.problems import documented
from service.operations import comfort as ops
from service.schemas.comfort import (
    ComfortRequest,
    ComfortResponse,
    SimulateRequest,
    SimulateResponse,
)

__all__ = ["router", "COMFORT_CSV"]

router = APIRouter(tags=["comfort"], responses=documented(400, 413, 422, 429, 500))


#: /v1/comfort's text/csv body: an accelerometer record.
COMFORT_CSV = CsvBody(
    description="An accelerometer record: a header row, then one row per sample. Columns: "
    "optionally `t` or `time` (s, or `time [ms]`; uniformly spaced within `time_tolerance`), "
    "else the `sample_rate` parameter; accelerations `x`, `y`, `z` (any of them, evaluated "
    "with the axis weightings and k factors of `purpose`), or `signal` (weighted with "
    "`weighting`) and optionally `base_signal` (SEAT). Units in the header, `z [m/s^2]` or "
    "`z [g]` (g = 9.80665 m/s^2; accepted spellings: " + ", ".join(ACCELERATION_UNITS) + "), "
    "or the `units` parameter for columns without one. Comma, semicolon or tab separated; "
    "`#` lines are skipped. A bad cell is a 422 naming the column and line.",
    params=(
        param_from_model(ComfortRequest, "sample_rate", "Required without a time column."),
        CsvParam(
            "units",
            {"type": "string", "enum": list(ACCELERATION_UNITS)},
            "Unit of the acceleration columns whose header gives none (m/s^2 or g).",
        ),
        CsvParam(
            "time_tolerance",
            {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1},
            "Largest relative deviation of a time step from the median step, dimensionless. "
            "Default 0.01.",
        ),
        param_from_model(ComfortRequest, "weighting"),
        param_from_model(ComfortRequest, "weighted"),
        param_from_model(ComfortRequest, "offset"),
        param_from_model(ComfortRequest, "purpose"),
        param_from_model(ComfortRequest, "daily_duration_h"),
    ),
    translate=ops.comfort_csv_fields,
    example="t [s],z [m/s^2]\n0.000,9.812\n0.002,9.797\n0.004,9.803\n",
)


def comfort(req: ComfortRequest, request: Request, cfg: SettingsDep) -> ComfortResponse:
    """ISO 2631-1 evaluation of an uploaded acceleration signal (and SEAT with a base).

    The body is JSON, or an accelerometer record as `text/csv` (its format under the
    request body's text/csv schema; the JSON body's other fields as query parameters).
    At most SEATOPT_MAX_SIGNAL_SAMPLES samples and SEATOPT_MAX_BODY_BYTES bytes (a
    1,000,000-sample three-axis record is about 30 MiB as CSV with a time column, about
    45 MiB as JSON: over the default 16 MiB, so such records need a raised limit); a
    heavy request (429 beyond SEATOPT_MAX_HEAVY_REQUESTS at once).
    """
    ops.check_comfort(req, cfg)
    return ops.comfort(req)


# Declared with add_api_route: a decorator cannot give the route its CSV-reading class.
router.add_api_route(
    "/v1/comfort",
    comfort,
    methods=["POST"],
    response_model=ComfortResponse,
    name="comfort",
    openapi_extra=COMFORT_CSV.openapi(),
    route_class_override=csv_route(COMFORT_CSV),
)


@router.post("/v1/simulate", response_model=SimulateResponse, name="simulate")
def simulate(req: SimulateRequest, request: Request, cfg: SettingsDep) -> SimulateResponse:
    """Head acceleration on a generated ISO 8608 road or over a half-sine bump.

    duration x sample_rate at most SEATOPT_MAX_SIMULATE_SAMPLES, returned samples at
    most SEATOPT_MAX_RESPONSE_SAMPLES; a heavy request (429 beyond
    SEATOPT_MAX_HEAVY_REQUESTS at once).
    """
    ops.check_simulate(req, cfg)
    return ops.simulate(req)

"""Design of experiments: designs, response surfaces, Taguchi analysis."""

from __future__ import annotations

from fastapi import APIRouter

from service.api.csvbody import CsvBody, CsvParam, csv_route, param_from_model
from service.api.deps import SettingsDep
from service.api.problems import documented
from service.operations import doe as ops
from service.schemas.doe import (
    AnovaRequest,
    AnovaResponse,
    DoeRequest,
    DoeResponse,
    TaguchiRequest,
    TaguchiResponse,
)

__all__ = ["router", "ANOVA_CSV", "TAGUCHI_CSV"]

router = APIRouter(tags=["doe"], responses=documented(400, 413, 422, 500))


@router.post("/v1/doe", response_model=DoeResponse, name="doe")
def doe(req: DoeRequest, cfg: SettingsDep) -> DoeResponse:
    """Build a design (CCD, factorial, Box-Behnken, LHS), optionally evaluated on the model."""
    return ops.doe(req, built=ops.prepare_doe(req, cfg).product)


_RUNS = (
    "Measured runs: a header row, then one row per run. Factor columns in actual units "
    "(a unit in the header, `beam_length [m]`, is kept as the factor's label); "
)
_TAIL = (
    " Comma, semicolon or tab separated; `#` lines skipped; a bad cell is a 422 naming "
    "the column and line."
)

#: /v1/anova's text/csv body: runs and one measured response.
ANOVA_CSV = CsvBody(
    description=_RUNS
    + "one response column: `response`, else the column `y`, else the last column. Unless "
    "`coded`, each factor is coded with its column's smallest and largest values as -1 and "
    "+1 (send JSON `factors` for other bounds, e.g. a CCD's factorial points)." + _TAIL,
    params=(
        CsvParam("response", {"type": "string"}, "Name of the response column."),
        param_from_model(AnovaRequest, "order"),
        param_from_model(AnovaRequest, "coded"),
    ),
    translate=ops.anova_csv_fields,
    example="A,B,y\n-1,-1,3.1\n1,-1,4.2\n-1,1,3.9\n1,1,5.3\n0,0,4.1\n",
)

#: /v1/taguchi's text/csv body: an orthogonal-array experiment and its replicates.
TAGUCHI_CSV = CsvBody(
    description=_RUNS
    + "the runs in the array's order, each factor's distinct values its levels (its array "
    "column found from them); replicate columns `y`, `y1`, `y2`, ... (or `responses`)." + _TAIL,
    params=(
        CsvParam(
            "responses",
            {"type": "array", "items": {"type": "string"}},
            "Names of the response (replicate) columns, comma-separated.",
        ),
        param_from_model(TaguchiRequest, "array"),
        param_from_model(TaguchiRequest, "kind"),
        CsvParam(
            "pool",
            {"type": "array", "items": {"type": "string"}},
            "Factors pooled into the error, comma-separated; `auto` (default) or `none`.",
        ),
    ),
    translate=ops.taguchi_csv_fields,
    example="beam_length [m],wall_thickness [m],y1,y2\n0.004,0.002,1.92,1.95\n"
    "0.004,0.003,1.71,1.69\n0.0117,0.002,1.40,1.44\n0.0117,0.003,1.22,1.20\n",
)


def anova(req: AnovaRequest) -> AnovaResponse:
    """Response-surface fit with ANOVA, fit statistics, diagnostics and canonical analysis;
    statistics that are undefined for the data are null, with a note.

    The body is JSON, or measured runs as `text/csv` (format under the request body's
    text/csv schema)."""
    return ops.anova(req)


def taguchi(req: TaguchiRequest) -> TaguchiResponse:
    """Analyse an orthogonal-array experiment: measured responses or the model's.

    The body is JSON, or the measured runs as `text/csv` (format under the request body's
    text/csv schema)."""
    return ops.taguchi(req)


# Declared with add_api_route: a decorator cannot give a route its CSV-reading class.
for _path, _endpoint, _model, _csv in (
    ("/v1/anova", anova, AnovaResponse, ANOVA_CSV),
    ("/v1/taguchi", taguchi, TaguchiResponse, TAGUCHI_CSV),
):
    router.add_api_route(
        _path,
        _endpoint,
        methods=["POST"],
        response_model=_model,
        name=_endpoint.__name__,
        openapi_extra=_csv.openapi(),
        route_class_override=csv_route(_csv),
    )

"""Design of experiments: designs, response surfaces, Taguchi analysis."""

from __future__ import annotations

from fastapi import APIRouter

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

__all__ = ["router"]

router = APIRouter(tags=["doe"], responses=documented(400, 413, 422, 500))


@router.post("/v1/doe", response_model=DoeResponse, name="doe")
def doe(req: DoeRequest, cfg: SettingsDep) -> DoeResponse:
    """Build a design (CCD, factorial, Box-Behnken, LHS), optionally evaluated on the model."""
    return ops.doe(req, built=ops.prepare_doe(req, cfg).product)


@router.post("/v1/anova", response_model=AnovaResponse, name="anova")
def anova(req: AnovaRequest) -> AnovaResponse:
    """Response-surface fit with ANOVA, fit statistics, diagnostics and canonical analysis;
    statistics that are undefined for the data are null, with a note."""
    return ops.anova(req)


@router.post("/v1/taguchi", response_model=TaguchiResponse, name="taguchi")
def taguchi(req: TaguchiRequest) -> TaguchiResponse:
    """Analyse an orthogonal-array experiment: measured responses or the model's."""
    return ops.taguchi(req)

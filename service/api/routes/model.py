"""The model: frequency response of a design or parameter set."""

from __future__ import annotations

from fastapi import APIRouter

from service.api.deps import SettingsDep
from service.api.problems import documented
from service.operations import model as ops
from service.schemas.model import EvaluateRequest, EvaluateResponse

__all__ = ["router"]

router = APIRouter(tags=["model"], responses=documented(400, 413, 422, 500))


@router.post("/v1/evaluate", response_model=EvaluateResponse, name="evaluate")
def evaluate(req: EvaluateRequest, cfg: SettingsDep) -> EvaluateResponse:
    """Transmissibility, peaks, modes and matrices of a design or parameter set."""
    return ops.evaluate(req, cfg)

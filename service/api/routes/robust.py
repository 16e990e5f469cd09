"""Robust design over a population of occupants and a mix of roads (synchronous;
POST /v1/jobs with kind `robust` or `pareto` for long runs)."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse

from service.api.deps import SettingsDep, run_in_worker
from service.api.problems import documented
from service.operations import robust as ops
from service.schemas.robust import ParetoRequest, ParetoResponse, RobustRequest, RobustResponse

__all__ = ["router"]

router = APIRouter(tags=["robust"], responses=documented(400, 413, 422, 429, 500))


@router.post("/v1/robust", response_model=RobustResponse, name="robust")
async def robust(req: RobustRequest, request: Request, cfg: SettingsDep) -> JSONResponse:
    """Nominal and robust optima for a population of occupants on a road mix, each
    evaluated for every occupant and scenario.

    Computed in a worker process (cancelled if the client disconnects); budget at most
    SEATOPT_MAX_ROBUST_SECONDS; a heavy request (429 beyond SEATOPT_MAX_HEAVY_REQUESTS).
    """
    ops.check_robust(req, cfg)
    return await run_in_worker(request, "robust", req.model_dump(mode="json"))


@router.post("/v1/pareto", response_model=ParetoResponse, name="pareto")
async def pareto(req: ParetoRequest, request: Request, cfg: SettingsDep) -> JSONResponse:
    """The comfort-travel Pareto front by the epsilon-constraint NLP and by NSGA-II, with
    hypervolumes and the dominance check.

    Computed in a worker process (cancelled if the client disconnects); budget at most
    SEATOPT_MAX_ROBUST_SECONDS; a heavy request (429 beyond SEATOPT_MAX_HEAVY_REQUESTS).
    """
    ops.check_robust(req, cfg)
    return await run_in_worker(request, "pareto", req.model_dump(mode="json"))

"""Optimisation of the design (synchronous; POST /v1/jobs for long runs)."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse

from service.api.deps import SettingsDep, run_in_worker
from service.api.problems import documented
from service.operations import optimise as ops
from service.schemas.optimise import OptimiseRequest, OptimiseResponse

__all__ = ["router"]

router = APIRouter(tags=["optimise"], responses=documented(400, 413, 422, 429, 500))


@router.post("/v1/optimise", response_model=OptimiseResponse, name="optimise")
async def optimise(req: OptimiseRequest, request: Request, cfg: SettingsDep) -> JSONResponse:
    """Optimise the design; infeasible or failed solves are a 200 with a status.

    Computed in a worker process; if the client disconnects the computation is
    cancelled. At most SEATOPT_MAX_HEAVY_REQUESTS at once (429 beyond).
    """
    ops.check_optimise(req, cfg)
    return await run_in_worker(request, "optimise", req.model_dump(mode="json"))

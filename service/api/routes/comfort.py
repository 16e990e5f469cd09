"""Ride comfort: ISO 2631-1 evaluation of signals and time-domain simulation."""

from __future__ import annotations

from fastapi import APIRouter, Request

from service.api.deps import SettingsDep
from service.api.problems import documented
from service.operations import comfort as ops
from service.schemas.comfort import (
    ComfortRequest,
    ComfortResponse,
    SimulateRequest,
    SimulateResponse,
)

__all__ = ["router"]

router = APIRouter(tags=["comfort"], responses=documented(400, 413, 422, 429, 500))


@router.post("/v1/comfort", response_model=ComfortResponse, name="comfort")
def comfort(req: ComfortRequest, request: Request, cfg: SettingsDep) -> ComfortResponse:
    """ISO 2631-1 evaluation of an uploaded acceleration signal (and SEAT with a base).

    At most SEATOPT_MAX_SIGNAL_SAMPLES samples; a heavy request (429 beyond
    SEATOPT_MAX_HEAVY_REQUESTS at once).
    """
    ops.check_comfort(req, cfg)
    return ops.comfort(req)


@router.post("/v1/simulate", response_model=SimulateResponse, name="simulate")
def simulate(req: SimulateRequest, request: Request, cfg: SettingsDep) -> SimulateResponse:
    """Head acceleration on a generated ISO 8608 road or over a half-sine bump.

    duration x sample_rate at most SEATOPT_MAX_SIMULATE_SAMPLES, returned samples at
    most SEATOPT_MAX_RESPONSE_SAMPLES; a heavy request (429 beyond
    SEATOPT_MAX_HEAVY_REQUESTS at once).
    """
    ops.check_simulate(req, cfg)
    return ops.simulate(req)

"""HTTP routes: each converts its schema, makes one optim call, converts back."""

from __future__ import annotations

import numpy as np
from fastapi import APIRouter, Depends, Request

import optim

from .config import Settings
from .schemas import (
    CurveOut,
    EvaluateRequest,
    EvaluateResponse,
    Health,
    MatricesOut,
    ModeOut,
    PeakOut,
    Problem,
)

__all__ = ["router"]

router = APIRouter()

_ERRORS = {422: {"model": Problem, "description": "Invalid input",
                 "content": {"application/problem+json": {}}}}


def settings(request: Request) -> Settings:
    """The app's settings."""
    return request.app.state.settings


@router.get("/health", response_model=Health, tags=["service"])
def health() -> Health:
    """Liveness probe."""
    return Health(status="ok", version=optim.__version__)


def _peak(p: optim.Peak | None) -> PeakOut | None:
    if p is None:
        return None
    return PeakOut(frequency_hz=p.frequency_hz, magnitude=p.magnitude, level_db=p.level_db)


def _curves(fr: optim.FrequencyResponse, reference: str) -> dict[str, CurveOut]:
    return {name: CurveOut(magnitude=fr.magnitude(name, reference).tolist(),
                           level_db=fr.db(name, reference).tolist(),
                           phase_deg=fr.phase_deg(name, reference).tolist())
            for name in optim.DOF_NAMES}


@router.post("/v1/evaluate", response_model=EvaluateResponse, responses=_ERRORS,
             tags=["model"])
def evaluate(req: EvaluateRequest, cfg: Settings = Depends(settings)) -> EvaluateResponse:
    """Transmissibility, peaks, modes and matrices of a design or parameter set."""
    if req.grid.points > cfg.max_grid_points:
        raise optim.InvalidInputError(
            f"grid.points: expected at most {cfg.max_grid_points}, got {req.grid.points}",
            field="grid.points")
    try:
        f = optim.frequency_grid(req.grid.start_hz, req.grid.stop_hz, req.grid.points,
                                 req.grid.spacing)
    except optim.InvalidInputError as exc:
        raise optim.InvalidInputError(str(exc), field=f"grid.{exc.field}") from None
    params = optim.resolve_parameters(
        req.preset,
        design=optim.Design(**req.design.model_dump()) if req.design else None,
        parameters=optim.SystemParameters(**req.parameters.model_dump())
        if req.parameters else None,
    )
    ev = optim.evaluate(params, f, outputs=req.outputs, dof=req.peak_dof,
                        reference=req.peak_reference, target_hz=req.target_hz)
    modes = None
    if ev.modes is not None:
        m = ev.modes
        modes = [ModeOut(natural_frequency_hz=float(m.natural_frequencies_hz[i]),
                         damped_frequency_hz=float(m.damped_frequencies_hz[i]),
                         damping_ratio=float(m.damping_ratios[i]),
                         shape_magnitude=dict(zip(optim.DOF_NAMES,
                                                  np.abs(m.shapes[:, i]).tolist(), strict=True)),
                         shape_phase_deg=dict(zip(optim.DOF_NAMES,
                                                  np.degrees(np.angle(m.shapes[:, i])).tolist(),
                                                  strict=True)))
                 for i in range(m.natural_frequencies_hz.size)]
    mats = None
    if ev.matrices is not None:
        mt = ev.matrices
        mats = MatricesOut(coordinates=list(mt.coordinates), M=mt.M.tolist(), C=mt.C.tolist(),
                           K=mt.K.tolist(), F=mt.F.tolist(), G=mt.G.tolist())
    fr = ev.response
    return EvaluateResponse(
        preset=None if req.parameters else req.preset,
        parameters=params.as_dict(),
        frequencies_hz=fr.frequencies.tolist() if fr else None,
        road=_curves(fr, "road") if fr else None,
        floor=_curves(fr, "floor") if fr else None,
        peaks=[_peak(p) for p in ev.peaks] if ev.peaks is not None else None,
        band_peak=_peak(ev.band_peak), target=_peak(ev.target), modes=modes, matrices=mats,
    )

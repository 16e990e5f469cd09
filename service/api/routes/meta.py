"""Service metadata: health, version, presets, design space."""

from __future__ import annotations

import platform

from fastapi import APIRouter

import optim
from service.schemas.common import DesignIn
from service.schemas.meta import (
    ConstraintDefOut,
    DesignSpaceOut,
    DesignVariableOut,
    Health,
    PresetOut,
    VersionOut,
)

__all__ = ["router"]

router = APIRouter(tags=["service"])


@router.get("/health", response_model=Health, name="health")
async def health() -> Health:
    """Liveness probe: answered on the event loop, never behind computation."""
    return Health(status="ok", version=optim.__version__)


@router.get("/v1/version", response_model=VersionOut, name="version")
async def version() -> VersionOut:
    """Versions of seatopt, the API and the numerical libraries."""
    import casadi
    import numpy

    return VersionOut(
        seatopt=optim.__version__,
        api="v1",
        python=platform.python_version(),
        numpy=numpy.__version__,
        casadi=casadi.__version__,  # type: ignore[attr-defined]  # set at run time, not in its stub
    )


@router.get("/v1/presets", response_model=list[PresetOut], name="list_presets")
def list_presets() -> list[PresetOut]:
    """The parameter presets: 7-DOF parameters (SI), baseline design and load."""
    out = []
    for name in optim.PRESET_NAMES:
        p = optim.get_preset(name)
        out.append(
            PresetOut(
                name=name,
                parameters=p.parameters.as_dict(),
                design=p.design.as_dict(),
                supported_mass=p.supported_mass,
            )
        )
    return out


@router.get("/v1/design-space", response_model=DesignSpaceOut, name="design_space")
def design_space() -> DesignSpaceOut:
    """The design variables (symbols, units, default bounds, baseline) and the design
    constraints with their default bounds."""
    from optim.problem.constraints import ConstraintSettings, evaluate_constraints

    fields = DesignIn.model_fields
    units = {"spring_stiffness": "N/m", "theta_deg": "deg"}
    base = optim.TAGUCHI_RUN1.as_dict()
    variables = [
        DesignVariableOut(
            name=n,
            symbol=optim.DESIGN_SYMBOLS[n],
            units=units.get(n, "m"),
            description=fields[n].description or n,
            default_bounds=optim.DEFAULT_BOUNDS[n],
            baseline=base[n],
        )
        for n in optim.DESIGN_VARIABLES
    ]
    rows = evaluate_constraints(
        optim.TAGUCHI_RUN1, optim.get_preset("study-calibrated"), ConstraintSettings()
    )
    return DesignSpaceOut(
        variables=variables,
        constraints=[ConstraintDefOut(name=r.name, sense=r.sense, bound=r.bound) for r in rows],
    )

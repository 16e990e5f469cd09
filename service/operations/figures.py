"""Figures as PNG or SVG bytes."""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from service.operations.comfort import simulate
from service.operations.common import field_paths, resolve
from service.schemas.comfort import (
    SimulateRequest,
)

__all__ = ["transmissibility_figure", "ride_figure", "study_figure"]

# -- figures --------------------------------------------------------------------------


def transmissibility_figure(req) -> bytes:
    """PNG or SVG bytes of the transmissibility of the chosen DOFs."""
    from optim.reports.plotting import plot_transmissibility

    params = resolve(req.preset, req.design, req.parameters)
    label = "parameters" if req.parameters else ("design" if req.design else req.preset)
    buf = io.BytesIO()
    with field_paths(lambda _f: "band_hz"):
        plot_transmissibility(
            {label: params},
            buf,
            dof=req.dofs,
            reference=req.reference,
            band_hz=req.band_hz,
            format=req.format,
        )
    return buf.getvalue()


def ride_figure(req) -> bytes:
    """PNG or SVG bytes of the head acceleration time history of a simulation."""
    from optim.reports.plotting import plot_head_acceleration, ride_title

    sim = SimulateRequest.model_validate(req.model_dump(exclude={"format"}))
    out = simulate(sim.model_copy(update={"decimate": 1}))
    buf = io.BytesIO()
    title = (
        ride_title(req.road.road_class, req.road.speed)
        if req.input == "road"
        else f"Head acceleration over a {req.bump_height:g} m bump at {req.road.speed:g} m/s"
    )
    plot_head_acceleration(
        np.asarray(out.time),
        np.asarray(out.head_acceleration),
        req.sample_rate,
        buf,
        title=title,
        format=req.format,
    )
    return buf.getvalue()


def study_figure(result: dict[str, Any], fmt: str) -> bytes:
    """PNG or SVG bytes of a study result's methods comparison."""
    from optim.reports.study import plot_methods

    buf = io.BytesIO()
    plot_methods({m["method"]: m["design"] for m in result["methods"]}, buf, format=fmt)
    return buf.getvalue()

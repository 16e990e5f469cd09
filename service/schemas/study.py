"""The whole study on defaults."""

from __future__ import annotations

from pydantic import Field

from optim.solvers.nlp import DEFAULT_STARTS
from service.schemas.common import STRICT, DesignIn, Int, RequestModel, ResponseModel, Seed

__all__ = ["StudyRequest", "MethodOut", "StudyResponse"]

# -- the study -----------------------------------------------------------------------


class StudyRequest(RequestModel):
    """Run the end-to-end study on built-in defaults (``seatopt study``)."""

    model_config = STRICT
    starts: Int = Field(
        DEFAULT_STARTS,
        ge=0,
        le=64,
        description="NLP Latin-hypercube starts of each NLP run (after its screened starts).",
    )
    seed: Seed = Field(0, description="Seed of the NLP multistart samples and the GAs.")


class MethodOut(ResponseModel):
    """One row of the study's methods comparison, evaluated on the model."""

    method: str = Field(description="Method and settings.")
    design: DesignIn = Field(description="Design variables, SI (theta deg).")
    at_4hz: float = Field(description="|Z5/Z0| at 4 Hz, dimensionless.")
    band_peak: float = Field(description="Largest |Z5/Z0| over 0.5-20 Hz, dimensionless.")
    band_peak_hz: float = Field(description="Frequency of the band peak, Hz.")
    evaluations: int = Field(description="Model evaluations.")
    wall_time: float = Field(description="Wall time, s.")
    feasible: bool = Field(description="Every design constraint holds.")
    violated: list[str] = Field(description="Design constraints violated.")
    status: str = Field(description="Solver status, or `-` for a design that is not solved.")
    aw: float = Field(
        description="ISO 2631-1 weighted r.m.s. head acceleration (Wk) on a "
        "class C road at 20 m/s, m/s^2."
    )
    a8: float = Field(description="Daily exposure A(8) for 8 h, m/s^2.")


class StudyResponse(ResponseModel):
    """The study's tables."""

    methods: list[MethodOut] = Field(description="Methods comparison.")
    report: str = Field(description="The plain-text report `seatopt study` prints.")

"""The end-to-end study."""

from __future__ import annotations

from service.config import Settings
from service.operations.common import Progress, StopCheck
from service.operations.kind import JobKind, Plan
from service.schemas.common import DesignIn
from service.schemas.study import MethodOut, StudyRequest, StudyResponse

__all__ = ["STUDY_JOB", "prepare_study", "study"]

# -- the study ------------------------------------------------------------------------


def study(
    req: StudyRequest, progress: Progress | None = None, should_stop: StopCheck | None = None
) -> StudyResponse:
    """The end-to-end study (``seatopt study``) without plots."""
    from optim.reports.study import run_study

    report = run_study(
        None, progress=progress, starts=req.starts, seed=req.seed, should_stop=should_stop
    )
    return StudyResponse(
        methods=[
            MethodOut(
                method=r.method,
                design=DesignIn(**r.design),
                at_4hz=r.at_4hz,
                band_peak=r.band_peak,
                band_peak_hz=r.band_peak_hz,
                evaluations=r.evaluations,
                wall_time=r.wall_time,
                feasible=r.feasible,
                violated=r.violated,
                status=r.status,
                aw=r.comfort.aw,
                a8=r.comfort.a8,
            )
            for r in report.methods
        ],
        report=report.format(),
    )


def prepare_study(req: StudyRequest, cfg: Settings) -> Plan:
    """Nothing to check beyond the schema; progress in the study's steps."""
    from optim.reports.study import STUDY_STEPS

    return Plan(STUDY_STEPS, "steps")


#: The study as a job (there is no synchronous route: it takes about 10 s).
STUDY_JOB = JobKind(
    kind="study",
    title="Study",
    request=StudyRequest,
    response=StudyResponse,
    description="Study settings.",
    prepare=prepare_study,
    execute=lambda req, product, progress, stop: study(req, progress, stop),
    example={"starts": 0, "seed": 0},
)

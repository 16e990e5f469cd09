"""Jobs: status, progress, and the job models derived from the kinds of job.

The kinds are not listed here: :func:`job_schemas` builds the kind type, the
submission union, the job union (each discriminated by ``kind``) and the
summary models from the operation registry's entries
(:mod:`service.operations.registry`), so a new kind of job needs no edit here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, Field, create_model

from service.schemas.common import STRICT, Problem, RequestModel, ResponseModel

__all__ = [
    "JobStatus",
    "ProgressUnit",
    "JobInBase",
    "ProgressOut",
    "JobKindSchema",
    "JobSchemas",
    "job_schemas",
]

JobStatus = Literal["queued", "running", "succeeded", "failed", "cancelled", "interrupted"]

ProgressUnit = Literal["starts", "generations", "runs", "steps", "chunks"]


class JobInBase(RequestModel):
    """A job submission: ``kind`` and the operation's ``request`` (each kind's
    ``<Title>JobIn`` narrows both)."""

    model_config = STRICT

    kind: str = Field(description="Operation.")
    request: BaseModel = Field(description="The operation's request body.")


class ProgressOut(ResponseModel):
    """How far a job is."""

    done: int = Field(description="Units finished.")
    total: int = Field(
        description="Units in all (an upper bound: an NLP may stop early at its time limit)."
    )
    unit: ProgressUnit = Field(
        description="starts (NLP), generations (GA), runs (DOE), chunks (sweep) or steps "
        "(study, other methods)."
    )


@dataclass(frozen=True)
class JobKindSchema:
    """What the job models need to know of one kind of job.

    Attributes
    ----------
    kind : str
        The kind's name, e.g. ``"doe"``.
    request, response : type[BaseModel]
        The operation's request and response bodies.
    title : str
        The stem of the kind's model names: ``Doe`` gives ``DoeJobIn`` and ``DoeJob``.
    description : str
        What the submission is (the request field's description).
    """

    kind: str
    request: type[BaseModel]
    response: type[BaseModel]
    title: str
    description: str

    @property
    def request_has_defaults(self) -> bool:
        """Whether ``{}`` is a valid request (so ``request`` may be left out)."""
        return all(not f.is_required() for f in self.request.model_fields.values())


@dataclass(frozen=True)
class JobSchemas:
    """The job models of a set of kinds (built by :func:`job_schemas`).

    Attributes
    ----------
    kinds : tuple[str, ...]
        Kind names, in registry order.
    kind : Any
        ``Literal[...]`` of the kind names.
    create : Any
        The submission body: the union of ``<Title>JobIn`` discriminated by ``kind``.
    summary : type[BaseModel]
        ``JobSummary``: a job without request, result and error.
    job : Any
        A job with its typed request and result: the union of ``<Title>Job``
        discriminated by ``kind``.
    page : type[BaseModel]
        ``JobPage``: a page of summaries.
    """

    kinds: tuple[str, ...]
    kind: Any
    create: Any
    summary: type[BaseModel]
    job: Any
    page: type[BaseModel]


def _literal(value: str) -> Any:
    """``Literal[value]`` of a value known only at run time."""
    return Literal[value]


def _fields(**definitions: Any) -> dict[str, Any]:
    """Field definitions whose types are built at run time (untyped for mypy)."""
    return definitions


def _union(models: Sequence[type[BaseModel]]) -> Any:
    if len(models) == 1:
        return models[0]
    return Annotated[Union[tuple(models)], Field(discriminator="kind")]  # noqa: UP007


def job_schemas(entries: Sequence[JobKindSchema]) -> JobSchemas:
    """Build the job models of ``entries`` (one per kind of job)."""
    kinds = tuple(e.kind for e in entries)
    if not kinds or len(set(kinds)) != len(kinds):
        raise ValueError(f"expected distinct job kinds, got {kinds}")
    kind_type: Any = Literal[kinds]
    summary = create_model(
        "JobSummary",
        __base__=ResponseModel,
        __doc__="A job without its request and result.",
        id=(str, Field(description="Job id.")),
        kind=(kind_type, Field(description="Operation.")),
        status=(
            JobStatus,
            Field(
                description="queued, running, succeeded, failed, cancelled or "
                "interrupted (the server stopped during its last attempt)."
            ),
        ),
        progress=(ProgressOut, Field(description="Progress.")),
        attempts=(int, Field(description="Times the job was started.")),
        message=(
            str,
            Field(
                description="Why the job is in its state (re-queued, interrupted, "
                "how it was cancelled); empty otherwise."
            ),
        ),
        created_at=(str, Field(description="Submission time, ISO 8601 UTC.")),
        started_at=(str | None, Field(description="Start of the last attempt, ISO 8601 UTC.")),
        finished_at=(str | None, Field(description="End time, ISO 8601 UTC.")),
    )
    creates, jobs = [], []
    for e in entries:
        request_field: Any = (
            Field(default_factory=e.request, description=e.description)
            if e.request_has_defaults
            else Field(description=e.description)
        )
        creates.append(
            create_model(
                f"{e.title}JobIn",
                __base__=JobInBase,
                __doc__=f"A job of kind {e.kind}: {e.description[0].lower()}{e.description[1:]}",
                **_fields(kind=(_literal(e.kind), Field(description="Operation."))),
                request=(e.request, request_field),
            )
        )
        jobs.append(
            create_model(
                f"{e.title}Job",
                __base__=summary,
                __doc__=f"A job of kind {e.kind} with its request, result and error.",
                **_fields(
                    kind=(_literal(e.kind), Field(description="Operation.")),
                    result=(
                        e.response | None,
                        Field(description="The operation's response body, once `succeeded`."),
                    ),
                ),
                request=(
                    e.request,
                    Field(description="The request as submitted, with its defaults filled in."),
                ),
                error=(
                    Problem | None,
                    Field(
                        description="Problem details, once `failed`; field paths start "
                        "with `request.`."
                    ),
                ),
            )
        )
    page = create_model(
        "JobPage",
        __base__=ResponseModel,
        __doc__="A page of jobs, newest first.",
        **_fields(items=(list[summary], Field(description="Jobs on this page."))),
        next_cursor=(
            str | None,
            Field(description="Pass as `cursor` for the next page; null on the last page."),
        ),
    )
    return JobSchemas(
        kinds=kinds,
        kind=kind_type,
        create=_union(creates),
        summary=summary,
        job=_union(jobs),
        page=page,
    )

"""What a kind of job is: the record each operation module registers.

An operation that can run as a job describes itself once, as a :class:`JobKind`
in its own module (``service/operations/<resource>.py``); the registry
(:mod:`service.operations.registry`) lists the records, and everything that
names the kinds of job derives from that list: the job schemas, the job
routes, the workers and the CLI's ``jobs submit``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel

from service.config import Settings
from service.operations.common import Progress, StopCheck
from service.schemas.jobs import ProgressUnit

__all__ = ["JobKind", "Plan"]


@dataclass(frozen=True)
class Plan:
    """What a job's up-front step decided, before it is queued.

    Attributes
    ----------
    total : int
        Progress units of the whole job (an upper bound).
    unit : str
        What a unit is: ``starts``, ``generations``, ``runs``, ``chunks`` or ``steps``.
    product : Any
        What the check built that the run reuses instead of building again (a
        DOE's design, a sweep's design sample), or None. Picklable.
    """

    total: int
    unit: ProgressUnit
    product: Any = None


@dataclass(frozen=True)
class JobKind:
    """One kind of job: its schemas, its up-front step and its run.

    Attributes
    ----------
    kind : str
        Name in ``POST /v1/jobs`` (``{"kind": ..., "request": ...}``).
    title : str
        Stem of the job models' names (``Doe`` -> ``DoeJobIn``, ``DoeJob``).
    request, response : type[BaseModel]
        The operation's request and response bodies.
    description : str
        What the request is (shown in the spec).
    prepare : callable
        ``prepare(request, settings) -> Plan``: every check the synchronous
        route makes, raising :class:`optim.InvalidInputError` naming the field,
        and the progress plan. Runs once, in the API process.
    execute : callable
        ``execute(request, product, progress, should_stop) -> response``, with
        ``product`` the :attr:`Plan.product` of ``prepare`` (None when the job
        was recovered from the store: it then builds what it needs). Raises
        :class:`optim.Cancelled` when ``should_stop`` stopped it.
    route : str or None
        Operation id of the synchronous route that takes the same request
        (``doe`` is POST /v1/doe), or None when the kind runs only as a job.
    example : dict
        A request example (shown in the spec and posted by the examples test).
    """

    kind: str
    title: str
    request: type[BaseModel]
    response: type[BaseModel]
    description: str
    prepare: Callable[[Any, Settings], Plan]
    execute: Callable[[Any, Any, Progress | None, StopCheck | None], BaseModel]
    route: str | None = None
    example: dict[str, Any] = field(default_factory=dict)

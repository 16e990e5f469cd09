"""The executor interface of the job manager: :class:`Executor` starts an
operation and gives a :class:`Handle` that reports :class:`Message` s and can be
cancelled. Two implementations: worker processes on this machine
(:mod:`service.jobs.local_executor`) and tasks on a Dask cluster
(:mod:`service.jobs.dask_executor`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

__all__ = ["NOT_STARTED", "Executor", "Handle", "Message"]

#: The data of a ``cancelled`` message for work cancelled before it started
#: computing (a Dask task still waiting for a worker thread).
NOT_STARTED = "not started"


@dataclass(slots=True)
class Message:
    """What a worker reported: ``progress`` (data: units done), ``result`` (data: the
    JSON result), ``error`` (data: problem details), ``cancelled`` or ``died`` (data:
    a reason)."""

    kind: str
    data: Any = None


class Handle(Protocol):
    """A running operation."""

    def poll(self) -> list[Message]:
        """Messages since the last call (never blocks)."""

    def cancel(self) -> None:
        """Ask the work to stop; terminated after the grace time by :meth:`enforce`."""

    def enforce(self) -> bool:
        """Terminate a cancelled worker past its grace time; True if it was terminated."""

    def kill(self) -> None:
        """Stop now."""

    @property
    def done(self) -> bool:
        """A final message (result, error, cancelled, died) was delivered."""


class Executor(Protocol):
    """Starts operations."""

    def start(self, kind: str, request: dict[str, Any], plan: Any = None) -> Handle:
        """Start ``kind`` on its JSON ``request``; ``plan`` (None: none) is passed on
        to ``service.operations.registry.run(kind, request, plan=plan, ...)``."""

    def close(self) -> None:
        """Release what the executor holds (called when the job manager stops)."""

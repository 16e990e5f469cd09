"""Exceptions and warnings raised by seatopt.

Every exception subclasses both [`SeatoptError`][optim.errors.SeatoptError] and the matching
builtin, so callers may catch either ``InvalidInputError`` or ``ValueError``.
Messages follow the pattern "expected ..., got ...".
"""

from __future__ import annotations

__all__ = [
    "SeatoptError",
    "InvalidInputError",
    "InfeasibleDesignError",
    "SolverError",
    "Cancelled",
    "SeatoptWarning",
]


class SeatoptError(Exception):
    """Base class of every seatopt exception."""


class InvalidInputError(SeatoptError, ValueError):
    """A user-supplied value is out of its domain.

    Parameters
    ----------
    message : str
        Human-readable description, "expected ..., got ...".
    field : str, optional
        Name of the offending field, as the caller spelled it.
    """

    def __init__(self, message: str, *, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field


class InfeasibleDesignError(InvalidInputError):
    """A design is geometrically impossible or cannot carry its load.

    Raised, for example, when the isolator snaps through under the driver or
    the honeycomb walls intersect.
    """


class SolverError(SeatoptError, RuntimeError):
    """A numerical routine broke down (not merely an infeasible problem)."""


class Cancelled(SeatoptError):
    """Work stopped because its ``should_stop`` callable returned True.

    Raised between the steps of long work (e.g.
    [`optim.reports.study.run_study`][optim.reports.study.run_study]); the optimisers instead return
    a result with status ``"cancelled"``."""


class SeatoptWarning(UserWarning):
    """Warning category for results that hold with a caveat."""

"""The result every optimiser returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal, get_args

from optim.problem.constraints import ConstraintRow

__all__ = ["STATUSES", "SolveResult", "SolveStatus"]

#: Status of a solve.
SolveStatus = Literal[
    "optimal", "acceptable", "infeasible", "max_iterations", "time_limit", "cancelled", "failed"
]
#: Every status a solve reports.
STATUSES: tuple[str, ...] = get_args(SolveStatus)


@dataclass(frozen=True, slots=True, kw_only=True)
class SolveResult:
    """Outcome of an optimisation: a normal result even when it failed.

    Attributes
    ----------
    method : str
        ``nlp``, ``ga``, ``rsm-qp``, ``taguchi`` or ``differential-evolution``.
    status : str
        One of [`STATUSES`][optim.problem.result.STATUSES], mapped from the solver's own status.
    success : bool
        True for ``optimal`` / ``acceptable`` with every constraint satisfied.
    design : dict or None
        The seven design variables at the solution (SI; theta in degrees).
    objective : float or None
        Objective at the solution, evaluated exactly on the model.
    objective_name : str
    constraints : list of ConstraintRow
        Every constraint at the solution with whether it holds or is active.
    message : str
        The solver's message or the reason for the status.
    iterations : int
    evaluations : int
        Model evaluations (one frequency sweep of the model, with or without
        derivatives, counts as one).
    wall_time : float, s
    stats : dict
        Method-specific diagnostics (e.g. multistart spread, duality gap).
    """

    method: str
    status: str
    success: bool
    design: dict[str, float] | None
    objective: float | None
    objective_name: str
    constraints: list[ConstraintRow] = field(default_factory=list)
    message: str = ""
    iterations: int = 0
    evaluations: int = 0
    wall_time: float = 0.0
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def violated(self) -> list[str]:
        """Names of the constraints that do not hold."""
        return [c.name for c in self.constraints if not c.satisfied]

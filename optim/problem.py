"""A design problem in scaled variables, evaluated with numpy.

Shared by the GA, the differential-evolution reference and the final
checks of every optimiser: free variables scaled to [0, 1] over their
bounds, the others fixed; objective and constraints from
:mod:`optim.objectives` and :mod:`optim.constraints`.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from .constraints import (
    DEFAULT_BOUNDS, ConstraintRow, ConstraintSettings, check_bounds, evaluate_constraints,
    normalised_constraints,
)
from .design import DESIGN_VARIABLES, TAGUCHI_RUN1, Design, Preset
from .errors import InvalidInputError
from .isolator import STANDARD_GRAVITY
from .objectives import STUDY_OBJECTIVE, Objective, objective_values
from .result import SolveResult

__all__ = ["DesignProblem", "PENALTY_OBJECTIVE"]

#: Objective assigned to a design the model cannot evaluate (snap-through):
#: far above any transmissibility, and its constraints are violated.
PENALTY_OBJECTIVE = 1e3


@dataclass(frozen=True, slots=True, kw_only=True)
class DesignProblem:
    """Free design variables, their bounds, the objective and constraints.

    Parameters
    ----------
    preset : Preset
    free : sequence of str
        Design variables to optimise (default all seven).
    bounds : mapping name -> (low, high)
        Bounds of the free variables (default :data:`DEFAULT_BOUNDS`).
    fixed : Design
        Values of the variables not free (default the study's run 1).
    objective : Objective
    settings : ConstraintSettings
    """

    preset: Preset
    free: tuple[str, ...] = DESIGN_VARIABLES
    bounds: Mapping[str, tuple[float, float]] = field(default_factory=lambda: DEFAULT_BOUNDS)
    fixed: Design = TAGUCHI_RUN1
    objective: Objective = STUDY_OBJECTIVE
    settings: ConstraintSettings = field(default_factory=ConstraintSettings)

    def __post_init__(self) -> None:
        free = tuple(self.free)
        object.__setattr__(self, "free", free)
        if not free or len(set(free)) != len(free):
            raise InvalidInputError(f"free: expected distinct design variables, got {free}",
                                    field="free")
        unknown = [n for n in free if n not in DESIGN_VARIABLES]
        if unknown:
            raise InvalidInputError(
                f"free: expected names among {', '.join(DESIGN_VARIABLES)}, got {unknown}",
                field="free")
        if self.bounds is not DEFAULT_BOUNDS:
            extra = [n for n in self.bounds if n not in free]
            if extra:
                raise InvalidInputError(
                    f"bounds: expected bounds for free variables only, got {extra}",
                    field=f"bounds.{extra[0]}")
        merged = {n: tuple(map(float, self.bounds.get(n, DEFAULT_BOUNDS[n]))) for n in free}
        check_bounds(merged)
        object.__setattr__(self, "bounds", merged)

    @property
    def contradictory(self) -> list[str]:
        """Free variables whose low bound exceeds the high one."""
        return [n for n, (lo, hi) in self.bounds.items() if lo > hi]

    def contradiction_result(self, method: str, t0: float) -> SolveResult | None:
        """The ``infeasible`` result for contradictory bounds, or None."""
        bad = self.contradictory
        if not bad:
            return None
        rows = [ConstraintRow(name=f"bound:{n}", value=self.bounds[n][0],
                              bound=self.bounds[n][1], sense="<=", satisfied=False,
                              active=False) for n in bad]
        return SolveResult(
            method=method, status="infeasible", success=False, design=None, objective=None,
            objective_name=self.objective.describe(), constraints=rows,
            message="contradictory bounds (low > high): " + ", ".join(r.name for r in rows),
            wall_time=time.perf_counter() - t0)

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds of the free variables."""
        return np.array([self.bounds[n][0] for n in self.free])

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds of the free variables."""
        return np.array([self.bounds[n][1] for n in self.free])

    def values(self, u: Sequence[float]) -> dict[str, float]:
        """The seven variables for scaled free values ``u`` in [0, 1]."""
        u = np.asarray(u, dtype=float)
        x = self.lower + u * (self.upper - self.lower)
        return self.fixed.as_dict() | dict(zip(self.free, map(float, x), strict=True))

    def scaled(self, design: Design | Mapping[str, float]) -> np.ndarray:
        """Scaled free values of a design."""
        d = design.as_dict() if isinstance(design, Design) else dict(design)
        span = np.where(self.upper > self.lower, self.upper - self.lower, 1.0)
        return (np.array([d[n] for n in self.free]) - self.lower) / span

    def equilibrium_angle(self, x: Mapping[str, float]) -> float:
        """Isolator bar inclination at static equilibrium of a design, rad
        (NaN when it snaps through)."""
        iso = self.fixed.replace(**{k: x[k] for k in ("bar_length", "spring_stiffness",
                                                       "theta_deg")}).isolator(self.preset)
        return iso.equilibrium_angle(self.preset.supported_mass * STANDARD_GRAVITY / iso.count)

    def evaluate(self, U: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Objective and normalised constraints (``g <= 0``) of scaled designs.

        Parameters
        ----------
        U : ndarray, shape (n, len(free))

        Returns
        -------
        f : ndarray, shape (n,)
            :data:`PENALTY_OBJECTIVE` where the model cannot be built.
        G : ndarray, shape (n, n_constraints)
        """
        U = np.atleast_2d(U)
        G, params, idx = [], [], []
        for i, u in enumerate(U):
            x = self.values(u)
            G.append(self.constraint_values(x))
            try:
                params.append(Design(**x).parameters(self.preset))
                idx.append(i)
            except InvalidInputError:
                pass
        f = np.full(len(U), PENALTY_OBJECTIVE)
        if params:
            f[idx] = objective_values(params, self.objective)
        return f, np.array(G)

    def constraint_values(self, x: Mapping[str, float]) -> np.ndarray:
        """Normalised constraints (``g <= 0``) of a design; 1e3 where a
        quantity is undefined (an isolator that snaps through)."""
        a = self.equilibrium_angle(x)
        with np.errstate(invalid="ignore", divide="ignore"):
            g = np.array(normalised_constraints(x, a, self.preset, self.settings), dtype=float)
        return np.where(np.isfinite(g), g, 1e3)

    def table(self, x: Mapping[str, float], multipliers: Sequence[float] | None = None
              ) -> list[ConstraintRow]:
        """Constraint rows at a design, with bound rows for the free variables."""
        rows = evaluate_constraints(Design(**x), self.preset, self.settings, multipliers)
        for n in self.free:
            lo, hi = self.bounds[n]
            span = max(hi - lo, 1e-300)
            for sense, b in ((">=", lo), ("<=", hi)):
                g = (b - x[n]) / span if sense == ">=" else (x[n] - b) / span
                rows.append(ConstraintRow(name=f"bound:{n}", value=x[n], bound=b, sense=sense,
                                          satisfied=bool(g <= 1e-9),
                                          active=bool(abs(g) <= self.settings.active_tol)))
        return rows

    def design_objective(self, x: Mapping[str, float]) -> float | None:
        """Exact objective of a design, None if it cannot be built."""
        try:
            return float(objective_values([Design(**x).parameters(self.preset)],
                                          self.objective)[0])
        except InvalidInputError:
            return None

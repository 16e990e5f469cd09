"""Taguchi parameter design with an outer (noise) array, run on the model.

Taguchi's robust parameter design (Phadke, *Quality Engineering Using
Robust Design*, 1989, ch. 5-6; Montgomery, *Design and Analysis of
Experiments*, 8th ed., sec. 12.2) crosses an inner array of control
factors with an outer array of noise factors and ranks control settings by
the signal-to-noise ratio of each inner run over its outer runs:

* inner array: an orthogonal array over the free design variables at two
  levels (L4/L8/L12/L16 by their number; default levels the study's
  parameter-design region [`STUDY_REGION`][optim.problem.constraints.STUDY_REGION], the
  bounds of a free variable given explicitly otherwise);
* outer array: the full factorial of the noise factors *occupant* (the
  robust problem's lightest, nominal and heaviest occupants by default) and
  *road* (every scenario of the mix): ``3 x S`` noise conditions;
* response ``y``: the objective ``J[o, s]`` of [`optim.robust.problem`][optim.robust.problem], with
  [`PENALTY_OBJECTIVE`][optim.problem.design_problem.PENALTY_OBJECTIVE] where an occupant's isolator
  snaps through (the model has no static equilibrium), counted in
  ``unbuildable``;
* smaller-the-better S/N ``-10 log10(mean y^2)`` per inner run
  ([`optim.doe.taguchi.analyse`][optim.doe.taguchi.analyse]), the level of each factor with the
  highest mean S/N, and the additive prediction confirmed on the model with
  [`assess`][optim.robust.problem.assess] over the full population and mix.

Taguchi ignores constraints (travel, load margin, sag); the confirmation
reports which the chosen design violates, so it can be set against the
robust NLP on the same problem.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from optim.doe.designs import assign_levels
from optim.doe.taguchi import TaguchiResult, analyse
from optim.errors import InvalidInputError
from optim.problem.constraints import DEFAULT_BOUNDS, STUDY_REGION
from optim.problem.design_problem import PENALTY_OBJECTIVE
from optim.robust.population import Population
from optim.robust.problem import Assessment, RobustProblem, assess

__all__ = ["CrossedArrayResult", "crossed_array"]


@dataclass(frozen=True, slots=True)
class CrossedArrayResult:
    """A crossed-array experiment and its confirmation.

    Attributes
    ----------
    array : str
        Inner array name.
    factors : list of str
    levels : dict name -> (low, high)
    inner : ndarray (runs, k)
        Factor values of each inner run.
    noise : list of str
        Labels of the outer-array conditions ``occupant | scenario``.
    y : ndarray (runs, noise)
        Responses.
    sn : ndarray (runs,), dB
    analysis : TaguchiResult
    best_run : int
    predicted : dict
        The predicted optimum (levels of highest S/N), all seven variables.
    confirmation : Assessment
        The predicted optimum over the full population and mix.
    best_run_assessment : Assessment
    unbuildable : int
        Responses where an occupant's model does not exist.
    evaluations : int
    """

    array: str
    factors: list[str]
    levels: dict[str, tuple[float, float]]
    inner: np.ndarray
    noise: list[str]
    y: np.ndarray
    sn: np.ndarray
    analysis: TaguchiResult
    best_run: int
    predicted: dict[str, float]
    confirmation: Assessment
    best_run_assessment: Assessment
    unbuildable: int
    evaluations: int


def crossed_array(
    problem: RobustProblem,
    *,
    levels: Mapping[str, Sequence[float]] | None = None,
    noise_masses: Sequence[float] | None = None,
) -> CrossedArrayResult:
    """Run a crossed inner x outer array on the model.

    Parameters
    ----------
    problem : RobustProblem
        Free variables (the control factors), population, scenarios.
    levels : mapping name -> (low, high), optional
        Two levels per control factor (default: the problem's bounds, or
        [`STUDY_REGION`][optim.problem.constraints.STUDY_REGION] for a variable left at the
        default bounds).
    noise_masses : sequence of float, kg, optional
        Occupant levels of the outer array (default the population's
        lightest, the preset's nominal and the population's heaviest).

    Returns
    -------
    CrossedArrayResult
    """
    rp = problem
    free = list(rp.free)
    k = len(free)
    array = next((a for a, n in (("L4", 3), ("L8", 7), ("L12", 11), ("L16", 15)) if k <= n), None)
    if array is None:
        raise InvalidInputError(f"free: expected at most 15 variables, got {k}", field="free")
    if levels is None:
        levels = {
            n: (
                STUDY_REGION[n]
                if tuple(rp.base.bounds[n]) == tuple(DEFAULT_BOUNDS[n])
                else tuple(rp.base.bounds[n])
            )
            for n in free
        }
    # two values per factor: assign_levels checks them against the 2-level array
    pairs = cast(
        dict[str, tuple[float, float]], {n: tuple(float(v) for v in levels[n]) for n in free}
    )
    L, Z = assign_levels(array, pairs)
    pop = rp.population
    ref = pop.reference(rp.base.preset)
    masses = (
        tuple(noise_masses)
        if noise_masses is not None
        else (min(pop.body_masses), ref, max(pop.body_masses))
    )
    lo, hi = min(pop.survey_range[0], ref), max(pop.survey_range[1], ref)
    noise_pop = Population(
        body_masses=masses,
        weights=(1.0,) + (0.0,) * (len(masses) - 1),
        seat_fraction=pop.seat_fraction,
        reference_body_mass=ref,
        survey_range=(lo, hi),
    )
    outer = dataclasses.replace(rp, population=noise_pop, measure="worst")
    U = np.array(
        [outer.scaled(outer.fixed.as_dict() | dict(zip(free, row, strict=True))) for row in Z]
    )
    r = outer.responses(U, refine=True)
    J = r["J"].reshape(len(U), -1)  # occupant-major: (o, s) -> o * S + s
    unbuildable = int(np.sum(~np.isfinite(J)))
    y = np.where(np.isfinite(J), J, PENALTY_OBJECTIVE)
    res = analyse(L, y, free, kind="smaller", pool="auto")
    predicted = rp.fixed.as_dict() | {n: float(pairs[n][res.optimum_levels[n]]) for n in free}
    best = rp.fixed.as_dict() | dict(zip(free, map(float, Z[res.best_run]), strict=True))
    noise = [f"{m:.1f} kg | {s.label}" for m in masses for s in rp.scenarios.scenarios]
    return CrossedArrayResult(
        array=array,
        factors=free,
        levels=pairs,
        inner=Z,
        noise=noise,
        y=y,
        sn=res.sn,
        analysis=res,
        best_run=res.best_run,
        predicted=predicted,
        confirmation=assess(rp, predicted),
        best_run_assessment=assess(rp, best),
        unbuildable=unbuildable,
        evaluations=int(y.size) + 2 * len(pop) * len(rp.scenarios),
    )

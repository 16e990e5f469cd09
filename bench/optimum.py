"""Optimality benchmark: the NLP's default request against differential
evolution on the same objective and feasible set.

For every problem of :func:`optim.problem.catalogue.catalogue` on both presets, runs
the NLP exactly as a default request does and scipy's differential
evolution (seeded, 300 generations of 20 x n designs, band peaks on a
600-point grid during the search, final design evaluated exactly), and
prints both optima, their ratio NLP / DE (goal: at most 1.001 on every
problem), both wall times and evaluations. Exits non-zero if a ratio is
above 1.001.

Run: ``python bench/optimum.py``.
"""

from __future__ import annotations

import sys

from optim import get_preset
from optim.problem.catalogue import catalogue
from optim.solvers.baseline import solve_differential_evolution
from optim.solvers.nlp import solve_nlp


def main() -> int:
    print(
        f"{'preset':<17} {'problem':<26} {'NLP':>10} {'DE':>10} {'NLP/DE':>8} "
        f"{'NLP s':>6} {'DE s':>6} {'NLP ev':>7} {'DE ev':>7} {'optima':>6}"
    )
    worst = 0.0
    for name in ("study-calibrated", "literature"):
        for label, pb in catalogue(get_preset(name)).items():
            nlp = solve_nlp(pb)
            de = solve_differential_evolution(pb, seed=1)
            ratio = nlp.objective / de.objective
            worst = max(worst, ratio)
            print(
                f"{name:<17} {label:<26} {nlp.objective:10.6f} {de.objective:10.6f} "
                f"{ratio:8.5f} {nlp.wall_time:6.2f} {de.wall_time:6.2f} "
                f"{nlp.evaluations:7d} {de.evaluations:7d} "
                f"{len(nlp.stats['distinct_optima']):6d}",
                flush=True,
            )
    print(f"worst NLP / DE = {worst:.6f} (goal <= 1.001)")
    return 0 if worst <= 1.001 else 1


if __name__ == "__main__":
    sys.exit(main())

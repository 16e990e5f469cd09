"""Robust-design benchmark: the robust NLP against the GA on the same problem.

The default robust problem (study-calibrated preset, all seven design
variables, worst-case A(8) of the head over 10 occupants (8 Gauss nodes of
the NHANES body-mass law and its two extremes) x 3 road classes (A 30 m/s,
B 20 m/s, C 15 m/s), every design constraint per occupant and the 3-sigma
travel limits) solved in one run by

* the robust NLP (:func:`optim.robust.nlp.solve_robust_nlp`, defaults:
  512 screened designs, 3 basins, 2 hypercube starts);
* pymoo's GA (:func:`optim.solvers.ga.solve_ga`) at its default budget (40 x 60)
  and at a large one (100 x 100), seeded.

Prints each method's objective, wall time, model evaluations (one
evaluation: one design for every occupant and scenario; the NLP counts
IPOPT's function, gradient and Jacobian calls and the screening), and the
ratio NLP / GA. Goal: the NLP at least as good as the GA, in 30 s or less.
Exits non-zero if the NLP is worse than either GA run or slower than 30 s.

Run: ``python bench/robust.py``.
"""

from __future__ import annotations

import sys

from optim import get_preset
from optim.robust.nlp import solve_robust_nlp
from optim.robust.problem import robust_problem
from optim.solvers.ga import solve_ga


def main() -> int:
    rp = robust_problem(get_preset("study-calibrated"))
    print(f"problem: {rp.objective.describe()}; {len(rp.free)} free variables")
    print(f"{'method':<22} {'status':<12} {'objective':>10} {'wall s':>8} {'evals':>7}")
    nlp = solve_robust_nlp(rp, seed=0)
    print(
        f"{'robust NLP':<22} {nlp.status:<12} {nlp.objective:10.5f} {nlp.wall_time:8.2f} "
        f"{nlp.evaluations:7d}",
        flush=True,
    )
    ok = nlp.success and nlp.wall_time <= 30.0
    for pop, gens in ((40, 60), (100, 100)):
        ga = solve_ga(rp, pop_size=pop, generations=gens, seed=0)
        obj = ga.objective if ga.objective is not None else float("nan")
        print(
            f"{f'GA {pop} x {gens}':<22} {ga.status:<12} {obj:10.5f} {ga.wall_time:8.2f} "
            f"{ga.evaluations:7d}   NLP / GA = {nlp.objective / obj:.5f}",
            flush=True,
        )
        ok &= ga.objective is None or nlp.objective <= ga.objective * (1 + 1e-9)
    print(f"goal (NLP <= GA, NLP <= 30 s): {'met' if ok else 'NOT met'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

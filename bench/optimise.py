"""NLP (CasADi/IPOPT multistart) against the GA (pymoo) on the same problem.

For each problem (the study's 4 Hz objective and the 0.5-20 Hz band peak,
all seven variables, every design constraint), runs the GA and the NLP in
this process and prints the model evaluations and wall time each needed to
reach the GA's final objective, and their ratio. Also runs scipy's
differential evolution as an independent reference.

Run: ``python bench/optimise.py``.
"""

from __future__ import annotations

import time

from optim import get_preset
from optim.baseline import solve_differential_evolution
from optim.ga import solve_ga
from optim.nlp import solve_nlp
from optim.objectives import Objective
from optim.problem import DesignProblem


def to_reach(target: float, steps: list[tuple[int, float, float | None]]) -> tuple[int, float]:
    """(evaluations, seconds) when the best-so-far first reaches ``target``."""
    best = float("inf")
    for evals, seconds, value in steps:
        if value is not None:
            best = min(best, value)
        if best <= target * (1 + 1e-9):
            return evals, seconds
    return -1, float("nan")


def main() -> None:
    preset = get_preset("study-calibrated")
    print(f"{'problem':<12} {'method':<6} {'final':>9} {'evals':>7} {'to GA final':>12} "
          f"{'time s':>8} {'eval ratio GA/NLP':>18} {'time ratio':>11}")
    for label, obj in (("4 Hz", Objective()), ("band peak", Objective(kind="band_peak"))):
        pb = DesignProblem(preset=preset, objective=obj)
        t0 = time.perf_counter()
        ga = solve_ga(pb, seed=0, pop_size=40, generations=60)
        t_ga = time.perf_counter() - t0
        per_gen = t_ga / max(len(ga.stats["history"]), 1)
        ga_steps = [(e, (i + 1) * per_gen, v) for i, (e, v) in enumerate(ga.stats["history"])]
        ga_evals, ga_time = to_reach(ga.objective, ga_steps)
        nlp = solve_nlp(pb, starts=8, seed=0)
        cum_e, cum_t, nlp_steps = 0, 0.0, []
        for s in nlp.stats["starts"]:
            cum_e += s["evaluations"]
            cum_t += s["wall_time"]
            ok = s["status"] in ("optimal", "acceptable") and s["violation"] <= 1e-8
            nlp_steps.append((cum_e, cum_t, s["objective"] if ok else None))
        nlp_evals, nlp_time = to_reach(ga.objective, nlp_steps)
        print(f"{label:<12} {'GA':<6} {ga.objective:9.5f} {ga.evaluations:7d} {ga_evals:12d} "
              f"{ga_time:8.2f}")
        print(f"{label:<12} {'NLP':<6} {nlp.objective:9.5f} {nlp.evaluations:7d} "
              f"{nlp_evals:12d} {nlp_time:8.2f} {ga_evals / max(nlp_evals, 1):18.1f} "
              f"{ga_time / max(nlp_time, 1e-9):11.1f}")
        de = solve_differential_evolution(pb, seed=1, maxiter=300, popsize=20)
        print(f"{label:<12} {'DE':<6} {de.objective:9.5f} {de.evaluations:7d} {'':>12} "
              f"{de.wall_time:8.2f}   (NLP - DE) / DE = "
              f"{(nlp.objective - de.objective) / de.objective:+.2e}")


if __name__ == "__main__":
    main()

"""NLP (global phase + CasADi/IPOPT multistart) against the GA (pymoo).

For each problem (the study's 4 Hz objective and the 0.5-20 Hz band peak,
all seven variables, every design constraint), runs the GA and the NLP's
default request in this process and prints, for each, the final objective,
the model evaluations (one frequency sweep of one design), the evaluations
and seconds needed to reach the GA's final objective, and the ratios. The
NLP's count is shown with and without its screening sample (a batched sweep
of 2,048 designs on the objective's grid). The NLP is timed as a warm
default request (its solver built by a first call, as in a running
service); the build time is printed too.

Run: ``python bench/optimise.py``.
"""

from __future__ import annotations

import time

from optim import get_preset
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective
from optim.solvers.ga import solve_ga
from optim.solvers.nlp import solve_nlp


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
    print(
        f"{'problem':<10} {'method':<4} {'final':>9} {'evals':>6} {'wall s':>7} "
        f"{'evals to GA final':>17} {'s to GA final':>13} {'GA/NLP evals':>12} "
        f"{'GA/NLP s':>9}"
    )
    for label, obj in (("4 Hz", Objective()), ("band peak", Objective(kind="band_peak"))):
        pb = DesignProblem(preset=preset, objective=obj)
        t0 = time.perf_counter()
        ga = solve_ga(pb, seed=0, pop_size=40, generations=60)
        t_ga = time.perf_counter() - t0
        per_gen = t_ga / max(len(ga.stats["history"]), 1)
        ga_steps = [(e, (i + 1) * per_gen, v) for i, (e, v) in enumerate(ga.stats["history"])]
        ga_evals, ga_time = to_reach(ga.objective, ga_steps)
        t0 = time.perf_counter()
        solve_nlp(pb, starts=0, basins=1, screening=2)  # builds the cached solver
        build = time.perf_counter() - t0
        t0 = time.perf_counter()
        nlp = solve_nlp(pb)
        t_nlp = time.perf_counter() - t0
        scr = nlp.stats["screening"]
        cum_e, cum_t, nlp_steps = scr["size"], scr["wall_time"], []
        for s in nlp.stats["starts"]:
            cum_e += s["evaluations"]
            cum_t += s["wall_time"]
            ok = s["status"] in ("optimal", "acceptable") and s["violation"] <= 1e-8
            nlp_steps.append((cum_e, cum_t, s["objective"] if ok else None))
        nlp_evals, nlp_time = to_reach(ga.objective, nlp_steps)
        local = nlp_evals - scr["size"]
        print(
            f"{label:<10} {'GA':<4} {ga.objective:9.5f} {ga.evaluations:6d} {t_ga:7.2f} "
            f"{ga_evals:17d} {ga_time:13.2f}"
        )
        print(
            f"{label:<10} {'NLP':<4} {nlp.objective:9.5f} {nlp.evaluations:6d} {t_nlp:7.2f} "
            f"{nlp_evals:17d} {nlp_time:13.2f} {ga_evals / max(nlp_evals, 1):12.1f} "
            f"{ga_time / max(nlp_time, 1e-9):9.1f}"
        )
        print(
            f"{'':<10} {'':<4} without the {scr['size']} screened designs: {local} "
            f"evaluations to the GA's final, GA/NLP {ga_evals / max(local, 1):.1f}x; "
            f"screening {scr['wall_time']:.2f} s; solver build {build:.2f} s"
        )


if __name__ == "__main__":
    main()

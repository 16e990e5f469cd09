"""CasADi options of the design NLP on the band-peak problem, measured in one run.

The problem is the default one of :class:`optim.problem.design_problem.DesignProblem` with the
band-peak objective (seven free variables, every design constraint, the
study-calibrated preset); each variant builds its own
:class:`optim.solvers.nlp.DesignNLP` and solves it with the same seeded multistart as
:func:`optim.solvers.nlp.solve_nlp` (8 starts, seed 0). Variants:

* ``baseline``: the NLP as :mod:`optim.solvers.nlp` builds it (MX graph over a mapped
  SX function, limited-memory Hessian);
* ``expand``: the whole NLP expanded to SX before IPOPT sees it;
* ``jit``: CasADi's generated C compiled with the system ``gcc`` (``compiler:
  "shell"``), with and without ``expand``;
* ``exact``: IPOPT's exact Hessian instead of L-BFGS, with and without
  ``expand`` (``exact+expand+jit`` only when named: see :data:`SLOW`).

Printed per variant: build time, solve wall time (best and median of
``repeat`` multistart solves), the part of it inside IPOPT and CasADi's
functions, total IPOPT iterations, the optimum, its relative difference to the
baseline's, and the solve-time ratio baseline / variant. ``DesignNLP``
prefixes option keys with ``ipopt.``, so the CasADi-level options go in
through a small subclass that passes them to ``nlpsol`` (this file only;
:mod:`optim.solvers.nlp` is unchanged).

Run: ``python bench/nlp_options.py [starts] [repeat] [variant ...]``.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import time
from typing import Any

import casadi

from optim import get_preset
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective
from optim.solvers.nlp import DesignNLP

#: ``jit`` through the system C compiler; -O1 keeps compile time of the large
#: generated Hessian bounded.
JIT = {
    "jit": True,
    "compiler": "shell",
    "jit_options": {"compiler": "gcc", "flags": ["-O1"], "verbose": False},
}

VARIANTS: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    # name: (CasADi nlpsol options, IPOPT options)
    "baseline": ({}, {}),
    "expand": ({"expand": True}, {}),
    "jit": (JIT, {}),
    "expand+jit": ({"expand": True} | JIT, {}),
    "exact": ({}, {"hessian_approximation": "exact"}),
    "exact+expand": ({"expand": True}, {"hessian_approximation": "exact"}),
}
#: Runs only when named: gcc -O1 on its 1.4-million-line generated Hessian had
#: not finished after 7 minutes (3.5 GB resident) on the 2-core machine.
SLOW = {"exact+expand+jit": ({"expand": True} | JIT, {"hessian_approximation": "exact"})}


class _Timed:
    """An ``nlpsol`` function that adds up the wall time CasADi reports."""

    def __init__(self, solver: Any) -> None:
        self._solver = solver
        self.seconds = self.functions = 0.0

    def __call__(self, **kw: Any) -> Any:
        out = self._solver(**kw)
        st = self._solver.stats()
        self.seconds += float(st.get("t_wall_total", 0.0))
        self.functions += sum(float(v) for k, v in st.items() if k.startswith("t_wall_nlp_"))
        return out

    def stats(self) -> dict:
        return self._solver.stats()


class OptionsNLP(DesignNLP):
    """:class:`DesignNLP` whose ``nlpsol`` also receives CasADi options."""

    def __init__(
        self, problem: DesignProblem, casadi_options: dict[str, Any], ipopt_options: dict[str, Any]
    ) -> None:
        self._casadi_options = casadi_options
        super().__init__(problem, ipopt_options)

    def nlpsol(self, name: str, nlp: dict[str, Any], options: dict[str, Any]) -> Any:
        # record_time: CasADi's own wall time of each solve, in its stats
        extra = {"record_time": True, **self._casadi_options}
        return _Timed(casadi.nlpsol(name, "ipopt", nlp, {**options, **extra}))


def main(starts: int = 8, repeat: int = 3, names: list[str] | None = None) -> None:
    problem = DesignProblem(
        preset=get_preset("study-calibrated"), objective=Objective(kind="band_peak")
    )
    names = names or list(VARIANTS)
    if shutil.which("gcc") is None:
        names = [n for n in names if "jit" not in n]
        print("no gcc on PATH: jit variants skipped")
    print(
        f"band-peak NLP, {len(problem.free)} free variables, {starts} starts, seed 0; "
        f"solve times best and median of {repeat}; 'in IPOPT' is CasADi's t_wall_total, "
        "'in f,g,..' its share evaluating the NLP's functions and derivatives"
    )
    print(
        f"{'variant':<18} {'build s':>8} {'solve s':>8} {'median':>8} {'in IPOPT':>9} "
        f"{'in f,g,..':>9} "
        f"{'iters':>6} {'optimum':>12} {'rel. diff':>10} {'speed-up':>9}"
    )
    base = None
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as scratch:
        os.chdir(scratch)  # CasADi's jit writes its C source and objects here
        try:
            for name in names:
                base = _run(problem, name, starts, repeat, base)
        finally:
            os.chdir(cwd)


def _run(
    problem: DesignProblem, name: str, starts: int, repeat: int, base: tuple[float, float] | None
) -> tuple[float, float]:
    """Build and solve one variant, print its row; (solve s, optimum) of the baseline."""
    ca_opts, ip_opts = (VARIANTS | SLOW)[name]
    t0 = time.perf_counter()
    nlp = OptionsNLP(problem, ca_opts, ip_opts)
    t_build = time.perf_counter() - t0
    times, inner, funcs = [], [], []
    for _ in range(repeat):
        nlp.solver.seconds = nlp.solver.functions = 0.0
        t0 = time.perf_counter()
        res = nlp.solve(starts=starts, seed=0)
        times.append(time.perf_counter() - t0)
        inner.append(nlp.solver.seconds)
        funcs.append(nlp.solver.functions)
    t_solve = min(times)
    base = base or (t_solve, res.objective)
    rel = (res.objective - base[1]) / base[1] if res.objective is not None else float("nan")
    print(
        f"{name:<18} {t_build:8.2f} {t_solve:8.2f} {sorted(times)[len(times) // 2]:8.2f} "
        f"{min(inner):9.2f} {min(funcs):9.2f} {res.iterations:6d} {res.objective:12.9f} "
        f"{rel:10.1e} {base[0] / t_solve:9.2f}",
        flush=True,
    )
    return base


if __name__ == "__main__":
    main(
        int(sys.argv[1]) if len(sys.argv) > 1 else 8,
        int(sys.argv[2]) if len(sys.argv) > 2 else 3,
        sys.argv[3:] or None,
    )

"""Sweep throughput: in-process, on 1 and on 2 Dask workers, same run.

The default robust problem (study-calibrated preset, all seven design variables,
A(8) of the head for 10 occupants x 3 road scenarios, every constraint and the
travel) swept over a seeded Latin hypercube of ``--designs`` designs in chunks of
``--chunk-size``, by

* ``local``: :func:`optim.robust.sweep.sweep` in this process;
* ``dask-1``, ``dask-2``: a ``distributed.LocalCluster`` on loopback with 1 and 2
  single-threaded worker processes (one Dask thread, one BLAS thread and one
  numba thread each, glibc's default allocator settings), warmed up first (each
  worker imports seatopt and loads the compiled kernels before the timed run).

The three run in turn, ``--repeat`` times (both clusters stay up, idle while the
others run). Prints each executor's best wall time (and every run) and
rows (design x occupant x scenario) per second, the speed-up from 1 to 2
workers (goal >= 1.8 on a 2-core machine), and checks the three tables are
identical bit for bit. Exits non-zero if they are not.

Run: ``python bench/sweep.py [--designs 16384] [--chunk-size 128] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np


def _same(a: dict, b: dict) -> bool:
    return list(a) == list(b) and all(
        (a[k] == b[k]).all() if a[k].dtype == object else np.array_equal(a[k], b[k], equal_nan=True)
        for k in a
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=16384)
    ap.add_argument("--chunk-size", type=int, default=128)
    ap.add_argument("--repeat", type=int, default=5, help="timed runs per executor (best kept)")
    args = ap.parse_args()
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")  # inherited by the workers

    import dask
    from distributed import Client, LocalCluster

    # Dask's nanny starts workers with MALLOC_TRIM_THRESHOLD_=65536, which fixes
    # glibc's mmap threshold: every large temporary array is mmapped and faulted in
    # afresh, and a chunk computes 1.5x slower than in a plain process (measured).
    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ"))
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    # One core per worker: numba's parallel kernel would otherwise start a thread
    # per core in every worker, so "1 worker" would already use both cores for the
    # kernel and 2 workers would oversubscribe them (measured: 1.5-1.65x instead
    # of 2x). The in-process run keeps numba's default, every core.
    env["NUMBA_NUM_THREADS"] = "1"
    dask.config.set({"distributed.nanny.pre-spawn-environ": env})

    from optim import get_preset
    from optim.robust.problem import robust_problem
    from optim.robust.sweep import sample_design, sweep

    rp = robust_problem(get_preset("study-calibrated"))
    U = sample_design(len(rp.free), "lhs", args.designs, seed=0)
    warm = U[: 2 * args.chunk_size]
    sweep(rp, warm, chunk_size=args.chunk_size)  # compile / load kernels here too

    results: dict = {}
    times: dict[str, list[float]] = {"local": [], "dask-1": [], "dask-2": []}

    def cluster(n):
        return LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            worker_dashboard_address=None,
        )

    with (
        cluster(1) as c1,
        cluster(2) as c2,
        Client(c1, set_as_default=False) as one,
        Client(c2, set_as_default=False) as two,
    ):
        executors = {"local": "local", "dask-1": one, "dask-2": two}
        for n, client in ((1, one), (2, two)):
            # every worker imports seatopt and runs a chunk before the timed runs
            client.run(lambda: __import__("optim.robust.sweep"))
            sweep(rp, warm, chunk_size=max(1, len(warm) // (2 * n)), executor=client)
        # Interleaved (local, 1 worker, 2 workers, then again), so that a slow spell
        # of a shared machine does not fall on one executor's runs only.
        for _ in range(args.repeat):
            for name, executor in executors.items():
                t = time.perf_counter()
                results[name] = sweep(rp, U, chunk_size=args.chunk_size, executor=executor)
                times[name].append(time.perf_counter() - t)

    rows = results["local"].rows
    print(
        f"sweep: {args.designs} designs x {len(rp.population)} occupants x "
        f"{len(rp.scenarios)} scenarios = {rows} rows, chunks of {args.chunk_size} designs, "
        f"{os.cpu_count()} cores"
    )
    print(f"  best of {args.repeat} runs (all runs, s)")
    for name, runs in times.items():
        dt = min(runs)
        every = ", ".join(f"{r:.2f}" for r in runs)
        print(f"  {name:8s} {dt:7.2f} s  {rows / dt:12,.0f} rows/s  ({every})")
    speedup = min(times["dask-1"]) / min(times["dask-2"])
    print(f"  speed-up 1 -> 2 workers: {speedup:.2f}x (goal >= 1.8x)")
    same = all(_same(results["local"].columns, r.columns) for r in results.values())
    print(f"  identical tables across executors: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

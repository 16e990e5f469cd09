"""Throughput of the batched frequency response against a per-frequency loop.

Prints design-frequency points per second for three paths measured in this
run on the same 1,000 designs x 500 frequencies (the loop on a subset):

* loop: one ``numpy.linalg.solve`` per design and frequency (baseline);
* direct: one batched ``numpy.linalg.solve`` over designs x frequencies;
* recursion: :func:`optim.frequency_response`, the O(n) tree recursion.

Run: ``python bench/evaluate.py [designs] [frequencies]``.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from optim import assemble, frequency_response, frequency_response_direct, get_preset


def designs(n: int, seed: int = 0):
    base = get_preset("study-calibrated").parameters
    rng = np.random.default_rng(seed)
    return [base.replace(k1=base.k1 * s1, c1=base.c1 * s2, k2c=base.k2c * s3)
            for s1, s2, s3 in rng.uniform(0.5, 2.0, (n, 3))]


def loop(batch, f):
    out = np.empty((len(batch), 7, f.size), complex)
    for i, p in enumerate(batch):
        m = assemble(p)
        for j, fj in enumerate(f):
            w = 2 * np.pi * fj
            out[i, :, j] = np.linalg.solve(m.K - w**2 * m.M + 1j * w * m.C,
                                           m.F + 1j * w * m.G)[:7]
    return out


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return min(times), result


def main(n_designs: int = 1000, n_freq: int = 500) -> None:
    batch = designs(n_designs)
    f = np.geomspace(0.1, 50.0, n_freq)
    n_loop = max(1, n_designs // 20)
    t_loop, ref = best_of(lambda: loop(batch[:n_loop], f), repeat=1)
    t_direct, direct = best_of(lambda: frequency_response_direct(batch, f))
    t_rec, rec = best_of(lambda: frequency_response(batch, f))
    err = np.max(np.abs(rec.road[:n_loop] - ref) / np.abs(ref))
    err_d = np.max(np.abs(direct.road - rec.road) / np.abs(rec.road))
    pts_loop = n_loop * n_freq / t_loop
    pts_direct = n_designs * n_freq / t_direct
    pts_rec = n_designs * n_freq / t_rec
    print(f"{n_designs} designs x {n_freq} frequencies (loop on {n_loop} designs)")
    print(f"{'path':<12} {'points/s':>12} {'ratio vs loop':>14}")
    print(f"{'loop':<12} {pts_loop:12.3e} {1.0:14.1f}")
    print(f"{'direct':<12} {pts_direct:12.3e} {pts_direct / pts_loop:14.1f}")
    print(f"{'recursion':<12} {pts_rec:12.3e} {pts_rec / pts_loop:14.1f}")
    print(f"max relative difference: recursion vs loop {err:.1e}, direct vs recursion "
          f"{err_d:.1e}")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))

"""Throughput of the batched frequency response: compiled, numpy, dense, loop.

Prints design-frequency points per second for four paths measured in this
run on the same 1,000 designs x 500 frequencies (the loop on a subset), each
returning the complex road and floor ratios of every DOF:

* loop: one ``numpy.linalg.solve`` per design and frequency (baseline);
* direct: one batched ``numpy.linalg.solve`` over designs x frequencies;
* recursion: :func:`optim.frequency_response` on the numpy tree recursion
  (the fallback, forced with :func:`optim.physics.compiled.disabled`);
* compiled: :func:`optim.frequency_response` as shipped, the numba kernel;
* + floor: the same, and its floor ratios read (one more numpy division).

Batched paths run ``repeat`` times; the best and the median are printed, and
the ratios use the best. The first compiled call of the process (cache load
or compilation) is timed before anything else and printed apart.

Run: ``python bench/evaluate.py [designs] [frequencies] [repeat]``.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from optim import assemble, frequency_response, frequency_response_direct, get_preset
from optim.physics import compiled


def designs(n: int, seed: int = 0):
    base = get_preset("study-calibrated").parameters
    rng = np.random.default_rng(seed)
    return [
        base.replace(k1=base.k1 * s1, c1=base.c1 * s2, k2c=base.k2c * s3)
        for s1, s2, s3 in rng.uniform(0.5, 2.0, (n, 3))
    ]


def loop(batch, f):
    out = np.empty((len(batch), 7, f.size), complex)
    for i, p in enumerate(batch):
        m = assemble(p)
        for j, fj in enumerate(f):
            w = 2 * np.pi * fj
            out[i, :, j] = np.linalg.solve(m.K - w**2 * m.M + 1j * w * m.C, m.F + 1j * w * m.G)[:7]
    return out


def timed(fn, repeat=3):
    """(best s, median s, result) over ``repeat`` calls."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times)), result


def _numpy_response(batch, f):
    with compiled.disabled():
        return frequency_response(batch, f)


def _with_floor(batch, f):
    fr = frequency_response(batch, f)
    fr.floor  # noqa: B018 - the floor ratios are computed when first read
    return fr


def main(n_designs: int = 1000, n_freq: int = 500, repeat: int = 5) -> None:
    t_first = compiled.warm()
    batch = designs(n_designs)
    f = np.geomspace(0.1, 50.0, n_freq)
    n_loop = max(1, n_designs // 20)
    t_loop, _, ref = timed(lambda: loop(batch[:n_loop], f), repeat=1)
    rows = {
        "direct": timed(lambda: frequency_response_direct(batch, f), repeat),
        "recursion": timed(lambda: _numpy_response(batch, f), repeat),
        "compiled": timed(lambda: frequency_response(batch, f), repeat),
        "+ floor": timed(lambda: _with_floor(batch, f), repeat),
    }
    pts_loop = n_loop * n_freq / t_loop
    pts = {k: n_designs * n_freq / v[0] for k, v in rows.items()}
    print(
        f"{n_designs} designs x {n_freq} frequencies (loop on {n_loop} designs), "
        f"best and median of {repeat}"
    )
    if compiled.available():
        import numba

        print(
            f"compiled: numba {numba.__version__}, {numba.get_num_threads()} threads; first "
            f"call of this process (cache load or compilation) {t_first:.2f} s"
        )
    else:
        print("compiled path unavailable: the 'compiled' row is the numpy fallback")
    print(
        "every path returns the road ratios of the 7 DOFs; the floor ratios are computed "
        "when first read"
    )
    print(f"{'path':<10} {'points/s':>10} {'median':>10} {'vs loop':>8} {'vs recursion':>13}")
    print(f"{'loop':<10} {pts_loop:10.3e} {'':>10} {1.0:8.1f} {pts_loop / pts['recursion']:13.2f}")
    for k, (_, median, _) in rows.items():
        print(
            f"{k:<10} {pts[k]:10.3e} {n_designs * n_freq / median:10.3e} "
            f"{pts[k] / pts_loop:8.1f} {pts[k] / pts['recursion']:13.2f}"
        )
    rec, comp, direct = (rows[k][2] for k in ("recursion", "compiled", "direct"))
    err = np.max(np.abs(comp.road[:n_loop] - ref) / np.abs(ref))
    err_r = max(
        np.max(np.abs(comp.road - rec.road) / np.abs(rec.road)),
        np.max(np.abs(comp.floor - rec.floor) / np.abs(rec.floor)),
    )
    err_d = np.max(np.abs(direct.road - comp.road) / np.abs(comp.road))
    print(
        f"max relative difference: compiled vs loop {err:.1e}, compiled vs recursion "
        f"(road and floor) {err_r:.1e}, direct vs compiled {err_d:.1e}"
    )


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:4]))

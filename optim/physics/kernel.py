"""The tree recursion of [`optim.physics.tree`][optim.physics.tree] in real arithmetic, compiled by
numba.

Imported only by [`optim.physics.compiled`][optim.physics.compiled], and only when numba is
importable: this module is the numba code, that one decides whether to use it.

The arithmetic is [`optim.physics.tree.ratios`][optim.physics.tree.ratios] transcribed operation by
operation into (real, imaginary) pairs of float64, so LLVM can keep every intermediate in registers
and vectorise the loop over frequencies (numpy allocates a temporary array per operation instead).
Complex division is ``a conj(b) / |b|^2``, one real division where numpy's scaled (Smith) algorithm
takes two; the two agree to a few ulp while ``|b|^2`` neither overflows nor underflows, which holds
for every parameter set [`SystemParameters`][optim.physics.model.SystemParameters] accepts and every
angular frequency below 1e70 rad/s ([`optim.physics.compiled`][optim.physics.compiled] sends higher
ones to numpy). Divisions are most of a point's cost. ``tests/optim/physics/test_compiled.py`` holds
the kernel to
the numpy recursion to 1e-12 relative on random parameter sets.

Per point (design, frequency) the kernel writes the seven road ratios ``Z_i / Z0`` (the floor ratios
are one division of these, done by
[`optim.physics.response.FrequencyResponse`][optim.physics.response.FrequencyResponse] when first
read).

Work is split over ``prange`` tasks of one design and a block of
[`BLOCK`][optim.physics.kernel.BLOCK] frequencies, so one design with many frequencies also uses
every core. Each task computes into a small scratch array of separate real and
imaginary planes (the layout LLVM vectorises), then interleaves them into the
complex output.
"""

from __future__ import annotations

from typing import Literal, TypedDict

import numpy as np
from numba import njit, prange

__all__ = ["BLOCK", "PARAMETERS", "ratios_parallel", "ratios_serial"]

#: Order of the 23 parameters in a row of the kernel's parameter matrix.
PARAMETERS: tuple[str, ...] = (
    "m1",
    "m2",
    "m3",
    "m4",
    "m5",
    "m6",
    "m7",
    "k1",
    "k2",
    "k2c",
    "k3",
    "k4",
    "k5",
    "k6",
    "k7",
    "c1",
    "c2",
    "c2c",
    "c3",
    "c4",
    "c5",
    "c6",
    "c7",
)

#: Frequencies per parallel task.
BLOCK = 256


class _JitOptions(TypedDict):
    error_model: Literal["python", "numpy"]
    nogil: bool
    cache: bool


_FAST: _JitOptions = {"error_model": "numpy", "nogil": True, "cache": True}


@njit(inline="always", error_model="numpy")
def _div(ar, ai, br, bi):
    # a conj(b) / |b|^2: one real division (Smith's scaling, numpy's, costs
    # two); |b|^2 stays in range for every validated parameter set and any
    # w below 1e70 rad/s
    d = 1.0 / (br * br + bi * bi)
    return (ar * br + ai * bi) * d, (ai * br - ar * bi) * d


@njit(inline="always")
def _mul(ar, ai, br, bi):
    return ar * br - ai * bi, ar * bi + ai * br


@njit(inline="always", error_model="numpy")
def _hang(sr, si, dr, di):
    # a body of free stiffness d hung on a link s: ratio r = s / (s + d),
    # stiffness d r seen at the parent
    rr, ri = _div(sr, si, sr + dr, si + di)
    return rr, ri, dr * rr - di * ri, dr * ri + di * rr


@njit(inline="always", error_model="numpy")
def _task(P, w, series, road, t, nblk, buf):
    b = t // nblk
    j0 = (t % nblk) * BLOCK
    n = min(BLOCK, w.shape[0] - j0)
    m1, m2, m3, m4, m5, m6, m7 = P[b, 0], P[b, 1], P[b, 2], P[b, 3], P[b, 4], P[b, 5], P[b, 6]
    k1, k2, k2c, k3, k4 = P[b, 7], P[b, 8], P[b, 9], P[b, 10], P[b, 11]
    k5, k6, k7 = P[b, 12], P[b, 13], P[b, 14]
    c1, c2, c2c, c3, c4 = P[b, 15], P[b, 16], P[b, 17], P[b, 18], P[b, 19]
    c5, c6, c7 = P[b, 20], P[b, 21], P[b, 22]
    if not series:  # one parallel element between m1 and m2
        k2 = k2 + k2c
        c2 = c2 + c2c
    for q in range(n):
        x = w[j0 + q]
        x2 = x * x
        r4r, r4i, s4r, s4i = _hang(k4, x * c4, -x2 * m4, 0.0)
        r5r, r5i, s5r, s5i = _hang(k5, x * c5, -x2 * m5, 0.0)
        r3r, r3i, s3r, s3i = _hang(k3, x * c3, -x2 * m3 + (s4r + s5r), s4i + s5i)
        r2r, r2i, s2r, s2i = _hang(k2, x * c2, -x2 * m2 + s3r, s3i)
        if series:  # the massless interface node between cushion and tissue
            rcr, rci, s2r, s2i = _hang(k2c, x * c2c, s2r, s2i)
            r2r, r2i = _mul(rcr, rci, r2r, r2i)
        r1r, r1i, s1r, s1i = _hang(k1, x * c1, -x2 * m1 + s2r, s2i)
        r6r, r6i, s6r, s6i = _hang(k6, x * c6, -x2 * m6 + s1r, s1i)
        r7r, r7i, _, _ = _hang(k7, x * c7, -x2 * m7 + s6r, s6i)
        z6r, z6i = _mul(r7r, r7i, r6r, r6i)
        z1r, z1i = _mul(z6r, z6i, r1r, r1i)
        z2r, z2i = _mul(z1r, z1i, r2r, r2i)
        z3r, z3i = _mul(z2r, z2i, r3r, r3i)
        buf[0, q], buf[1, q] = z1r, z1i
        buf[2, q], buf[3, q] = z2r, z2i
        buf[4, q], buf[5, q] = z3r, z3i
        buf[6, q], buf[7, q] = _mul(z3r, z3i, r4r, r4i)
        buf[8, q], buf[9, q] = _mul(z3r, z3i, r5r, r5i)
        buf[10, q], buf[11, q] = z6r, z6i
        buf[12, q], buf[13, q] = r7r, r7i
    for i in range(7):
        for q in range(n):
            road[b, i, j0 + q] = complex(buf[2 * i, q], buf[2 * i + 1, q])


@njit(parallel=True, **_FAST)
def ratios_parallel(P, w, series, road):
    """Fill ``road`` (B, 7, F), complex, with ``Z_i / Z0`` from parameters ``P`` (B, 23) in
    [`PARAMETERS`][optim.physics.kernel.PARAMETERS] order and angular frequencies ``w`` (F,), rad/s,
    on every core."""
    nblk = (w.shape[0] + BLOCK - 1) // BLOCK
    for t in prange(P.shape[0] * nblk):
        _task(P, w, series, road, t, nblk, np.empty((14, BLOCK)))


@njit(**_FAST)
def ratios_serial(P, w, series, road):
    """[`ratios_parallel`][optim.physics.kernel.ratios_parallel] on the calling thread (small
    batches, and concurrent callers); releases the GIL."""
    nblk = (w.shape[0] + BLOCK - 1) // BLOCK
    buf = np.empty((14, BLOCK))
    for t in range(P.shape[0] * nblk):
        _task(P, w, series, road, t, nblk, buf)

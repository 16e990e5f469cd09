"""The compiled evaluation path of the frequency response, and its fallback.

[`optim.physics.response.frequency_response`][optim.physics.response.frequency_response] asks
[`ratios`][optim.physics.compiled.ratios] for the road ratios of a batch; it gets them from the
numba kernel of [`optim.physics.kernel`][optim.physics.kernel] (the recursion of
[`optim.physics.tree`][optim.physics.tree] in real arithmetic, on every core), or ``None``, and then
evaluates the numpy recursion instead. Every batched consumer (the DOE runs of
[`optim.doe.experiments`][optim.doe.experiments], the GA and any screening through
[`optim.problem.design_problem.DesignProblem.evaluate`][optim.problem.design_problem.DesignProblem.evaluate]
and [`optim.problem.objectives.objective_values`][optim.problem.objectives.objective_values],
band-peak refinement, the ride-comfort PSD route, the service's evaluations) goes through that one
entry point, so none of them chooses a path.

When the compiled path is used
    numba is importable and ``SEATOPT_COMPILED`` is not ``0``. If numba is
    missing or its compilation fails, seatopt falls back to numpy and says so
    once per process with a [`SeatoptWarning`][optim.errors.SeatoptWarning] (also
    logged on the ``optim`` logger). ``SEATOPT_COMPILED=0`` selects numpy
    silently.

First-call cost
    numba compiles on the first call in a process and caches the machine code
    on disk (``cache=True``): next to this module when that folder is
    writable, else in the user's cache folder, or in ``NUMBA_CACHE_DIR``. A
    later process loads it instead of compiling. The cache is keyed on the
    source file and the CPU model, so a new CPU or an edited kernel compiles
    once again. [`warm`][optim.physics.compiled.warm] compiles (or loads) both kernels; the Docker
    image runs it at build time.

Threads
    Batches of [`PARALLEL_POINTS`][optim.physics.compiled.PARALLEL_POINTS] points or more run on
    every core (numba's ``prange``, ``NUMBA_NUM_THREADS`` threads); smaller ones, and a call made
    while another thread holds the parallel kernel, run on the calling thread with the GIL released,
    so concurrent callers (the service's worker threads) never enter numba's thread pool at once.
    The pool is numba's ``workqueue`` layer, which survives ``fork`` (GNU OpenMP's does not) and,
    behind that lock, needs no thread safety of its own; ``NUMBA_THREADING_LAYER`` overrides it.
"""

from __future__ import annotations

import logging
import os
import threading
import time
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from optim.errors import SeatoptWarning

__all__ = ["PARALLEL_POINTS", "available", "disabled", "ratios", "warm"]

#: Design-frequency points from which a batch is split over the cores.
PARALLEL_POINTS = 20_000

#: Angular frequency, rad/s, above which the kernel's unscaled complex division
#: could overflow: such (meaningless) grids go to numpy.
_W_MAX = 1e70

_log = logging.getLogger("optim")
_state: dict[str, Any] = {"kernel": None, "failed": False, "off": False}
_setup_lock = threading.Lock()
_parallel_lock = threading.Lock()
_warn_lock = threading.Lock()


def _enabled() -> bool:
    return os.environ.get("SEATOPT_COMPILED", "1").strip().lower() not in (
        "0",
        "false",
        "no",
        "off",
    )


def _fall_back(reason: str) -> None:
    with _warn_lock:  # one warning even when two threads fail at once
        if _state["failed"]:
            return
        _state["failed"] = True
    message = f"compiled frequency response unavailable ({reason}); using numpy"
    _log.warning(message)
    warnings.warn(message, SeatoptWarning, stacklevel=4)


def _kernel() -> Any:
    """The kernel module, imported on first use; None when unavailable."""
    if _state["off"] or not _enabled():
        return None
    if _state["kernel"] is not None or _state["failed"]:
        return _state["kernel"]
    with _setup_lock:
        if _state["kernel"] is None and not _state["failed"]:
            try:
                import numba

                from optim.physics import kernel as numba_kernel
            except Exception as exc:  # numba missing or broken
                _fall_back(f"{type(exc).__name__}: {exc}")
            else:
                if "NUMBA_THREADING_LAYER" not in os.environ:
                    # fork-safe (GNU OpenMP is not); _parallel_lock makes it thread-safe
                    # numba.config sets its attributes at run time (globals()), so
                    # its type does not declare them
                    config: Any = numba.config
                    config.THREADING_LAYER = "workqueue"
                _state["kernel"] = numba_kernel
    return _state["kernel"]


@contextmanager
def disabled() -> Iterator[None]:
    """Evaluate with numpy inside the block, in every thread (benchmarks and
    cross-checks; not for concurrent use)."""
    previous, _state["off"] = _state["off"], True
    try:
        yield
    finally:
        _state["off"] = previous


def available() -> bool:
    """Whether the compiled path is in use (numba importable, not disabled,
    not failed)."""
    return _kernel() is not None


def ratios(P: np.ndarray, w: np.ndarray, coupling: str) -> np.ndarray | None:
    """Road ratios of every DOF by the compiled kernel.

    Parameters
    ----------
    P : ndarray, shape (B, 23)
        Parameters of ``B`` designs, columns in
        [`optim.physics.kernel.PARAMETERS`][optim.physics.kernel.PARAMETERS] order (SI units).
    w : ndarray, shape (F,), rad/s
        Angular frequencies.
    coupling : {"series", "parallel"}

    Returns
    -------
    ndarray or None
        ``Z_i / Z0``, complex, shape (B, 7, F); None when the compiled path is
        unavailable (the caller then uses numpy).
    """
    kernel = _kernel()
    if kernel is None or (w.size and max(w.max(), -w.min()) > _W_MAX):
        return None
    P = np.ascontiguousarray(P, dtype=np.float64)
    w = np.ascontiguousarray(w, dtype=np.float64)
    road = np.empty((P.shape[0], 7, w.shape[0]), dtype=np.complex128)
    series = coupling == "series"
    try:
        if P.shape[0] * w.shape[0] >= PARALLEL_POINTS and _parallel_lock.acquire(blocking=False):
            try:
                kernel.ratios_parallel(P, w, series, road)
            finally:
                _parallel_lock.release()
        else:
            kernel.ratios_serial(P, w, series, road)
    except Exception as exc:  # a compilation failure (typing, LLVM, cache)
        _state["kernel"] = None
        _fall_back(f"{type(exc).__name__}: {exc}")
        return None
    return road


def warm() -> float:
    """Compile (or load from the cache) the serial and the parallel kernel.

    Returns
    -------
    float, s
        Time taken; NaN when the compiled path is unavailable.

    Examples
    --------
    >>> warm() >= 0 or not available()
    True
    """
    t0 = time.perf_counter()
    P = np.ones((1, 23))
    for n in (1, PARALLEL_POINTS):  # the serial and the parallel kernel
        if ratios(P, np.ones(n), "series") is None:
            return float("nan")
    return time.perf_counter() - t0

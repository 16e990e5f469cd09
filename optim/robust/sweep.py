"""Sweeps: a sample of the design space x occupants x scenarios, in chunks.

A sweep evaluates every design of a sample (any sampler of [`optim.doe.designs`][optim.doe.designs]:
Latin hypercube, scrambled Sobol, central composite, full factorial) for every occupant of a
[`Population`][optim.robust.population.Population] and every scenario of a
[`ScenarioMix`][optim.robust.scenarios.ScenarioMix], through the batched evaluation of
[`optim.robust.problem.RobustProblem.responses`][optim.robust.problem.RobustProblem.responses]
(``response_arrays``: numba, with the numpy fallback), one chunk of designs at a time.

Chunks are independent pure functions of ``(problem, designs of the chunk)``,
so they can run in this process (``executor="local"``) or as tasks on a
``dask.distributed.Client``; the table is assembled in chunk order, so the
result does not depend on the executor, on the order in which chunks finish,
or on a chunk being recomputed after a worker died (Dask re-runs the tasks of a
lost worker; each chunk is kept once, by its index).

One row per (design, occupant, scenario), long format, with named,
unit-labelled columns ([`sweep_columns`][optim.robust.sweep.sweep_columns]):

* ``design``, ``occupant``, ``scenario``, ``chunk``: indices;
* the seven design variables (``beam_length_m``, ..., ``spring_stiffness_n_m``,
  ``theta_deg``);
* ``body_mass_kg``, ``road_class``, ``speed_m_s``;
* the objective, named by kind (``a8_m_s2``, ``vdv_m_s1_75``, ``aw_m_s2``,
  ``transmissibility``), NaN where the model cannot be built;
* ``suspension_travel_m``, ``cushion_travel_m`` (``sigmas`` x r.m.s.);
* ``feasible``: the model exists and every design constraint of that occupant
  and both travel limits of that scenario hold.

Parquet output ([`write_parquet`][optim.robust.sweep.write_parquet], one row group per chunk) needs
``pyarrow``; the Dask executor needs ``dask[distributed]``; both are the
optional extra ``seatopt[dask]`` and are imported only when used.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from optim.doe.designs import central_composite, full_factorial, latin_hypercube
from optim.errors import Cancelled, InvalidInputError
from optim.physics.design import DESIGN_VARIABLES
from optim.robust.problem import RobustProblem

__all__ = [
    "SAMPLERS",
    "Sampler",
    "SweepResult",
    "chunk_rows",
    "chunk_values",
    "objective_column",
    "sample_design",
    "sweep",
    "sweep_chunk",
    "sweep_columns",
    "with_labels",
    "write_parquet",
]

Sampler = Literal["lhs", "sobol", "ccd", "factorial"]
#: The samplers of [`sample_design`][optim.robust.sweep.sample_design].
SAMPLERS: tuple[str, ...] = ("lhs", "sobol", "ccd", "factorial")

#: Units of the design variables, as column-name suffixes.
_DESIGN_UNITS = {
    "beam_length": "beam_length_m",
    "vertical_length": "vertical_length_m",
    "horizontal_length": "horizontal_length_m",
    "wall_thickness": "wall_thickness_m",
    "bar_length": "bar_length_m",
    "spring_stiffness": "spring_stiffness_n_m",
    "theta_deg": "theta_deg",
}
_OBJECTIVE_COLUMNS = {
    "a8": "a8_m_s2",
    "vdv": "vdv_m_s1_75",
    "weighted_rms": "aw_m_s2",
    "at_frequency": "transmissibility",
    "band_peak": "transmissibility",
}

Progress = Callable[[int], None]
StopCheck = Callable[[], bool]


def objective_column(kind: str) -> str:
    """Column name (with its unit) of an objective kind, e.g. ``a8_m_s2``."""
    return _OBJECTIVE_COLUMNS[kind]


def sweep_columns(problem: RobustProblem) -> tuple[str, ...]:
    """Names of the columns of a sweep of ``problem``, in order."""
    return (
        "design",
        "occupant",
        "scenario",
        "chunk",
        *(_DESIGN_UNITS[v] for v in DESIGN_VARIABLES),
        "body_mass_kg",
        "road_class",
        "speed_m_s",
        objective_column(problem.base.objective.kind),
        "suspension_travel_m",
        "cushion_travel_m",
        "feasible",
    )


def sample_design(
    k: int, sampler: Sampler = "lhs", n: int = 64, *, seed: int = 0, levels: int = 3
) -> np.ndarray:
    """A sample of the unit cube: scaled designs in [0, 1] for ``k`` free variables.

    Parameters
    ----------
    k : int
        Number of free variables.
    sampler : {"lhs", "sobol", "ccd", "factorial"}
        ``lhs``: [`optim.doe.designs.latin_hypercube`][optim.doe.designs.latin_hypercube] (``n``
        runs, seeded); ``sobol``: scrambled Sobol (``scipy.stats.qmc.Sobol``, ``n`` runs, seeded;
        balanced when ``n`` is a power of two); ``ccd``: face-centred
        [`optim.doe.designs.central_composite`][optim.doe.designs.central_composite] (``n`` ignored;
        axial points on the bounds); ``factorial``:
        [`optim.doe.designs.full_factorial`][optim.doe.designs.full_factorial] with ``levels`` (2 or
        3) per variable (``n`` ignored).
    n : int
        Runs of ``lhs`` and ``sobol``.
    seed : int
        Seed of ``lhs`` and ``sobol``.
    levels : int
        Levels per variable of ``factorial``.

    Returns
    -------
    ndarray, shape (runs, k)

    Raises
    ------
    InvalidInputError
        For an unknown sampler or a bad count.

    Examples
    --------
    >>> sample_design(2, "factorial", levels=2).tolist()
    [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]
    >>> sample_design(3, "sobol", 8, seed=1).shape
    (8, 3)
    """
    if sampler == "lhs":
        coded = latin_hypercube(k, n, seed=seed)
    elif sampler == "sobol":
        from scipy.stats import qmc

        if not isinstance(n, int) or n < 2:
            raise InvalidInputError(f"n: expected an integer >= 2, got {n!r}", field="n")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # balance warning, documented
            return qmc.Sobol(d=k, scramble=True, seed=seed).random(n)
    elif sampler == "ccd":
        coded, _ = central_composite(k, kind="face-centred", alpha=1.0, center=1)
    elif sampler == "factorial":
        coded = full_factorial(k, levels)
    else:
        raise InvalidInputError(
            f"sampler: expected one of {', '.join(SAMPLERS)}, got {sampler!r}", field="sampler"
        )
    return (np.asarray(coded, dtype=float) + 1.0) / 2.0


def chunk_values(problem: RobustProblem, U: np.ndarray) -> dict[str, np.ndarray]:
    """What a chunk computes (the unit of work of a Dask task): the responses of its designs,
    without the columns that [`sweep_chunk`][optim.robust.sweep.sweep_chunk] derives from the
    designs and the indices.

    Returns
    -------
    dict
        ``J`` objective, shape (n, occupants, scenarios); ``travel`` (suspension,
        cushion), m, shape (n, occupants, scenarios, 2); ``feasible``, bool,
        shape (n, occupants, scenarios).
    """
    U = np.atleast_2d(np.asarray(U, dtype=float))
    n = U.shape[0]
    shape = (n, len(problem.problems), len(problem.scenarios))
    r = problem.responses(U)
    ok = np.broadcast_to(r["ok"][:, :, None], shape)
    with np.errstate(invalid="ignore"):
        shared_ok = np.asarray(np.all(r["shared"] <= 0, axis=2))[:, :, None]
        travel_ok = np.asarray(problem.travel_constraints(r["travel"]) <= 0).all(axis=3)
    return {"J": r["J"], "travel": r["travel"], "feasible": ok & shared_ok & travel_ok}


def chunk_rows(
    problem: RobustProblem, U: np.ndarray, values: dict[str, np.ndarray], start: int, chunk: int
) -> dict[str, Any]:
    """The rows of a chunk from its designs and
    [`chunk_values`][optim.robust.sweep.chunk_values]."""
    U = np.atleast_2d(np.asarray(U, dtype=float))
    n = U.shape[0]
    O, S = len(problem.problems), len(problem.scenarios)
    X, _, _, _ = problem.base.arrays(U)
    masses = np.array(problem.population.body_masses, dtype=float)
    scen = problem.scenarios.scenarios
    d_idx, o_idx, s_idx = (a.ravel() for a in np.indices((n, O, S)))
    out: dict[str, Any] = {
        "design": (start + d_idx).astype(np.int64),
        "occupant": o_idx.astype(np.int32),
        "scenario": s_idx.astype(np.int32),
        "chunk": np.full(d_idx.size, chunk, dtype=np.int32),
    }
    for v in DESIGN_VARIABLES:
        out[_DESIGN_UNITS[v]] = np.asarray(X[v], dtype=float)[d_idx]
    out["body_mass_kg"] = masses[o_idx]
    out["speed_m_s"] = np.array([s.speed for s in scen], dtype=float)[s_idx]
    out[objective_column(problem.base.objective.kind)] = values["J"].ravel()
    out["suspension_travel_m"] = values["travel"][..., 0].ravel()
    out["cushion_travel_m"] = values["travel"][..., 1].ravel()
    out["feasible"] = np.asarray(values["feasible"]).ravel()
    return out


def sweep_chunk(problem: RobustProblem, U: np.ndarray, start: int, chunk: int) -> dict[str, Any]:
    """The rows of one chunk of designs (a pure function).

    Parameters
    ----------
    problem : RobustProblem
    U : ndarray, shape (n, len(problem.free))
        Scaled designs of the chunk.
    start : int
        Index of the chunk's first design in the sweep.
    chunk : int
        Index of the chunk.

    Returns
    -------
    dict column name -> ndarray, shape (n * occupants * scenarios,)
        Rows ordered by design, then occupant, then scenario; every column of
        [`sweep_columns`][optim.robust.sweep.sweep_columns] but the text column ``road_class``
        (added by [`with_labels`][optim.robust.sweep.with_labels]). On Dask a task computes
        [`chunk_values`][optim.robust.sweep.chunk_values] only and the client builds the rows
        ([`chunk_rows`][optim.robust.sweep.chunk_rows]): the design columns, repeated for every
        occupant and scenario, are most of a row's bytes and need not cross the network.
    """
    return chunk_rows(problem, U, chunk_values(problem, U), start, chunk)


@dataclass(frozen=True, slots=True)
class SweepResult:
    """What a sweep produced.

    Attributes
    ----------
    columns : dict name -> ndarray, or None
        The table (None when it was written to ``path`` only).
    path : str or None
        The Parquet file written.
    rows : int
    chunks : int
    designs : int
    feasible : int
        Rows with ``feasible`` true.
    """

    columns: dict[str, np.ndarray] | None
    path: str | None
    rows: int
    chunks: int
    designs: int
    feasible: int


def with_labels(problem: RobustProblem, part: dict[str, Any]) -> dict[str, Any]:
    """A chunk's rows with the ``road_class`` column, in
    [`sweep_columns`][optim.robust.sweep.sweep_columns] order."""
    names = np.array([s.road_class for s in problem.scenarios.scenarios], dtype=object)
    full = dict(part, road_class=names[part["scenario"]])
    return {k: full[k] for k in sweep_columns(problem)}


def _concat(parts: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def write_parquet(path: str | Path, parts: list[dict[str, Any]], problem: RobustProblem) -> None:
    """Write chunks (in order) as one Parquet file, one row group per chunk, with
    the sweep's objective and units in the schema metadata."""
    pa, pq = _pyarrow()
    tables = [pa.table({k: p[k] for k in sweep_columns(problem)}) for p in parts]
    schema = tables[0].schema.with_metadata(
        {
            b"seatopt.objective_kind": problem.base.objective.kind.encode(),
            b"seatopt.objective_column": objective_column(problem.base.objective.kind).encode(),
            b"seatopt.dof": problem.base.objective.dof.encode(),
            b"seatopt.reference": problem.base.objective.reference.encode(),
            b"seatopt.free": ",".join(problem.free).encode(),
        }
    )
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with pq.ParquetWriter(str(path), schema) as w:
        for t in tables:
            w.write_table(t.cast(schema))


def _pyarrow():
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise ImportError("writing Parquet needs pyarrow: pip install 'seatopt[dask]'") from exc
    return pa, pq


def _is_client(executor: Any) -> bool:
    return type(executor).__name__ == "Client" and hasattr(executor, "submit")


def sweep(
    problem: RobustProblem,
    designs: np.ndarray,
    *,
    chunk_size: int = 256,
    executor: Any = "local",
    path: str | Path | None = None,
    keep: bool = True,
    progress: Progress | None = None,
    should_stop: StopCheck | None = None,
) -> SweepResult:
    """Evaluate ``designs`` x occupants x scenarios of ``problem`` in chunks.

    Parameters
    ----------
    problem : RobustProblem
        Free variables, bounds, objective, population and scenario mix.
    designs : ndarray, shape (n, len(problem.free))
        Scaled designs in [0, 1] (e.g. [`sample_design`][optim.robust.sweep.sample_design]).
    chunk_size : int
        Designs per chunk (per task on Dask).
    executor : "local" or dask.distributed.Client
        Where chunks run: in this process, or as tasks of a Dask cluster (a
        task lost with its worker is re-run by Dask; each chunk is kept once).
    path : str or Path, optional
        Write the table to this Parquet file (needs pyarrow).
    keep : bool
        Return the table in [`SweepResult.columns`][optim.robust.sweep.SweepResult] as well.
    progress : callable(int), optional
        Called with the number of chunks done.
    should_stop : callable() -> bool, optional
        Checked between chunks; True cancels the sweep (and its Dask tasks).

    Returns
    -------
    SweepResult

    Raises
    ------
    InvalidInputError
        For designs outside [0, 1] or of the wrong width, or a bad chunk size.
    optim.Cancelled
        If ``should_stop`` stopped the sweep.

    Examples
    --------
    >>> from optim import get_preset
    >>> from optim.robust.problem import robust_problem
    >>> rp = robust_problem(get_preset("study-calibrated"), free=("beam_length",))
    >>> res = sweep(rp, sample_design(1, "lhs", 4), chunk_size=2)
    >>> res.rows, res.chunks, "a8_m_s2" in res.columns
    (120, 2, True)
    """
    U = np.atleast_2d(np.asarray(designs, dtype=float))
    k = len(problem.free)
    if U.ndim != 2 or U.shape[1] != k or U.shape[0] < 1:
        raise InvalidInputError(f"designs: expected shape (n, {k}), got {U.shape}", field="designs")
    if not np.all(np.isfinite(U)) or U.min() < 0 or U.max() > 1:
        raise InvalidInputError("designs: expected scaled values in [0, 1]", field="designs")
    if not isinstance(chunk_size, int) or chunk_size < 1:
        raise InvalidInputError(
            f"chunk_size: expected an integer >= 1, got {chunk_size!r}", field="chunk_size"
        )
    if not keep and path is None:
        raise InvalidInputError("keep: expected True when no path is given", field="keep")
    if path is not None:
        _pyarrow()  # fail before computing
    n = U.shape[0]
    n_chunks = math.ceil(n / chunk_size)
    bounds = [(i * chunk_size, min(n, (i + 1) * chunk_size)) for i in range(n_chunks)]
    stop = should_stop or (lambda: False)
    parts: dict[int, dict[str, Any]] = {}
    if executor == "local":
        for i, (a, b) in enumerate(bounds):
            if stop():
                raise Cancelled("the sweep was cancelled")
            parts[i] = sweep_chunk(problem, U[a:b], a, i)
            if progress is not None:
                progress(len(parts))
    elif _is_client(executor):
        parts = _on_dask(executor, problem, U, bounds, progress, stop)
    else:
        raise InvalidInputError(
            f"executor: expected 'local' or a dask.distributed.Client, got {executor!r}",
            field="executor",
        )
    ordered = [with_labels(problem, parts[i]) for i in range(n_chunks)]
    if path is not None:
        write_parquet(path, ordered, problem)
    rows = sum(len(p["design"]) for p in ordered)
    feasible = int(sum(int(p["feasible"].sum()) for p in ordered))
    return SweepResult(
        columns=_concat(ordered) if keep else None,
        path=None if path is None else str(path),
        rows=rows,
        chunks=n_chunks,
        designs=n,
        feasible=feasible,
    )


def _on_dask(client, problem, U, bounds, progress, stop) -> dict[int, dict[str, Any]]:
    """Chunks as Dask tasks; results kept by chunk index as they complete."""
    try:
        from dask.base import tokenize
        from distributed import as_completed
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise ImportError(
            "the Dask executor needs dask[distributed]: pip install 'seatopt[dask]'"
        ) from exc
    token = tokenize(problem, U)
    # The problem is sent to every worker once, not pickled into each task, and
    # the chunks go to the scheduler as one graph: the client and scheduler share
    # the workers' cores on a small machine, so their per-task work matters.
    [shared] = client.scatter([problem], broadcast=True, hash=False)
    keys = [f"seatopt-sweep-{token}-{i}" for i in range(len(bounds))]
    submitted = client.map(
        chunk_values,
        [shared] * len(bounds),
        [U[a:b] for a, b in bounds],
        key=keys,
        pure=False,
        retries=2,
    )
    futures = {fut: i for i, fut in enumerate(submitted)}
    parts: dict[int, dict[str, Any]] = {}
    try:
        ac = as_completed(list(futures), loop=client.loop)
        while len(parts) < len(futures):
            if stop():
                raise Cancelled("the sweep was cancelled")
            # Bounded wait, so a cancel is seen within a fraction of a second.
            batch = ac.next_batch(block=False)
            if not batch:
                if ac.is_empty():
                    break
                time.sleep(0.05)
                continue
            new = [fut for fut in batch if futures[fut] not in parts]
            for fut, values in zip(new, client.gather(new), strict=True):
                i = futures[fut]
                a, b = bounds[i]
                parts[i] = chunk_rows(problem, U[a:b], values, a, i)
            if new and progress is not None:
                progress(len(parts))
    finally:
        client.cancel([*futures, shared])
    missing = [i for i in range(len(bounds)) if i not in parts]
    if missing:
        raise RuntimeError(f"the sweep lost chunks {missing}")
    return parts

"""Measured experiments from CSV: runs x factors and one or more response columns.

A CSV table (format: [`optim.csvio`][optim.csvio]) with one row per run. The response
columns are those named by the caller; by default every column named ``y`` or ``y``
followed by digits (``y1``, ``y2``, ... any case: replicates), else the last column. Every
other column is a factor, in actual units; a unit in the header (``beam_length [m]``) is
kept as the factor's label and not converted. Example (an L4 with two replicates)::

    beam_length [m],wall_thickness [m],y1,y2
    0.004,0.002,1.92,1.95
    0.004,0.003,1.71,1.69
    0.0117,0.002,1.40,1.44
    0.0117,0.003,1.22,1.20

For a Taguchi analysis [`array_columns`][optim.doe.measured.array_columns] finds, for each
factor, the column of the orthogonal array whose levels its values follow (in the file's
run order, each distinct value one level).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from optim.csvio import Source, read_table
from optim.doe.designs import ORTHOGONAL_ARRAYS, orthogonal_array
from optim.errors import InvalidInputError

__all__ = ["MeasuredRuns", "read_runs", "array_columns"]

_REPLICATE = re.compile(r"^y\d*$", re.IGNORECASE)


@dataclass(frozen=True)
class MeasuredRuns:
    """Runs of an experiment and their measured responses.

    Attributes
    ----------
    factors : tuple of str
        Factor names, column order.
    units : tuple of str
        Each factor's unit label from the header ("" when none).
    runs : ndarray, shape (runs, factors)
        Factor values per run, actual units.
    responses : tuple of str
        Response column names.
    y : ndarray, shape (runs, responses)
        Measured responses, their own units.
    """

    factors: tuple[str, ...]
    units: tuple[str, ...]
    runs: np.ndarray
    responses: tuple[str, ...]
    y: np.ndarray


def read_runs(source: Source, *, responses: Sequence[str] | None = None) -> MeasuredRuns:
    """Read measured runs from CSV.

    Parameters
    ----------
    source : str, bytes or path-like
        A path, the CSV text (a ``str`` containing a line break) or its UTF-8 bytes.
    responses : sequence of str, optional
        Names of the response columns (default: the ``y``/``y<digits>`` columns, else the
        last column).

    Returns
    -------
    MeasuredRuns

    Raises
    ------
    InvalidInputError
        A named response column missing, no factor column left, or a cell that is not a
        finite number; ``field`` names the column (``responses`` for a missing name).
    """
    table = read_table(source, min_rows=2)
    if responses is not None:
        chosen = list(responses)
        missing = [r for r in chosen if r not in table.names]
        if not chosen or missing:
            raise InvalidInputError(
                f"responses: expected column names among {', '.join(table.names)}, got "
                f"{missing or chosen}",
                field="responses",
            )
    else:
        chosen = [n for n in table.names if _REPLICATE.match(n)] or [table.names[-1]]
    factors = [j for j, n in enumerate(table.names) if n not in chosen]
    if not factors:
        raise InvalidInputError(
            f"csv: expected factor columns besides the responses {', '.join(chosen)}, got none",
            field="csv",
        )
    picked = [table.names.index(r) for r in chosen]
    return MeasuredRuns(
        factors=tuple(table.names[j] for j in factors),
        units=tuple(table.units[j] or "" for j in factors),
        runs=table.data[:, factors],
        responses=tuple(chosen),
        y=table.data[:, picked],
    )


def array_columns(array: str, runs: MeasuredRuns) -> tuple[list[int], dict[str, list[float]]]:
    """The orthogonal-array column and level values of each factor of measured runs.

    A factor follows column ``c`` of the array when, run by run, each of its distinct
    values goes with one level of ``c`` and each level with one value.

    Parameters
    ----------
    array : str
        Array name (see [`orthogonal_array`][optim.doe.designs.orthogonal_array]).
    runs : MeasuredRuns
        The runs, in the array's run order.

    Returns
    -------
    columns : list of int
        0-based array column of each factor.
    levels : dict of str to list of float
        Each factor's value at level 0, 1, ... of its column.

    Raises
    ------
    InvalidInputError
        A run count other than the array's, or a factor whose values follow no column
        (``field`` is its name).
    """
    if array not in ORTHOGONAL_ARRAYS:
        raise InvalidInputError(
            f"array: expected one of {', '.join(ORTHOGONAL_ARRAYS)}, got {array!r}", field="array"
        )
    A = orthogonal_array(array)
    n = runs.runs.shape[0]
    if n != A.shape[0]:
        raise InvalidInputError(
            f"csv: expected {A.shape[0]} runs of {array} (one row each), got {n}", field="csv"
        )
    used: list[int] = []
    levels: dict[str, list[float]] = {}
    for j, name in enumerate(runs.factors):
        values, inverse = np.unique(runs.runs[:, j], return_inverse=True)
        found = None
        for c in range(A.shape[1]):
            if c in used or int(A[:, c].max()) + 1 != values.size:
                continue
            pairs = set(zip(inverse.tolist(), A[:, c].tolist(), strict=True))
            if len(pairs) == values.size:  # a bijection value <-> level
                found = c
                levels[name] = [float(values[v]) for v, _ in sorted(pairs, key=lambda p: p[1])]
                break
        if found is None:
            raise InvalidInputError(
                f"{name}: expected its {values.size} distinct values to follow a free column "
                f"of {array} in the file's run order, got none (list the runs in the array's "
                "order)",
                field=name,
            )
        used.append(found)
    return used, levels

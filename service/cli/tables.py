"""CSV files and tables of the command line: a small CSV reader (a header of names with
optional units, numbers below) and rich tables of a response's rows."""

from __future__ import annotations

import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from service.cli.common import CliError

__all__ = ["Csv", "read_csv", "print_table", "G"]

#: Standard gravity, m/s^2 (ISO 80000-3), for columns in g.
G = 9.80665

#: Multipliers from a header's unit to SI.
_TO_SI = {
    "": 1.0, "m/s^2": 1.0, "m/s2": 1.0, "m s^-2": 1.0, "g": G, "mg": G / 1000,
    "s": 1.0, "ms": 1e-3,
}  # fmt: skip

_HEADER = re.compile(r"^\s*([^\[\(]*?)\s*(?:[\[\(]\s*([^\]\)]*)\s*[\]\)])?\s*$")


@dataclass(frozen=True)
class Csv:
    """Columns of a CSV file: names (lower case, units stripped) and values in SI."""

    path: str
    names: list[str]
    columns: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0


def read_csv(path: str) -> Csv:
    """Read a CSV file: a header row of names with optional units (``z [m/s^2]``,
    ``z (g)``, ``time [s]``), then rows of numbers; ``#`` lines are comments.

    Values in g, mg and ms are converted to m/s^2 and s.
    """
    p = Path(path)
    if not p.is_file():
        raise CliError(f"CSV file {path!r} not found: give the path of an existing file")
    with p.open() as fh:
        header = ""
        for line in fh:
            if line.strip() and not line.lstrip().startswith("#"):
                header = line
                break
        if not header:
            raise CliError(f"{path}: empty CSV: expected a header row of column names")
        delimiter = ";" if header.count(";") > header.count(",") else ","
        names, scales = [], []
        for cell in header.strip().split(delimiter):
            m = _HEADER.match(cell.strip().strip('"'))
            name, unit = (m.group(1), m.group(2) or "") if m else (cell, "")
            unit = unit.strip().replace("²", "^2")
            if unit not in _TO_SI:
                raise CliError(
                    f"{path}: column {cell.strip()!r} has unit {unit!r}: use one of "
                    f"{', '.join(u for u in _TO_SI if u)} (or none for SI)"
                )
            names.append(name.strip().lower())
            scales.append(_TO_SI[unit])
        try:
            data = np.loadtxt(fh, delimiter=delimiter, comments="#", ndmin=2)
        except ValueError as exc:
            raise CliError(
                f"{path}: {str(exc).rstrip('.')}: every row below the header must hold "
                f"{len(names)} numbers"
            ) from None
    if data.size == 0:
        raise CliError(f"{path}: no rows below the header")
    if data.shape[1] != len(names):
        raise CliError(
            f"{path}: {data.shape[1]} values per row but {len(names)} names in the header: "
            "make them agree"
        )
    cols = {n: data[:, i] * s for i, (n, s) in enumerate(zip(names, scales, strict=True))}
    return Csv(path=str(path), names=names, columns=cols)


def _fmt(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def print_table(
    title: str, columns: Sequence[str], rows: Sequence[Sequence[Any]], file: Any = None
) -> None:
    """A rich table (plain text off a terminal) of ``rows``."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title=title)
    for c in columns:
        table.add_column(
            c, justify="right" if c not in ("source", "factor", "term", "axis") else "left"
        )
    for r in rows:
        table.add_row(*(_fmt(v) for v in r))
    Console(file=file or sys.stdout, width=max(100, Console().width)).print(table)

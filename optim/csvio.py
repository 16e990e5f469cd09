"""Numeric CSV tables with a header row that may carry units.

The common reader under [`optim.comfort.signals`][optim.comfort.signals] (accelerometer
records) and [`optim.doe.measured`][optim.doe.measured] (measured experiment responses).

Format
------
* Lines starting with ``#`` and blank lines are skipped; the first other line is the header.
* The separator is taken from the header: a comma, else a semicolon, else a tab. Numbers use a
  decimal point (``1.5``, ``-2e-3``); decimal commas are not read.
* A header cell is a column name with an optional unit in square brackets or parentheses:
  ``z [m/s^2]``, ``z (g)``, ``time [s]``; double quotes around any cell are removed. What a
  unit means is for the caller (this module only splits it off).
* Every data cell must be a finite number; an empty cell, a word, ``nan`` or ``inf`` is an
  [`InvalidInputError`][optim.errors.InvalidInputError] naming the column (its ``field``) and
  the line of the file (1-based, counting the header and skipped lines).

Parsing is numpy's (``numpy.loadtxt``, a C parser): about 1 s for 1,000,000 rows of four
columns on one core. Only when a file is refused are its lines walked in Python to name the
first bad cell.
"""

from __future__ import annotations

import io
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from optim.errors import InvalidInputError

__all__ = ["Table", "Source", "read_table", "split_header_cell"]

#: What the readers accept: a path (``str`` without a line break, or ``os.PathLike``),
#: the text of the file (``str`` with a line break), or its bytes (UTF-8, BOM allowed).
Source = str | bytes | os.PathLike

_CELL = re.compile(r"^(?P<name>.*?)\s*(?:\[(?P<b>[^\]]*)\]|\((?P<p>[^)]*)\))?\s*$")


@dataclass(frozen=True)
class Table:
    """A numeric table read from CSV.

    Attributes
    ----------
    names : tuple of str
        Column names as written (units removed, surrounding space and quotes removed).
    units : tuple of (str or None)
        Unit written in each column's header cell, or None.
    data : ndarray, shape (rows, columns)
        The values, float64, all finite.
    lines : ndarray of int, shape (rows,)
        1-based line of the file each row came from (for messages).
    """

    names: tuple[str, ...]
    units: tuple[str | None, ...]
    data: np.ndarray
    lines: np.ndarray

    def column(self, name: str) -> np.ndarray:
        """The values of column ``name`` (a view of :attr:`data`)."""
        return self.data[:, self.names.index(name)]

    def line(self, row: int) -> int:
        """The 1-based line of the file of 0-based data row ``row``."""
        return int(self.lines[row])


def split_header_cell(cell: str) -> tuple[str, str | None]:
    """A header cell's name and unit: ``"z [m/s^2]"`` -> ``("z", "m/s^2")``.

    Parameters
    ----------
    cell : str
        One header cell; a unit in ``[...]`` or ``(...)`` at its end.

    Returns
    -------
    name : str
    unit : str or None
        None when the cell has no bracketed unit.
    """
    cell = cell.strip().strip('"').strip("'").strip()
    m = _CELL.match(cell)
    if m is None:  # pragma: no cover - the pattern matches every string
        return cell, None
    unit = m.group("b") if m.group("b") is not None else m.group("p")
    return m.group("name").strip(), None if unit is None else unit.strip()


def _text(source: Source) -> str:
    if isinstance(source, bytes):
        try:
            return source.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise InvalidInputError(
                f"csv: expected UTF-8 text, got an undecodable byte at offset {exc.start}",
                field="csv",
            ) from None
    if isinstance(source, str) and ("\n" in source or "\r" in source):
        return source.removeprefix("\ufeff")
    path = Path(source)
    try:
        return path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InvalidInputError(f"csv: expected a readable file, got {path}", field="csv") from None
    except UnicodeDecodeError as exc:
        raise InvalidInputError(
            f"csv: expected UTF-8 text in {path}, got an undecodable byte at offset {exc.start}",
            field="csv",
        ) from None


def _first_bad(text: str, start: int, sep: str, names: tuple[str, ...]) -> InvalidInputError:
    """Walk the data lines to name the first cell numpy could not read."""
    k = len(names)
    for number, raw in enumerate(text.splitlines()[start:], start + 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cells = line.split(sep)
        if len(cells) != k:
            return InvalidInputError(
                f"line {number}: expected {k} values ({', '.join(names)}), got {len(cells)}",
                field=names[len(cells)] if len(cells) < k else "csv",
            )
        for name, cell in zip(names, cells, strict=True):
            cell = cell.strip().strip('"')
            try:
                v = float(cell)
            except ValueError:
                v = None
            if v is None or not np.isfinite(v):
                what = "an empty cell" if not cell else repr(cell)
                hint = " (decimal commas are not read: use a point)" if "," in cell else ""
                return InvalidInputError(
                    f"{name}: expected a finite number at line {number}, got {what}{hint}",
                    field=name,
                )
    return InvalidInputError("csv: expected numeric rows after the header", field="csv")


def read_table(source: Source, *, min_rows: int = 1) -> Table:
    """Read a numeric CSV table with a header row.

    Parameters
    ----------
    source : str, bytes or path-like
        A path, the CSV text (a ``str`` containing a line break) or its UTF-8 bytes.
    min_rows : int, optional
        Fewest data rows accepted.

    Returns
    -------
    Table

    Raises
    ------
    InvalidInputError
        No header, a repeated or empty column name, fewer than ``min_rows`` rows, a row
        with a different number of cells, or a cell that is not a finite number; the
        ``field`` is the column's name (``"csv"`` for the file as a whole).
    """
    text = _text(source)
    pos = 0
    header_line = 0
    header = ""
    while pos < len(text):
        end = text.find("\n", pos)
        end = len(text) if end < 0 else end
        header_line += 1
        line = text[pos:end].strip()
        pos = end + 1
        if line and not line.startswith("#"):
            header = line
            break
    if not header:
        raise InvalidInputError("csv: expected a header row of column names, got none", field="csv")
    sep = "," if "," in header else ";" if ";" in header else "\t" if "\t" in header else ","
    cells = [split_header_cell(c) for c in header.split(sep)]
    names = tuple(n for n, _ in cells)
    units = tuple(u for _, u in cells)
    for i, n in enumerate(names):
        if not n:
            raise InvalidInputError(
                f"csv: expected a name for every column, got none for column {i + 1}", field="csv"
            )
        if n in names[:i]:
            raise InvalidInputError(f"{n}: expected distinct column names, got {n} twice", field=n)
    body = text[pos:] if pos < len(text) else ""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": refused below
            data = np.loadtxt(
                io.StringIO(body),
                delimiter=None if sep == "\t" else sep,
                comments="#",
                quotechar='"',
                ndmin=2,
                dtype=np.float64,
            )
    except ValueError:
        raise _first_bad(text, header_line, sep, names) from None
    if data.size == 0:
        data = np.empty((0, len(names)))
    if data.shape[1] != len(names):
        raise _first_bad(text, header_line, sep, names)
    if not np.all(np.isfinite(data)):
        raise _first_bad(text, header_line, sep, names)
    if data.shape[0] < min_rows:
        raise InvalidInputError(
            f"csv: expected at least {min_rows} data rows, got {data.shape[0]}", field="csv"
        )
    lines = _data_lines(text, header_line, data.shape[0])
    return Table(names=names, units=units, data=data, lines=lines)


def _data_lines(text: str, header_line: int, rows: int) -> np.ndarray:
    """1-based file line of every data row: consecutive unless lines were skipped."""
    plain = header_line + 1 + np.arange(rows)
    tail = text.count("\n") + (0 if text.endswith("\n") else 1) - header_line
    if tail == rows:  # no blank or comment line among the data
        return plain
    out = []
    for number, raw in enumerate(text.splitlines()[header_line:], header_line + 1):
        s = raw.strip()
        if s and not s.startswith("#"):
            out.append(number)
    return np.asarray(out[:rows])

"""Accelerometer records from CSV: a time column or a sample rate, one or three axes.

A record is a CSV table (format: [`optim.csvio`][optim.csvio]) whose columns are

* optionally the time, named ``t`` or ``time`` (any case), unit ``s`` (default) or ``ms``;
  the samples must be uniformly spaced (each step within ``time_tolerance`` of the median
  step) and increasing; the sample rate is ``(n - 1) / (t[-1] - t[0])``;
* one or more accelerations named (any case) ``x``, ``y``, ``z`` (fore-and-aft, lateral,
  vertical; evaluated with the ISO 2631-1 axis weightings and k factors), or ``signal``
  (one acceleration weighted as the caller says) with optionally ``base_signal`` (the seat
  base, for SEAT).

Units of an acceleration, written in the header (``z [m/s^2]``, ``z (g)``) or given to
[`read_signals`][optim.comfort.signals.read_signals] for columns without one, are one of
[`ACCELERATION_UNITS`][optim.comfort.signals.ACCELERATION_UNITS]: ``m/s^2`` (also written
``m/s2``, ``m/s²``, ``m s^-2``, ``m*s^-2``, ``m·s^-2``, ``ms^-2``) or standard gravity ``g``
(also ``g0``, ``gn``, ``g_n``) or ``mg`` (a thousandth of it), spaces ignored and in any
case, converted with
[`STANDARD_GRAVITY`][optim.comfort.signals.STANDARD_GRAVITY] = 9.80665 m/s^2 (ISO 80000-3).
Any other unit, or an acceleration with no unit at all, is refused with an
[`InvalidInputError`][optim.errors.InvalidInputError] naming the column.

Example::

    t [s],x [m/s^2],y [m/s^2],z [m/s^2]
    0.000,0.012,-0.031,9.812
    0.001,0.015,-0.027,9.797
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np

from optim.csvio import Source, Table, read_table
from optim.errors import InvalidInputError

__all__ = [
    "STANDARD_GRAVITY",
    "ACCELERATION_UNITS",
    "TIME_UNITS",
    "TIME_NAMES",
    "CHANNELS",
    "Signals",
    "read_signals",
    "signals_csv",
]

#: Standard acceleration of gravity g_n, m/s^2 (ISO 80000-3, CGPM 1901).
STANDARD_GRAVITY = 9.80665

#: Accepted acceleration units (compared without spaces, in any case) and their factor to m/s^2.
ACCELERATION_UNITS: dict[str, float] = {
    **dict.fromkeys(("m/s^2", "m/s2", "m/s²", "ms^-2", "m*s^-2", "m·s^-2"), 1.0),
    **dict.fromkeys(("g", "g0", "gn", "g_n"), STANDARD_GRAVITY),
    "mg": STANDARD_GRAVITY / 1000,
}

#: Accepted time units and their factor to s.
TIME_UNITS: dict[str, float] = {"s": 1.0, "ms": 1e-3}

#: Names of the time column (compared in lower case).
TIME_NAMES = ("t", "time")

#: Names of the acceleration columns (compared in lower case).
CHANNELS = ("x", "y", "z", "signal", "base_signal")


@dataclass(frozen=True)
class Signals:
    """An accelerometer record in SI units.

    Attributes
    ----------
    sample_rate : float
        Sample rate, Hz (from the time column, or as given).
    channels : dict of str to ndarray
        Acceleration of each column present (keys from :data:`CHANNELS`, in file order),
        m/s^2, float64.
    units : dict of str to str
        The unit each acceleration was read in, as accepted (e.g. ``"g"``).
    time : ndarray or None
        The time column, s, when the record has one.
    """

    sample_rate: float
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    time: np.ndarray | None = None

    @property
    def samples(self) -> int:
        """Samples per channel."""
        return int(next(iter(self.channels.values())).size)


def _factor(name: str, unit: str | None, default: str | None) -> tuple[float, str]:
    given = unit if unit is not None else default
    if given is None:
        raise InvalidInputError(
            f"{name}: expected a unit in the header, e.g. '{name} [m/s^2]' or '{name} [g]', "
            "or a default unit, got none",
            field=name,
        )
    key = given.replace(" ", "").lower()
    if key not in ACCELERATION_UNITS:
        raise InvalidInputError(
            f"{name}: expected an acceleration unit m/s^2 or g (accepted spellings: "
            f"{', '.join(ACCELERATION_UNITS)}), got {given!r}",
            field=name,
        )
    return ACCELERATION_UNITS[key], given


def _sample_rate(t: np.ndarray, name: str, table: Table, tolerance: float) -> float:
    if t.size < 2:
        raise InvalidInputError(f"{name}: expected at least 2 samples, got {t.size}", field=name)
    dt = np.diff(t)
    if not np.all(dt > 0):
        i = int(np.argmax(dt <= 0)) + 1
        raise InvalidInputError(
            f"{name}: expected increasing times, got {t[i]:.9g} s at line {table.line(i)} "
            f"after {t[i - 1]:.9g} s",
            field=name,
        )
    step = float(np.median(dt))
    off = np.abs(dt - step) > tolerance * step
    if off.any():
        i = int(np.argmax(off))
        raise InvalidInputError(
            f"{name}: expected uniform sampling (every step within {tolerance:.3g} of the "
            f"median step {step:.6g} s), got a step of {dt[i]:.6g} s from line "
            f"{table.line(i)} to line {table.line(i + 1)}",
            field=name,
        )
    mean = (t[-1] - t[0]) / (t.size - 1)
    return float(1.0 / mean)


def read_signals(
    source: Source,
    *,
    sample_rate: float | None = None,
    units: str | None = None,
    time_tolerance: float = 0.01,
) -> Signals:
    """Read an accelerometer record from CSV.

    Parameters
    ----------
    source : str, bytes or path-like
        A path, the CSV text (a ``str`` containing a line break) or its UTF-8 bytes.
    sample_rate : float, optional
        Sample rate, Hz; required without a time column. With one it must agree with
        the times within ``time_tolerance``.
    units : str, optional
        Unit of the accelerations whose header cell has none (one of
        :data:`ACCELERATION_UNITS`); a unit in the header wins.
    time_tolerance : float, optional
        Largest relative deviation of a time step from the median step, dimensionless.

    Returns
    -------
    Signals
        The accelerations in m/s^2 and the sample rate in Hz.

    Raises
    ------
    InvalidInputError
        A column that is not a time or an acceleration of :data:`CHANNELS`, a unit not
        accepted, a cell that is not a finite number, non-uniform or decreasing times,
        no time column and no ``sample_rate``, or a ``sample_rate`` contradicting the
        times; ``field`` names the column (or ``sample_rate``, or ``csv`` for the file).
    """
    if sample_rate is not None and not (np.isfinite(sample_rate) and sample_rate > 0):
        raise InvalidInputError(
            f"sample_rate: expected a positive sample rate in Hz, got {sample_rate}",
            field="sample_rate",
        )
    if not (np.isfinite(time_tolerance) and 0 < time_tolerance < 1):
        raise InvalidInputError(
            f"time_tolerance: expected a value in (0, 1), got {time_tolerance}",
            field="time_tolerance",
        )
    if units is not None and units.replace(" ", "").lower() not in ACCELERATION_UNITS:
        raise InvalidInputError(
            f"units: expected an acceleration unit m/s^2 or g (accepted spellings: "
            f"{', '.join(ACCELERATION_UNITS)}), got {units!r}",
            field="units",
        )
    table = read_table(source, min_rows=2)
    time_col = None
    channels: dict[str, np.ndarray] = {}
    read_units: dict[str, str] = {}
    for j, (name, unit) in enumerate(zip(table.names, table.units, strict=True)):
        key = name.lower()
        if key in TIME_NAMES:
            if time_col is not None:
                raise InvalidInputError(
                    f"{name}: expected one time column, got {table.names[time_col]} and {name}",
                    field=name,
                )
            if unit is not None and unit.strip() not in TIME_UNITS:
                raise InvalidInputError(
                    f"{name}: expected a time unit {' or '.join(TIME_UNITS)}, got {unit!r}",
                    field=name,
                )
            time_col = j
        elif key in CHANNELS:
            if key in channels:
                raise InvalidInputError(
                    f"{name}: expected each axis once, got {key} twice", field=name
                )
            factor, accepted = _factor(name, unit, units)
            col = table.data[:, j]
            channels[key] = col * factor if factor != 1.0 else col.copy()
            read_units[key] = accepted
        else:
            raise InvalidInputError(
                f"{name}: expected a column named t or time (s), or x, y, z, signal or "
                f"base_signal (accelerations), got {name!r}",
                field=name,
            )
    if not channels:
        raise InvalidInputError(
            "csv: expected an acceleration column (x, y, z or signal), got none", field="csv"
        )
    if "base_signal" in channels and "signal" not in channels:
        raise InvalidInputError("base_signal: expected with a `signal` column", field="base_signal")
    if "signal" in channels and set(channels) & {"x", "y", "z"}:
        raise InvalidInputError(
            "signal: expected either a `signal` column or x, y, z columns, got both",
            field="signal",
        )
    time = None
    if time_col is not None:
        name = table.names[time_col]
        unit = table.units[time_col]
        time = table.data[:, time_col] * TIME_UNITS[(unit or "s").strip()]
        fs = _sample_rate(time, name, table, time_tolerance)
        if sample_rate is not None and abs(sample_rate - fs) > time_tolerance * fs:
            raise InvalidInputError(
                f"sample_rate: expected the time column's {fs:.6g} Hz (or no sample_rate), "
                f"got {sample_rate:g} Hz",
                field="sample_rate",
            )
    elif sample_rate is None:
        raise InvalidInputError(
            "sample_rate: expected a time column (t or time) or a sample rate in Hz, got neither",
            field="sample_rate",
        )
    else:
        fs = float(sample_rate)
    return Signals(sample_rate=fs, channels=channels, units=read_units, time=time)


def signals_csv(
    channels: dict[str, np.ndarray],
    sample_rate: float,
    *,
    time: bool = True,
    unit: str = "m/s^2",
    digits: int = 6,
) -> str:
    """Write a record in the format :func:`read_signals` reads.

    Parameters
    ----------
    channels : dict of str to array_like
        Accelerations by column name (:data:`CHANNELS`), m/s^2, equal lengths.
    sample_rate : float
        Sample rate, Hz.
    time : bool, optional
        Write a time column ``t [s]`` first.
    unit : str, optional
        Unit to write the accelerations in (one of :data:`ACCELERATION_UNITS`).
    digits : int, optional
        Significant digits of each acceleration.

    Returns
    -------
    str
        The CSV text.
    """
    factor = ACCELERATION_UNITS[unit.replace(" ", "").lower()]
    cols = [np.asarray(v, dtype=float) / factor for v in channels.values()]
    header = [f"{k} [{unit}]" for k in channels]
    fmt = [f"%.{digits}g"] * len(cols)
    if time:
        n = cols[0].size
        cols.insert(0, np.arange(n) / sample_rate)
        header.insert(0, "t [s]")
        fmt.insert(0, "%.9g")
    out = io.StringIO()
    np.savetxt(
        out, np.column_stack(cols), fmt=fmt, delimiter=",", header=",".join(header), comments=""
    )
    return out.getvalue()

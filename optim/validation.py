"""Small validation helpers shared by the frozen parameter objects."""

from __future__ import annotations

import math

from optim.errors import InvalidInputError

__all__ = ["check_finite", "check_positive", "check_nonnegative", "check_range"]


def check_finite(name: str, value: float) -> float:
    """Return ``float(value)`` or raise if it is not a finite real number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInputError(
            f"{name}: expected a real number, got {value!r}", field=name
        ) from None
    if not math.isfinite(v):
        raise InvalidInputError(f"{name}: expected a finite number, got {v}", field=name)
    return v


def check_positive(name: str, value: float) -> float:
    """Return ``value`` if finite and > 0, else raise naming the bound."""
    v = check_finite(name, value)
    if v <= 0.0:
        raise InvalidInputError(f"{name}: expected > 0, got {v}", field=name)
    return v


def check_nonnegative(name: str, value: float) -> float:
    """Return ``value`` if finite and >= 0, else raise naming the bound."""
    v = check_finite(name, value)
    if v < 0.0:
        raise InvalidInputError(f"{name}: expected >= 0, got {v}", field=name)
    return v


def check_range(
    name: str,
    value: float,
    low: float,
    high: float,
    *,
    open_low: bool = False,
    open_high: bool = False,
) -> float:
    """Return ``value`` if finite and inside the interval, else raise."""
    v = check_finite(name, value)
    lo_ok = v > low if open_low else v >= low
    hi_ok = v < high if open_high else v <= high
    if not (lo_ok and hi_ok):
        lb = "(" if open_low else "["
        rb = ")" if open_high else "]"
        raise InvalidInputError(
            f"{name}: expected a value in {lb}{low}, {high}{rb}, got {v}", field=name
        )
    return v

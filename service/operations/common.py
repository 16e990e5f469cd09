"""What the operations share: request types, optim error fields mapped to request paths,
and the design and parameter inputs.

``optim`` errors name ``optim``'s own fields (``isolator``, ``y``,
``beam_length.high``); :func:`field_paths` maps them to paths into the request
(``design``, ``responses``, ``factors.0.high``) and keeps the internal name in
the message."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator

import numpy as np

import optim
from service.schemas.common import DesignIn

__all__ = [
    "Progress",
    "StopCheck",
    "field_paths",
    "under",
    "design_of",
    "resolve",
    "finite",
    "check_stop",
    "finite_or_none",
]

Progress = Callable[[int], None]


StopCheck = Callable[[], bool]


@contextlib.contextmanager
def field_paths(mapper: Callable[[str | None], str]) -> Iterator[None]:
    """Re-raise an InvalidInputError with its field mapped to a request path."""
    try:
        yield
    except optim.InvalidInputError as exc:
        raise type(exc)(str(exc), field=mapper(exc.field)) from None


def under(prefix: str, names: tuple[str, ...] | list[str]) -> Callable[[str | None], str]:
    """``name`` -> ``prefix.name`` for known names, else ``prefix``."""

    def f(field: str | None) -> str:
        field = field or ""
        if field.startswith(prefix + "."):
            field = field[len(prefix) + 1 :]
        head = field.split(".")[0]
        return f"{prefix}.{head}" if head in names else prefix

    return f


def design_of(d: DesignIn | None) -> optim.Design | None:
    if d is None:
        return None
    with field_paths(under("design", optim.DESIGN_VARIABLES)):
        return optim.Design(**d.model_dump())


def resolve(preset: str, design: DesignIn | None, parameters=None) -> optim.SystemParameters:
    """Parameters of a preset, a design on it, or explicit parameters; an error names
    ``design`` (or ``parameters``) with optim's internal name in the message."""
    d = design_of(design)
    where = "parameters" if parameters is not None else "design" if design else "preset"
    names = (
        tuple(type(parameters).model_fields) if parameters is not None else optim.DESIGN_VARIABLES
    )
    with field_paths(
        lambda f: (
            "parameters" if f == "parameters" and design is not None else under(where, names)(f)
        )
    ):
        return optim.resolve_parameters(
            preset,
            design=d,
            parameters=optim.SystemParameters(**parameters.model_dump())
            if parameters is not None
            else None,
        )


def finite(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


def check_stop(should_stop: StopCheck | None, message: str) -> None:
    if should_stop is not None and should_stop():
        raise optim.Cancelled(message)


def finite_or_none(v):
    return None if v is None or not np.isfinite(v) else float(v)

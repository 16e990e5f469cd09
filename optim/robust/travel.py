"""Dynamic travel of the seat suspension and the cushion from the road PSD.

Two relative displacements limit a seat:

* the seat-suspension travel ``z1 - z6`` (seat over the vehicle floor),
  which must stay inside the suspension's stroke;
* the cushion compression: in series coupling the cushion spans the seat
  ``z1`` and the massless interface node ``zc``; force balance at ``zc``,
  ``s_c (z1 - zc) = s_2 (zc - z2)`` with ``s = k + j w c``, gives
  ``z1 - zc = s_2 (z1 - z2) / (s_c + s_2)``; in parallel coupling the
  cushion and tissue are one element and its compression is ``z1 - z2``.

Their transfer functions from the road, [`travel_ratios`][optim.robust.travel.travel_ratios], are
written once for any complex arithmetic (numpy or the CasADi pairs of
[`optim.physics.tree`][optim.physics.tree]). For a stationary Gaussian road of one-sided
displacement PSD ``Gq(f)`` ([`optim.comfort.road.temporal_psd`][optim.comfort.road.temporal_psd])
the r.m.s. of a relative displacement with transfer ``H`` is

    sigma^2 = int |H(f)|^2 Gq(f) df

over the road's band (ISO 8608 0.011-2.83 cycles/m at the speed, capped at 80 Hz like the comfort
integral), by the trapezoidal rule on the comfort objective's own grid
([`optim.problem.objectives.Objective.quadrature`][optim.problem.objectives.Objective.quadrature]).
A Gaussian travel exceeds ``3 sigma`` 0.27 % of the time: the design rule is ``3 sigma <= stroke /
2`` (the travel is measured from the static equilibrium, which sits mid-stroke)."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from optim.comfort.road import temporal_psd
from optim.physics.model import DOF_NAMES, FLOOR_DOF, SystemParameters
from optim.physics.response import response_arrays
from optim.problem.objectives import Objective

__all__ = ["travel_ratios", "travel_weights", "travel_rms", "TRAVEL_NAMES"]

#: The two relative displacements, in the order [`travel_ratios`][optim.robust.travel.travel_ratios]
#: returns them.
TRAVEL_NAMES: tuple[str, ...] = ("suspension", "cushion")

_SEAT, _PELVIS = DOF_NAMES.index("seat"), DOF_NAMES.index("pelvis")


def travel_ratios(
    z: Sequence[Any], P: Mapping[str, Any], w: Any, coupling: str, make: Callable[[Any, Any], Any]
) -> tuple[Any, Any]:
    """``(Z1 - Z6) / Z0`` and the cushion compression over ``Z0``.

    Parameters
    ----------
    z : sequence
        ``Z_i / Z0`` of DOFs 1..7 ([`optim.physics.tree.ratios`][optim.physics.tree.ratios]).
    P : mapping
        The model parameters (numbers, arrays or symbols).
    w : angular frequency, rad/s
    coupling : {"series", "parallel"}
    make : callable
        ``make(re, im)`` of the arithmetic in use.
    """
    minus = make(-1.0 + 0.0 * w, 0.0 * w)
    seat, pelvis = z[_SEAT], z[_PELVIS]
    rel = seat + minus * z[FLOOR_DOF]
    d12 = seat + minus * pelvis
    if coupling == "series":
        s2 = make(P["k2"] + 0.0 * w, w * P["c2"])
        sc = make(P["k2c"] + 0.0 * w, w * P["c2c"])
        return rel, s2 * d12 / (s2 + sc)
    return rel, d12


def travel_weights(
    objective: Objective, f: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (Hz) and weights ``d`` with ``sigma^2 = sum d |H|^2``.

    On the comfort objective's grid (its road band at its speed), or on a
    given increasing grid ``f`` (zero outside the band): trapezoidal
    weights ([`trapezoid_on`][optim.problem.objectives.Objective.trapezoid_on]) times the
    road displacement PSD of its class and speed.
    """
    f = objective.quadrature()[0] if f is None else np.asarray(f, dtype=float)
    tw = objective.trapezoid_on(f)
    d = np.zeros(f.size)
    m = tw > 0
    d[m] = tw[m] * temporal_psd(f[m], objective.speed, objective.road_class)
    return f, d


def travel_rms(
    params: SystemParameters | Sequence[SystemParameters],
    road_class: str = "C",
    speed: float = 20.0,
    *,
    grid_points: int = 400,
) -> np.ndarray:
    """R.m.s. suspension travel and cushion compression on a road, m.

    Parameters
    ----------
    params : SystemParameters or sequence of them
    road_class : {"A", ..., "H"}
    speed : float, m/s
    grid_points : int
        At least 400 (the comfort integral's grid).

    Returns
    -------
    ndarray, shape (2,) or (B, 2)
        ``[suspension, cushion]`` r.m.s. relative displacements, m.

    Examples
    --------
    >>> from optim.physics.presets import get_preset
    >>> s = travel_rms(get_preset("literature").parameters, "C", 20.0)
    >>> bool(s[0] > 0 and s[1] > 0)
    True
    """
    single = isinstance(params, SystemParameters)
    batch = [params] if isinstance(params, SystemParameters) else list(params)
    obj = Objective(
        kind="weighted_rms", road_class=road_class, speed=speed, grid_points=grid_points
    )
    f, d = travel_weights(obj)
    P = {n: np.array([getattr(p, n) for p in batch]) for n in SystemParameters.numeric_fields()}
    coupling = batch[0].coupling
    z = response_arrays(P, f, coupling)
    w = 2 * np.pi * f[None, :]
    cols = {k: v[:, None] for k, v in P.items()}
    rel, comp = travel_ratios(
        [z[:, i] for i in range(7)], cols, w, coupling, lambda re, im: re + 1j * im
    )
    out = np.stack([np.sqrt(np.abs(rel) ** 2 @ d), np.sqrt(np.abs(comp) ** 2 @ d)], axis=1)
    return out[0] if single else out

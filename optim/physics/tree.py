"""The tree recursion of the 7-DOF model, written once for any arithmetic.

The model hangs from the road as a tree. Bottom-up, each body's free dynamic
stiffness ``D = -w^2 m + sum(children's stiffness)`` meets its link's
complex stiffness ``s = k + j w c``; the child's motion relative to its
parent is ``r = s / (s + D)`` and it adds ``D r`` at the parent. A DOF's
transmissibility is the product of the ratios on its path from the road.

[`ratios`][optim.physics.tree.ratios] takes a ``make(re, im)`` factory, so the same code runs on
numpy complex arrays (the service path) and on [`Cx`][optim.physics.tree.Cx] pairs of CasADi
expressions (the NLP's exact derivatives).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Cx", "ratios"]


@dataclass(frozen=True, slots=True)
class Cx:
    """A complex number as a (real, imaginary) pair of any real arithmetic."""

    re: Any
    im: Any

    def __add__(self, o: Cx) -> Cx:
        return Cx(self.re + o.re, self.im + o.im)

    def __mul__(self, o: Cx) -> Cx:
        return Cx(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)

    def __truediv__(self, o: Cx) -> Cx:
        den = o.re * o.re + o.im * o.im
        return Cx((self.re * o.re + self.im * o.im) / den, (self.im * o.re - self.re * o.im) / den)

    def abs2(self) -> Any:
        """``|z|^2``."""
        return self.re * self.re + self.im * self.im


def ratios(
    P: Mapping[str, Any], w: Any, coupling: str, make: Callable[[Any, Any], Any]
) -> list[Any]:
    """``Z_i / Z0`` for DOFs 1..7.

    Parameters
    ----------
    P : mapping
        Parameter name -> value (numbers, arrays or symbols).
    w : angular frequency, rad/s (broadcastable against ``P``'s values).
    coupling : {"series", "parallel"}
    make : callable
        ``make(re, im)`` builds a complex value of the arithmetic in use.
    """
    w2 = w * w

    def link(k: str, c: str) -> Any:
        return make(P[k], w * P[c])

    def free(m: str, children: Any = None) -> Any:
        d = make(-w2 * P[m], 0.0 * w)
        return d if children is None else d + children

    def hang(s: Any, D: Any) -> tuple[Any, Any]:
        r = s / (s + D)
        return r, D * r

    r4, S4 = hang(link("k4", "c4"), free("m4"))
    r5, S5 = hang(link("k5", "c5"), free("m5"))
    r3, S3 = hang(link("k3", "c3"), free("m3", S4 + S5))
    D2 = free("m2", S3)
    if coupling == "series":
        r2, S2 = hang(link("k2", "c2"), D2)
        rc, S12 = hang(link("k2c", "c2c"), S2)  # the massless interface node
        r12 = rc * r2
    else:
        r12, S12 = hang(make(P["k2"] + P["k2c"], w * (P["c2"] + P["c2c"])), D2)
    r1, S1 = hang(link("k1", "c1"), free("m1", S12))
    r6, S6 = hang(link("k6", "c6"), free("m6", S1))
    r7, _ = hang(link("k7", "c7"), free("m7", S6))
    z6 = r7 * r6
    z1 = z6 * r1
    z3 = z1 * r12 * r3
    return [z1, z1 * r12, z3, z3 * r4, z3 * r5, z6, r7]

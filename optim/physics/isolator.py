"""Double-diamond quasi-zero-stiffness isolator: geometry -> seat k1, c1.

The study's Appendix A equations are not public; this module implements a
reconstruction consistent with its text (six isolators in parallel, 20 kg
each, bar length ``l_d``, horizontal spring ``k``, assembly angle ``theta``).

Mechanics
---------
One isolator is two rhombi stacked in series. Each rhombus is four hinged
rigid bars of length ``l_d``; a horizontal linear spring of stiffness ``k``
joins its two lateral vertices and is unstretched as assembled. ``theta`` is
the angle between the two bars meeting at a lateral (spring) vertex, so the
bar inclination to the horizontal is ``alpha0 = theta / 2``.

With ``h = 2 l_d sin(alpha)`` (height) and ``w = 2 l_d cos(alpha)`` (width),
a vertical compression ``x = h0 - h`` stretches the spring by ``w - w0`` and
virtual work gives the vertical force and tangent stiffness of one rhombus::

    F(x) = k (w - w0) h / w
    K(x) = k [ (h / w)^2 - (w - w0) 4 l_d^2 / w^3 ],   K(0) = k tan^2(alpha0)

``K`` falls to zero at the force maximum (the quasi-zero-stiffness point).
Since ``(w - w0) 4 l_d^2 / w^3 = (cos a - cos a0) / cos^3 a``, ``K = 0`` has the
closed form ``cos^3(a_qzs) = cos(a0)``; beyond it the rhombus snaps through.
Two rhombi in series give per isolator ``K_iso = K / 2`` and a deflection
``2 x``; the seat has ``k1 = n K_iso``.

Damping is an assumption beyond the study: a linear viscous damper ``c_h``
acts in parallel with each horizontal spring and is reflected through the
same kinematics (velocity ratio ``dw/dx = h / w``), so one rhombus has
``c = c_h (h / w)^2``, one isolator ``c_h (h/w)^2 / 2`` and the seat
``c1 = n c_h (h / w)^2 / 2``. This is the standard treatment of horizontal
dampers in scissor / X-shaped seat suspensions (Sun, Jing et al., "Analysis
of a quasi-zero-stiffness X-shaped structure", Mech. Syst. Signal Process.,
2014; Le & Ahn, J. Sound Vib., 2011).

Check (study-model reconstruction): ``l_d = 0.02 m``, ``k = 50 kN/m``,
``theta = 100 deg`` under 20 kg gives ``F_max = 257.8 N``, ``x = 4.46 mm`` per
rhombus and ``k1 = 73.08 kN/m`` for six isolators.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from optim.errors import InfeasibleDesignError
from optim.numerics import NUMPY
from optim.validation import check_positive, check_range

__all__ = [
    "STANDARD_GRAVITY",
    "DoubleDiamondIsolator",
    "IsolatorEquilibrium",
    "rhombus_force",
    "rhombus_stiffness",
    "qzs_angle",
    "suspension_stiffness_damping",
    "equilibrium_angles",
]

#: Standard acceleration of gravity, m/s^2 (ISO 80000-3).
STANDARD_GRAVITY = 9.80665


def rhombus_force(alpha, alpha0, bar_length, spring_stiffness, xp=NUMPY):
    """Vertical force of one rhombus at bar inclination ``alpha``, N.

    ``F = 2 k l_d (cos a - cos a0) tan a`` (numpy or CasADi via ``xp``).
    """
    return 2.0 * spring_stiffness * bar_length * (xp.cos(alpha) - xp.cos(alpha0)) * xp.tan(alpha)


def rhombus_stiffness(alpha, alpha0, spring_stiffness, xp=NUMPY):
    """Tangent vertical stiffness of one rhombus, N/m.

    ``K = k (cos a0 - cos^3 a) / cos^3 a``.
    """
    c3 = xp.cos(alpha) ** 3
    return spring_stiffness * (xp.cos(alpha0) - c3) / c3


def qzs_angle(alpha0, xp=NUMPY):
    """Bar inclination at the quasi-zero-stiffness point, rad: ``acos(cos(a0)^(1/3))``."""
    return xp.acos(xp.cbrt(xp.cos(alpha0)))


def suspension_stiffness_damping(
    alpha, alpha0, spring_stiffness, horizontal_damping, count, xp=NUMPY
):
    """Seat suspension stiffness k1 (N/m) and damping c1 (N s/m) of ``count``
    isolators at bar inclination ``alpha`` (numpy or CasADi via ``xp``).

    Two rhombi in series per isolator: ``K_iso = K / 2`` and ``c_iso = c_h tan^2(alpha) / 2``;
    ``count`` isolators in parallel. The one definition used by
    [`DoubleDiamondIsolator.equilibrium`][optim.physics.isolator.DoubleDiamondIsolator.equilibrium],
    [`optim.physics.design.Design.parameters`][optim.physics.design.Design.parameters] and the NLP.
    """
    k1 = count * rhombus_stiffness(alpha, alpha0, spring_stiffness, xp) / 2.0
    c1 = count * horizontal_damping * xp.tan(alpha) ** 2 / 2.0
    return k1, c1


def equilibrium_angles(load, alpha0, bar_length, spring_stiffness):
    """Bar inclination at static equilibrium on the stable branch, rad, for
    arrays of isolators (numpy, broadcast): NaN where ``load`` reaches the
    peak force (snap-through).

    Vectorised bisection on ``F(alpha) = load`` over ``[alpha_qzs, alpha0]`` (``F`` falls
    monotonically from its peak at ``alpha_qzs`` to 0 at ``alpha0``); 60 halvings shrink the bracket
    below 1e-18 rad, so this agrees with
    [`DoubleDiamondIsolator.equilibrium_angle`][optim.physics.isolator.DoubleDiamondIsolator.equilibrium_angle]
    to rounding."""
    a0, load, ld, k = (
        np.asarray(v, dtype=float)
        for v in np.broadcast_arrays(alpha0, load, bar_length, spring_stiffness)
    )
    with np.errstate(invalid="ignore", over="ignore"):
        lo = qzs_angle(a0)
        hi = a0.copy()
        f_max = rhombus_force(lo, a0, ld, k)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            above = rhombus_force(mid, a0, ld, k) > load
            lo = np.where(above, mid, lo)
            hi = np.where(above, hi, mid)
    alpha = np.where(load <= 0.0, a0, 0.5 * (lo + hi))
    return np.where((load < f_max) & np.isfinite(f_max), alpha, np.nan)


@dataclass(frozen=True, slots=True, kw_only=True)
class IsolatorEquilibrium:
    """Static equilibrium of one isolator under its share of the load.

    Attributes
    ----------
    status : str
        ``"stable"`` when the load is carried on the stiffening-free stable
        branch, ``"snap-through"`` when it exceeds the peak force.
    load : float, N
        Vertical force on one isolator.
    force_max : float, N
        Peak force of one rhombus (the quasi-zero-stiffness point).
    compression : float, m
        Compression of one rhombus at equilibrium (NaN if snap-through).
    compression_qzs : float, m
        Compression of one rhombus at the quasi-zero-stiffness point.
    deflection : float, m
        Static deflection of one isolator (two rhombi), ``2 * compression``.
    stiffness : float, N/m
        Tangent stiffness of one isolator at equilibrium.
    damping : float, N s/m
        Equivalent vertical viscous damping of one isolator.
    load_margin : float
        ``1 - load / force_max``: the fraction of the peak force left.
    """

    status: str
    load: float
    force_max: float
    compression: float
    compression_qzs: float
    deflection: float
    stiffness: float
    damping: float
    load_margin: float

    @property
    def stable(self) -> bool:
        """True when the isolator carries its load without snapping through."""
        return self.status == "stable"


@dataclass(frozen=True, slots=True, kw_only=True)
class DoubleDiamondIsolator:
    """Geometry and material of one double-diamond isolator.

    Parameters
    ----------
    bar_length : float, m
        Length ``l_d`` of each of the eight hinged bars.
    spring_stiffness : float, N/m
        Stiffness ``k`` of the horizontal spring of each rhombus.
    theta_deg : float, degrees
        Assembly angle ``theta`` between the two bars at a lateral vertex,
        in (0, 180).
    horizontal_damping : float, N s/m
        Viscous damper ``c_h`` in parallel with each horizontal spring
        (an assumption beyond the study; default 500 N s/m gives the seat
        suspension a damping ratio near 0.2 at the study's run-1 design).
    count : int
        Number of isolators in parallel under the seat (the study: 6).

    Raises
    ------
    InvalidInputError
        If a value is non-finite or outside its bound.

    Examples
    --------
    >>> iso = DoubleDiamondIsolator(bar_length=0.02, spring_stiffness=5e4,
    ...                             theta_deg=100.0)
    >>> round(iso.seat_stiffness_damping(120.0)[0])
    73080
    """

    bar_length: float
    spring_stiffness: float
    theta_deg: float
    horizontal_damping: float = 500.0
    count: int = 6

    def __post_init__(self) -> None:
        check_positive("bar_length", self.bar_length)
        check_positive("spring_stiffness", self.spring_stiffness)
        check_range("theta_deg", self.theta_deg, 0.0, 180.0, open_low=True, open_high=True)
        check_positive("horizontal_damping", self.horizontal_damping)
        if not isinstance(self.count, int) or self.count < 1:
            raise InfeasibleDesignError(
                f"count: expected an integer >= 1, got {self.count!r}", field="count"
            )

    # -- kinematics of one rhombus, as a function of the bar inclination ----
    @property
    def alpha0(self) -> float:
        """Bar inclination to the horizontal as assembled, rad."""
        return math.radians(self.theta_deg) / 2.0

    def _force(self, alpha: float) -> float:
        return float(rhombus_force(alpha, self.alpha0, self.bar_length, self.spring_stiffness))

    def _stiffness(self, alpha: float) -> float:
        return float(rhombus_stiffness(alpha, self.alpha0, self.spring_stiffness))

    def _alpha_qzs(self) -> float:
        return float(qzs_angle(self.alpha0))

    def equilibrium_angle(self, load: float) -> float:
        """Bar inclination at static equilibrium on the stable branch, rad
        (NaN when ``load`` is at or above the peak force)."""
        a_qzs = self._alpha_qzs()
        if load >= self._force(a_qzs):
            return float("nan")
        if load <= 0.0:
            return self.alpha0
        return brentq(lambda a: self._force(a) - load, a_qzs, self.alpha0, xtol=1e-15, rtol=1e-14)

    def force(self, compression: float) -> float:
        """Vertical force of one rhombus at a compression, N.

        Parameters
        ----------
        compression : float, m
            Compression ``x = h0 - h`` of one rhombus, ``0 <= x < h0``.
        """
        h0 = 2 * self.bar_length * math.sin(self.alpha0)
        check_range("compression", compression, 0.0, h0, open_high=True)
        alpha = math.asin((h0 - compression) / (2 * self.bar_length))
        return self._force(alpha)

    def equilibrium(self, load: float) -> IsolatorEquilibrium:
        """Static equilibrium of one isolator under a vertical force.

        Parameters
        ----------
        load : float, N
            Force carried by this isolator.

        Returns
        -------
        IsolatorEquilibrium
            With ``status == "snap-through"`` (and NaN compression,
            stiffness and damping) when ``load`` exceeds the peak force.
        """
        load = check_positive("load", load)
        ld = self.bar_length
        h0 = 2 * ld * math.sin(self.alpha0)
        a_qzs = self._alpha_qzs()
        f_max = self._force(a_qzs)
        x_qzs = h0 - 2 * ld * math.sin(a_qzs)
        if not f_max > 0.0:  # degenerate geometry (e.g. underflow): carries nothing
            f_max = 0.0
        margin = 1.0 - load / f_max if f_max > 0 else -math.inf
        if load >= f_max:
            nan = float("nan")
            return IsolatorEquilibrium(
                status="snap-through",
                load=load,
                force_max=f_max,
                compression=nan,
                compression_qzs=x_qzs,
                deflection=nan,
                stiffness=nan,
                damping=nan,
                load_margin=margin,
            )
        alpha = self.equilibrium_angle(load)
        x = h0 - 2 * ld * math.sin(alpha)
        k_iso, c_iso = suspension_stiffness_damping(
            alpha, self.alpha0, self.spring_stiffness, self.horizontal_damping, 1
        )
        return IsolatorEquilibrium(
            status="stable",
            load=load,
            force_max=f_max,
            compression=x,
            compression_qzs=x_qzs,
            deflection=2 * x,
            stiffness=float(k_iso),
            damping=float(c_iso),
            load_margin=margin,
        )

    def seat_stiffness_damping(self, supported_mass: float) -> tuple[float, float]:
        """Seat suspension stiffness k1 and damping c1 of all isolators.

        Parameters
        ----------
        supported_mass : float, kg
            Total mass the isolators carry, shared equally (study: 120 kg).

        Returns
        -------
        k1 : float, N/m
        c1 : float, N s/m

        Raises
        ------
        InfeasibleDesignError
            If the isolators snap through under the load.
        """
        supported_mass = check_positive("supported_mass", supported_mass)
        eq = self.equilibrium(supported_mass * STANDARD_GRAVITY / self.count)
        if not eq.stable:
            raise InfeasibleDesignError(
                f"isolator snaps through: expected a load per isolator below the "
                f"peak force {eq.force_max:.1f} N, got {eq.load:.1f} N "
                f"(l_d={self.bar_length} m, k={self.spring_stiffness} N/m, "
                f"theta={self.theta_deg} deg)",
                field="isolator",
            )
        return self.count * eq.stiffness, self.count * eq.damping

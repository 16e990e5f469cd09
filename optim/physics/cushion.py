"""Re-entrant honeycomb cushion: cell geometry -> k2c, c2c.

The study's Eqs. (3)-(4) (from Guo et al. 2023) are not public. This module
uses the established cell-wall bending model of Gibson & Ashby (*Cellular
Solids*, 2nd ed., 1997, sec. 4.3) as extended to re-entrant cells by
Masters & Evans (*Compos. Struct.* 35, 1996, 403-422), with the mapping of the
study's parameters stated below. Everything beyond the study is an
assumption and every constant is a parameter.

Geometry mapping
----------------
The cushion is loaded vertically (direction 2).

* ``l = m`` (``beam_length``): the two inclined walls of the cell, equal, of
  length ``l`` at the re-entrant angle ``phi`` (negative: pointing inward).
* ``d`` (``vertical_length``): the vertical connection walls, the Gibson-Ashby
  ``h``, parallel to the load.
* ``L`` (``horizontal_length``): a horizontal connector between neighbouring
  cells at the vertical walls. It is loaded axially only and taken rigid, so
  it widens the cell's horizontal period from ``2 l cos(phi)`` to
  ``2 l cos(phi) + L`` without bending.
* ``t`` (``wall_thickness``): in-plane thickness of every wall; the
  out-of-plane depth cancels.

Inclined walls bend as guided cantilevers (Euler-Bernoulli). Under a vertical
stress the force per inclined wall is ``sigma (l cos(phi) + L/2) b`` and the
homogenised properties are::

    E2 / Es = (t/l)^3 (d/l + sin phi) / (cos^2 phi (cos phi + L / (2 l)))
    nu21    = (d/l + sin phi) sin phi / (cos phi (cos phi + L / (2 l)))

which reduce to Gibson-Ashby's ``E2/Es = (t/l)^3 (h/l + sin phi)/cos^3 phi``
and ``nu21 = (h/l + sin phi) sin phi / cos^2 phi`` at ``L = 0``. ``nu21`` is
negative (auxetic) for ``phi < 0``. Walls of the same cell do not intersect
while ``d/l + 2 sin phi > 0``.

Cushion stiffness and damping: ``k2c = E2 A / H`` for a loaded contact area
``A`` and cushion height ``H``; the cell's loss factor ``eta`` is taken as
the material's (the study's assumption) and converted to an equivalent
viscous damper at a reference frequency, ``c2c = eta k2c / omega_ref``.

Default material: a flexible TPU for FDM printing, Shore 85A, with a
tensile modulus of 12 MPa (NinjaTek NinjaFlex technical data sheet) and a
loss factor of 0.1 (order of magnitude for TPU elastomers at low frequency;
study-model sec. 5). The contact area 0.04 m^2 and height 0.05 m are
assumptions for a car seat pan under the ischial region.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from optim.errors import InfeasibleDesignError
from optim.numerics import NUMPY
from optim.validation import check_positive, check_range

__all__ = [
    "HoneycombCushion",
    "CushionProperties",
    "cell_modulus_ratio",
    "cell_poisson_ratio",
    "cushion_stiffness_damping",
]


def cell_modulus_ratio(l, d, L, t, phi, xp=NUMPY):
    """``E2 / Es`` of the re-entrant cell (numpy or CasADi via ``xp``)."""
    c, s = xp.cos(phi), xp.sin(phi)
    return (t / l) ** 3 * (d / l + s) / (c**2 * (c + L / (2.0 * l)))


def cell_poisson_ratio(l, d, L, phi, xp=NUMPY):
    """``nu21`` of the re-entrant cell (negative for ``phi < 0``)."""
    c, s = xp.cos(phi), xp.sin(phi)
    return (d / l + s) * s / (c * (c + L / (2.0 * l)))


def cushion_stiffness_damping(l, d, L, t, material, xp=NUMPY):
    """Cushion stiffness k2c (N/m) and damping c2c (N s/m) of a cell geometry
    (numpy or CasADi via ``xp``).

    ``k2c = Es (E2/Es) A / H`` and ``c2c = eta k2c / (2 pi f_ref)``, with the material constants
    (``reentrant_angle_deg``, ``solid_modulus``, ``contact_area``, ``height``, ``loss_factor``,
    ``reference_frequency_hz``) read from ``material``, a
    [`HoneycombCushion`][optim.physics.cushion.HoneycombCushion]. The one definition used by
    [`HoneycombCushion.properties`][optim.physics.cushion.HoneycombCushion.properties], the design
    constraints and the NLP."""
    phi = math.radians(material.reentrant_angle_deg)
    k2c = (
        material.solid_modulus
        * cell_modulus_ratio(l, d, L, t, phi, xp)
        * material.contact_area
        / material.height
    )
    c2c = material.loss_factor * k2c / (2.0 * math.pi * material.reference_frequency_hz)
    return k2c, c2c


@dataclass(frozen=True, slots=True, kw_only=True)
class CushionProperties:
    """Homogenised properties of a honeycomb cushion.

    Attributes
    ----------
    modulus : float, Pa
        Effective Young's modulus E2 along the load.
    poisson_ratio : float
        nu21 (negative for a re-entrant cell).
    stiffness : float, N/m
        Cushion stiffness k2c.
    damping : float, N s/m
        Equivalent viscous damping c2c.
    """

    modulus: float
    poisson_ratio: float
    stiffness: float
    damping: float


@dataclass(frozen=True, slots=True, kw_only=True)
class HoneycombCushion:
    """Re-entrant honeycomb cushion: cell geometry and material.

    Parameters
    ----------
    beam_length : float, m
        Inclined wall length ``l = m``.
    vertical_length : float, m
        Vertical connection wall length ``d``.
    horizontal_length : float, m
        Horizontal connector length ``L`` (>= 0).
    wall_thickness : float, m
        Wall thickness ``t``.
    reentrant_angle_deg : float, degrees
        Angle ``phi`` of the inclined walls to the horizontal, in (-90, 90);
        negative for a re-entrant cell. Default -5 deg keeps every cell of
        the study's design space free of intersecting walls.
    solid_modulus : float, Pa
        Young's modulus of the printed material (default 12 MPa, TPU 85A).
    loss_factor : float
        Loss factor ``eta`` of the material (default 0.1).
    contact_area : float, m^2
        Loaded area of the cushion (default 0.04).
    height : float, m
        Cushion height (default 0.05).
    reference_frequency_hz : float, Hz
        Frequency at which the hysteretic loss factor is matched by the
        viscous damper (default 4 Hz, the study's target).

    Raises
    ------
    InvalidInputError
        If a value is non-finite or outside its bound.
    InfeasibleDesignError
        If the walls of a cell intersect (``d/l + 2 sin phi <= 0``).

    Examples
    --------
    >>> c = HoneycombCushion(beam_length=0.004, vertical_length=0.001347,
    ...                      horizontal_length=0.002222, wall_thickness=0.002)
    >>> c.properties().poisson_ratio < 0
    True
    """

    beam_length: float
    vertical_length: float
    horizontal_length: float
    wall_thickness: float
    reentrant_angle_deg: float = -5.0
    solid_modulus: float = 12.0e6
    loss_factor: float = 0.1
    contact_area: float = 0.04
    height: float = 0.05
    reference_frequency_hz: float = 4.0

    def __post_init__(self) -> None:
        check_positive("beam_length", self.beam_length)
        check_positive("vertical_length", self.vertical_length)
        check_range("horizontal_length", self.horizontal_length, 0.0, math.inf)
        check_positive("wall_thickness", self.wall_thickness)
        check_range(
            "reentrant_angle_deg",
            self.reentrant_angle_deg,
            -90.0,
            90.0,
            open_low=True,
            open_high=True,
        )
        check_positive("solid_modulus", self.solid_modulus)
        check_positive("loss_factor", self.loss_factor)
        check_positive("contact_area", self.contact_area)
        check_positive("height", self.height)
        check_positive("reference_frequency_hz", self.reference_frequency_hz)
        gap = self.wall_gap_ratio
        if gap <= 0.0:
            raise InfeasibleDesignError(
                "honeycomb walls intersect: expected d/l + 2 sin(phi) > 0, got "
                f"{gap:.4g} (d={self.vertical_length} m, l={self.beam_length} m, "
                f"phi={self.reentrant_angle_deg} deg)",
                field="vertical_length",
            )

    @property
    def wall_gap_ratio(self) -> float:
        """``d/l + 2 sin(phi)``: clearance between a cell's re-entrant vertices
        relative to ``l``; positive when the walls do not intersect."""
        phi = math.radians(self.reentrant_angle_deg)
        return self.vertical_length / self.beam_length + 2.0 * math.sin(phi)

    def properties(self) -> CushionProperties:
        """Effective modulus, Poisson's ratio, k2c and c2c.

        Returns
        -------
        CushionProperties
        """
        l, d, L, t = (
            self.beam_length,
            self.vertical_length,
            self.horizontal_length,
            self.wall_thickness,
        )
        phi = math.radians(self.reentrant_angle_deg)
        k2c, c2c = cushion_stiffness_damping(l, d, L, t, self)
        return CushionProperties(
            modulus=self.solid_modulus * float(cell_modulus_ratio(l, d, L, t, phi)),
            poisson_ratio=float(cell_poisson_ratio(l, d, L, phi)),
            stiffness=float(k2c),
            damping=float(c2c),
        )

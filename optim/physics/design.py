"""The seven structural design variables and their mapping to the model.

A [`Design`][optim.physics.design.Design] holds the study's seven structural parameters: the
honeycomb cushion cell (``l = m``, ``d``, ``L``, ``t``) and the
double-diamond isolator (``l_d``, ``k``, ``theta``). A [`Preset`][optim.physics.design.Preset]
supplies everything else: the vehicle and human parameters, the seat mass,
the cushion material and the isolator damper. ``Design.parameters(preset)``
replaces k1, c1 (isolator model) and k2c, c2c (cushion model) in the
preset's parameters, as the study does.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, get_args

from optim.numerics import NUMPY
from optim.physics.cushion import HoneycombCushion, cushion_stiffness_damping
from optim.physics.isolator import (
    STANDARD_GRAVITY,
    DoubleDiamondIsolator,
    suspension_stiffness_damping,
)
from optim.physics.model import SystemParameters
from optim.validation import check_positive, check_range

__all__ = [
    "DesignVariable",
    "DESIGN_VARIABLES",
    "DESIGN_SYMBOLS",
    "Design",
    "Preset",
    "TAGUCHI_RUN1",
    "component_parameters",
]

#: Name of a design variable.
DesignVariable = Literal[
    "beam_length",
    "vertical_length",
    "horizontal_length",
    "wall_thickness",
    "bar_length",
    "spring_stiffness",
    "theta_deg",
]
#: Names of the seven design variables, in the study's order.
DESIGN_VARIABLES: tuple[str, ...] = get_args(DesignVariable)

#: The study's symbols for the design variables.
DESIGN_SYMBOLS: dict[str, str] = {
    "beam_length": "l=m",
    "vertical_length": "d",
    "horizontal_length": "L",
    "wall_thickness": "t",
    "bar_length": "l_d",
    "spring_stiffness": "k",
    "theta_deg": "theta",
}


@dataclass(frozen=True, slots=True, kw_only=True)
class Design:
    """A cushion + seat-suspension design.

    Parameters
    ----------
    beam_length : float, m
        Honeycomb inclined beam length ``l = m``.
    vertical_length : float, m
        Honeycomb vertical connection length ``d``.
    horizontal_length : float, m
        Honeycomb horizontal connection length ``L``.
    wall_thickness : float, m
        Honeycomb wall thickness ``t``.
    bar_length : float, m
        Isolator bar length ``l_d``.
    spring_stiffness : float, N/m
        Isolator horizontal spring stiffness ``k``.
    theta_deg : float, degrees
        Isolator assembly angle ``theta``, in (0, 180).

    Examples
    --------
    >>> from optim.physics.presets import get_preset
    >>> p = TAGUCHI_RUN1.parameters(get_preset("literature"))
    >>> round(p.k1)
    73080
    """

    beam_length: float
    vertical_length: float
    horizontal_length: float
    wall_thickness: float
    bar_length: float
    spring_stiffness: float
    theta_deg: float

    def __post_init__(self) -> None:
        # Lengths up to 1 m and springs up to 1e9 N/m: far beyond any seat,
        # and small enough that the component formulas cannot overflow.
        for name in DESIGN_VARIABLES:
            v = getattr(self, name)
            if name == "horizontal_length":
                check_range(name, v, 0.0, 1.0)
            elif name == "theta_deg":
                check_range(name, v, 0.0, 180.0, open_low=True, open_high=True)
            elif name == "spring_stiffness":
                check_range(name, check_positive(name, v), 1e-6, 1e9)
            else:
                check_range(name, check_positive(name, v), 1e-6, 1.0)

    def as_dict(self) -> dict[str, float]:
        """The seven variables as a dict."""
        return {n: getattr(self, n) for n in DESIGN_VARIABLES}

    def replace(self, **changes: float) -> Design:
        """A validated copy with some variables changed."""
        return dataclasses.replace(self, **changes)

    def cushion(self, preset: Preset) -> HoneycombCushion:
        """The cushion model of this design with the preset's material."""
        return dataclasses.replace(
            preset.cushion,
            beam_length=self.beam_length,
            vertical_length=self.vertical_length,
            horizontal_length=self.horizontal_length,
            wall_thickness=self.wall_thickness,
        )

    def isolator(self, preset: Preset) -> DoubleDiamondIsolator:
        """The isolator model of this design with the preset's damper."""
        return dataclasses.replace(
            preset.isolator,
            bar_length=self.bar_length,
            spring_stiffness=self.spring_stiffness,
            theta_deg=self.theta_deg,
        )

    def parameters(self, preset: Preset) -> SystemParameters:
        """The 7-DOF parameters of this design on a preset.

        Raises
        ------
        InfeasibleDesignError
            If the honeycomb walls intersect or the isolators snap through
            under ``preset.supported_mass``.
        """
        self.cushion(preset)  # validates the cell (walls apart)
        iso = self.isolator(preset)
        alpha = iso.equilibrium_angle(preset.supported_mass * STANDARD_GRAVITY / iso.count)
        if not math.isfinite(alpha):
            iso.seat_stiffness_damping(preset.supported_mass)  # raises, with the numbers
        comp = component_parameters(self.as_dict(), alpha, preset)
        return preset.parameters.replace(**{n: float(v) for n, v in comp.items()})


def component_parameters(
    x: Mapping[str, Any], alpha: Any, preset: Preset, xp: Any = NUMPY
) -> dict[str, Any]:
    """k1, c1 (isolators) and k2c, c2c (cushion) of a design, any arithmetic.

    The one definition of the design -> model mapping:
    [`Design.parameters`][optim.physics.design.Design.parameters] calls it with numbers, the
    screening of [`optim.problem.design_problem`][optim.problem.design_problem] with numpy arrays
    and [`optim.solvers.nlp`][optim.solvers.nlp] with CasADi symbols.

    Parameters
    ----------
    x : mapping
        The seven design variables (numbers, arrays or symbols).
    alpha : number, array or symbol, rad
        Isolator bar inclination at static equilibrium.
    preset : Preset
        Supplies the cushion material and the isolator damper and count.
    xp : namespace
        [`optim.numerics.NUMPY`][optim.numerics.NUMPY] or the CasADi namespace.
    """
    iso = preset.isolator
    k1, c1 = suspension_stiffness_damping(
        alpha,
        x["theta_deg"] * (math.pi / 360.0),
        x["spring_stiffness"],
        iso.horizontal_damping,
        iso.count,
        xp,
    )
    k2c, c2c = cushion_stiffness_damping(
        x["beam_length"],
        x["vertical_length"],
        x["horizontal_length"],
        x["wall_thickness"],
        preset.cushion,
        xp,
    )
    return {"k1": k1, "c1": c1, "k2c": k2c, "c2c": c2c}


#: The study's Taguchi run 1 (its best run and the `literature` baseline).
TAGUCHI_RUN1 = Design(
    beam_length=0.004,
    vertical_length=0.001347,
    horizontal_length=0.002222,
    wall_thickness=0.002,
    bar_length=0.02,
    spring_stiffness=50_000.0,
    theta_deg=100.0,
)


@dataclass(frozen=True, slots=True, kw_only=True)
class Preset:
    """Baseline parameters and component constants, with provenance.

    Parameters
    ----------
    name : str
    parameters : SystemParameters
        The full 7-DOF parameter set of the preset's baseline design.
    design : Design
        The baseline design from which k1, c1, k2c, c2c were computed.
    cushion : HoneycombCushion
        Cushion material and geometry constants (its cell geometry is
        replaced by a design's).
    isolator : DoubleDiamondIsolator
        Isolator constants (damper, count); geometry replaced by a design's.
    supported_mass : float, kg
        Mass carried by the isolators (the study: 120 kg, 20 kg each).
    provenance : str
        Where every value comes from.
    """

    name: str
    parameters: SystemParameters
    design: Design
    cushion: HoneycombCushion
    isolator: DoubleDiamondIsolator
    supported_mass: float
    provenance: str

"""A catalogue of design problems with independently checked optima.

The problems the optimality benchmark (``bench/optimum.py``) and the golden
tests run on both presets: the study's 4 Hz objective with only what the
model needs and with every design constraint, the 0.5-20 Hz band peak, the
8-hour exposure A(8) on a class C road at 20 m/s, the band peak over the
cushion variables only, and the 1-8 Hz band peak over the isolator
variables only.
"""

from __future__ import annotations

from optim.physics.design import Preset
from optim.problem.constraints import ConstraintSettings
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective

__all__ = ["CUSHION_VARIABLES", "ISOLATOR_VARIABLES", "catalogue"]

#: The honeycomb cell's variables.
CUSHION_VARIABLES = ("beam_length", "vertical_length", "horizontal_length", "wall_thickness")
#: The double-diamond isolator's variables.
ISOLATOR_VARIABLES = ("bar_length", "spring_stiffness", "theta_deg")


def catalogue(preset: Preset) -> dict[str, DesignProblem]:
    """The catalogue's problems on a preset, by label.

    Examples
    --------
    >>> from optim.physics.presets import get_preset
    >>> list(catalogue(get_preset("literature")))[:2]
    ['4 Hz, bounds only', '4 Hz, constrained']
    """
    loose = ConstraintSettings.model_validity_only()
    band = Objective(kind="band_peak")
    return {
        "4 Hz, bounds only": DesignProblem(preset=preset, settings=loose),
        "4 Hz, constrained": DesignProblem(preset=preset),
        "band peak, constrained": DesignProblem(preset=preset, objective=band),
        "A(8), constrained": DesignProblem(preset=preset, objective=Objective(kind="a8")),
        "cushion band peak": DesignProblem(preset=preset, free=CUSHION_VARIABLES, objective=band),
        "isolator band peak 1-8 Hz": DesignProblem(
            preset=preset,
            free=ISOLATOR_VARIABLES,
            objective=Objective(kind="band_peak", band_hz=(1.0, 8.0)),
        ),
    }

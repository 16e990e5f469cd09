"""seatopt's library: the 7-DOF seat-occupant-vehicle model and its tools.

``optim`` never imports FastAPI or pydantic; ``service`` is the HTTP and
command-line skin over it.
"""

from importlib import metadata as _metadata

from optim.comfort.exposure import evaluate_axes, health_guidance, vibration_total_value
from optim.comfort.metrics import (
    ComfortMetrics,
    comfort_metrics,
    estimated_vdv,
    gaussian_vdv,
    weight_signal,
    weighting,
)
from optim.comfort.ride import RideComfort, ride_comfort, simulate_ride
from optim.comfort.road import ROAD_CLASSES, road_profile
from optim.doe.designs import DesignSpace, Factor, box_behnken, central_composite, orthogonal_array
from optim.doe.rsm import ResponseSurface
from optim.doe.taguchi import analyse as taguchi_analysis
from optim.errors import (
    Cancelled,
    InfeasibleDesignError,
    InvalidInputError,
    SeatoptError,
    SeatoptWarning,
    SolverError,
)
from optim.physics.calibrate import IdentificationResult, calibrate_to_study, identify
from optim.physics.cushion import CushionProperties, HoneycombCushion
from optim.physics.design import DESIGN_SYMBOLS, DESIGN_VARIABLES, TAGUCHI_RUN1, Design, Preset
from optim.physics.evaluate import Evaluation, evaluate, resolve_parameters
from optim.physics.isolator import DoubleDiamondIsolator, IsolatorEquilibrium
from optim.physics.model import (
    DOF_NAMES,
    Matrices,
    StateSpace,
    SystemParameters,
    assemble,
    state_space,
)
from optim.physics.presets import PRESET_NAMES, apply_fit, get_preset
from optim.physics.response import (
    FrequencyResponse,
    Modes,
    Peak,
    band_peak,
    find_peaks,
    frequency_grid,
    frequency_response,
    frequency_response_direct,
    modes,
    transmissibility,
    value_at,
)
from optim.physics.timedomain import TimeResponse, half_sine_bump, simulate, sine_input
from optim.problem.constraints import DEFAULT_BOUNDS, ConstraintRow, ConstraintSettings
from optim.problem.design_problem import DesignProblem
from optim.problem.objectives import Objective
from optim.problem.result import SolveResult
from optim.robust.nlp import solve_robust_nlp
from optim.robust.population import (
    BodyMassDistribution,
    Population,
    default_population,
    occupant_preset,
)
from optim.robust.problem import Assessment, RobustProblem, TravelSettings, assess, robust_problem
from optim.robust.scenarios import DEFAULT_MIX, Scenario, ScenarioMix
from optim.solvers.dispatch import METHODS, optimise

try:  # one version source: the installed distribution's metadata (pyproject.toml)
    __version__ = _metadata.version("seatopt")
except _metadata.PackageNotFoundError:  # pragma: no cover - running from an uninstalled tree
    __version__ = "0+unknown"

__all__ = [
    "Cancelled",
    "CushionProperties",
    "DESIGN_SYMBOLS",
    "DESIGN_VARIABLES",
    "DOF_NAMES",
    "Design",
    "DoubleDiamondIsolator",
    "Evaluation",
    "FrequencyResponse",
    "HoneycombCushion",
    "IdentificationResult",
    "InfeasibleDesignError",
    "InvalidInputError",
    "IsolatorEquilibrium",
    "Matrices",
    "Modes",
    "PRESET_NAMES",
    "Peak",
    "Preset",
    "SeatoptError",
    "SeatoptWarning",
    "SolverError",
    "StateSpace",
    "SystemParameters",
    "TAGUCHI_RUN1",
    "TimeResponse",
    "apply_fit",
    "assemble",
    "band_peak",
    "calibrate_to_study",
    "evaluate",
    "find_peaks",
    "frequency_grid",
    "frequency_response",
    "frequency_response_direct",
    "get_preset",
    "half_sine_bump",
    "identify",
    "modes",
    "resolve_parameters",
    "simulate",
    "sine_input",
    "state_space",
    "transmissibility",
    "value_at",
    "__version__",
    "ComfortMetrics",
    "comfort_metrics",
    "weight_signal",
    "weighting",
    "estimated_vdv",
    "gaussian_vdv",
    "evaluate_axes",
    "health_guidance",
    "vibration_total_value",
    "box_behnken",
    "DEFAULT_BOUNDS",
    "ConstraintRow",
    "ConstraintSettings",
    "DesignSpace",
    "Factor",
    "central_composite",
    "orthogonal_array",
    "Objective",
    "METHODS",
    "optimise",
    "DesignProblem",
    "SolveResult",
    "RideComfort",
    "ride_comfort",
    "simulate_ride",
    "ROAD_CLASSES",
    "road_profile",
    "ResponseSurface",
    "taguchi_analysis",
    "BodyMassDistribution",
    "Population",
    "default_population",
    "occupant_preset",
    "DEFAULT_MIX",
    "Scenario",
    "ScenarioMix",
    "Assessment",
    "RobustProblem",
    "TravelSettings",
    "assess",
    "robust_problem",
    "solve_robust_nlp",
]

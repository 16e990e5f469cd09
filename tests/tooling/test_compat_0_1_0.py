"""What 0.1.0 offered still works after the layout change (issue 17, acceptance 4).

The spec's paths and operation ids are checked in
``tests/service/api/test_registry.py`` and jobs stored by 0.1.0 in
``tests/service/jobs/test_service_job_store.py``; here: the library's public face
and the command line's commands.
"""

from __future__ import annotations

import click
import pytest

import optim
from service.cli.main import build_parser

#: ``optim.__all__`` of 0.1.0.
ALL_0_1_0 = (
    "Assessment BodyMassDistribution Cancelled ComfortMetrics ConstraintRow "
    "ConstraintSettings CushionProperties DEFAULT_BOUNDS DEFAULT_MIX DESIGN_SYMBOLS "
    "DESIGN_VARIABLES DOF_NAMES Design DesignProblem DesignSpace DoubleDiamondIsolator "
    "Evaluation Factor FrequencyResponse HoneycombCushion IdentificationResult "
    "InfeasibleDesignError InvalidInputError IsolatorEquilibrium METHODS Matrices Modes "
    "Objective PRESET_NAMES Peak Population Preset ROAD_CLASSES ResponseSurface RideComfort "
    "RobustProblem Scenario ScenarioMix SeatoptError SeatoptWarning SolveResult SolverError "
    "StateSpace SystemParameters TAGUCHI_RUN1 TimeResponse TravelSettings __version__ "
    "apply_fit assemble assess band_peak box_behnken calibrate_to_study central_composite "
    "comfort_metrics default_population estimated_vdv evaluate evaluate_axes find_peaks "
    "frequency_grid frequency_response frequency_response_direct gaussian_vdv get_preset "
    "half_sine_bump health_guidance identify modes occupant_preset optimise "
    "orthogonal_array resolve_parameters ride_comfort road_profile robust_problem simulate "
    "simulate_ride sine_input solve_robust_nlp state_space taguchi_analysis transmissibility "
    "value_at vibration_total_value weight_signal weighting"
).split()

#: The commands of 0.1.0's ``seatopt`` (and the subcommands of ``jobs``).
COMMANDS_0_1_0 = {
    "evaluate", "optimise", "study", "calibrate", "simulate", "serve", "jobs", "openapi",
    "robust", "pareto", "sweep",
}  # fmt: skip
JOBS_COMMANDS_0_1_0 = {"submit", "get", "watch", "cancel", "list"}


def test_the_public_face_of_0_1_0_is_all_there():
    assert set(ALL_0_1_0) <= set(optim.__all__)
    for name in ALL_0_1_0:
        assert getattr(optim, name) is not None, name


def _subcommands(group: click.Group) -> dict[str, click.Command]:
    return dict(group.commands)


def test_the_commands_of_0_1_0_are_all_there():
    commands = _subcommands(build_parser().command)
    assert COMMANDS_0_1_0 <= set(commands)
    jobs = commands["jobs"]
    assert isinstance(jobs, click.Group)
    assert JOBS_COMMANDS_0_1_0 <= set(_subcommands(jobs))


@pytest.mark.parametrize(
    "argv",
    [
        ["evaluate", "--preset", "literature"],
        ["study", "--output-dir", ""],
        ["optimise", "--method", "ga", "--generations", "2"],
        ["jobs", "submit", "optimise", "{}"],
        ["jobs", "list"],
        ["openapi", "--output", "spec.json"],
    ],
)
def test_command_lines_of_0_1_0_parse(argv):
    assert callable(build_parser().parse_args(argv).func)

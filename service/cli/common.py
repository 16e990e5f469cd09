"""What the commands share: the progress bar, the type of the subcommand registry, and
the robust problem's arguments (``robust``, ``pareto`` and ``sweep``)."""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Iterator

import optim
from optim.problem.constraints import ConstraintSettings
from optim.problem.objectives import OBJECTIVE_KINDS, Objective
from optim.robust.nlp import ROBUST_SCREENING
from optim.robust.population import DEFAULT_DISTRIBUTION, BodyMassDistribution, default_population
from optim.robust.problem import MEASURES, RobustProblem, TravelSettings, robust_problem
from optim.robust.scenarios import DEFAULT_MIX, Scenario, ScenarioMix

__all__ = ["Subparsers", "progress_bar", "add_robust_arguments", "robust_problem_from_args"]

#: What ``ArgumentParser.add_subparsers`` returns; each command module adds its parsers to it.
Subparsers = argparse._SubParsersAction


@contextlib.contextmanager
def progress_bar(title: str, total: int | None = None) -> Iterator[Callable[[int], None] | None]:
    """A progress bar on a terminal (alive-progress, pymoo's own), nothing otherwise."""
    if not sys.stderr.isatty():
        yield None
        return
    from alive_progress import alive_bar

    with alive_bar(total, title=title, file=sys.stderr, enrich_print=False) as bar:
        yield lambda _n: bar()


def _scenario(text: str) -> tuple[str, float, float, float]:
    parts = text.split(":")
    if len(parts) != 4:
        raise argparse.ArgumentTypeError(
            f"expected CLASS:SPEED:HOURS:WEIGHT (e.g. C:15:8:0.2), got {text!r}"
        )
    try:
        return parts[0], float(parts[1]), float(parts[2]), float(parts[3])
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers in {text!r}") from None


def robust_problem_from_args(args: argparse.Namespace) -> RobustProblem:
    """The robust problem of the arguments :func:`add_robust_arguments` adds."""
    preset = optim.get_preset(args.preset)
    dist = DEFAULT_DISTRIBUTION
    if args.mass_range:
        dist = BodyMassDistribution(low=args.mass_range[0], high=args.mass_range[1])
    population = default_population(
        args.points, distribution=dist, seat_fraction=args.seat_fraction
    )
    scenarios = (
        ScenarioMix(
            tuple(
                Scenario(road_class=c, speed=v, daily_duration=h * 3600, weight=w)
                for c, v, h, w in args.scenario
            )
        )
        if args.scenario
        else DEFAULT_MIX
    )
    free = tuple(args.free.split(",")) if args.free else optim.DESIGN_VARIABLES
    return robust_problem(
        preset,
        objective=Objective(kind=args.objective),
        population=population,
        scenarios=scenarios,
        measure=args.measure,
        free=free,
        travel=TravelSettings(suspension_stroke=args.stroke, cushion_stroke=args.cushion_stroke),
        settings=ConstraintSettings(),
    )


def add_robust_arguments(p: argparse.ArgumentParser) -> None:
    """The robust problem's arguments, the seed, the solvers' budgets and ``--json``."""
    p.add_argument("--preset", default="study-calibrated", choices=optim.PRESET_NAMES)
    p.add_argument("--objective", default="a8", choices=OBJECTIVE_KINDS)
    p.add_argument(
        "--measure",
        default="worst",
        choices=MEASURES,
        help="worst case over occupants x scenarios, or the expectation",
    )
    p.add_argument(
        "--points",
        type=int,
        default=8,
        help="Gauss nodes of the body-mass law (plus its two extremes)",
    )
    p.add_argument(
        "--mass-range",
        type=float,
        nargs=2,
        metavar=("LOW", "HIGH"),
        help="body-mass range, kg (default NHANES P5 woman to P95 man, 49.6-128.6)",
    )
    p.add_argument(
        "--seat-fraction", type=float, default=0.75, help="fraction of body mass on the seat pan"
    )
    p.add_argument(
        "--scenario",
        type=_scenario,
        action="append",
        metavar="C:V:H:W",
        help="road class, speed m/s, daily hours, weight; repeatable (default "
        "A:30:8:0.5, B:20:8:0.3, C:15:8:0.2)",
    )
    p.add_argument(
        "--stroke",
        type=float,
        default=0.03,
        help="suspension dynamic stroke, m (3 sigma within half of it)",
    )
    p.add_argument(
        "--cushion-stroke", type=float, default=0.025, help="cushion dynamic compression range, m"
    )
    p.add_argument("--free", default="", help="comma-separated design variables")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--basins", type=int, default=3, help="screened starts")
    p.add_argument(
        "--screening",
        type=int,
        default=ROBUST_SCREENING,
        help="designs screened by the global phase",
    )
    p.add_argument("--generations", type=int, default=40, help="GA / NSGA-II generations")
    p.add_argument("--pop-size", type=int, default=40, help="GA / NSGA-II population")
    p.add_argument("--time-limit", type=float, default=None, help="per solver, s")
    p.add_argument("--json", default=None, help="write the result as JSON")

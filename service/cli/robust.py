"""The ``seatopt robust`` and ``seatopt pareto`` commands."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import optim
from optim.jsonable import jsonable
from optim.problem.constraints import ConstraintSettings
from optim.problem.objectives import OBJECTIVE_KINDS, Objective
from optim.robust.nlp import ROBUST_SCREENING
from optim.robust.population import DEFAULT_DISTRIBUTION, BodyMassDistribution, default_population
from optim.robust.problem import MEASURES, TravelSettings, robust_problem
from optim.robust.scenarios import DEFAULT_MIX, Scenario, ScenarioMix

__all__ = ["add_robust_commands"]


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


def _problem(args: argparse.Namespace):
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


def _bar(title: str, total: int):
    from .main import _progress

    return _progress(title, total)


def _robust(args: argparse.Namespace) -> int:
    from optim.robust.comparison import compare_robust

    rp = _problem(args)
    with _bar("robust", 4) as tick:
        c = compare_robust(
            rp,
            seed=args.seed,
            starts=args.starts,
            basins=args.basins,
            screening=args.screening,
            ga=not args.no_ga,
            taguchi=not args.no_taguchi,
            ga_generations=args.generations,
            ga_pop_size=args.pop_size,
            time_limit=args.time_limit,
            progress=tick,
        )
    print(c.format())
    if args.plot:
        from optim.reports.plotting import plot_robust_comparison

        print(f"plot: {plot_robust_comparison(c, args.plot)}")
    if args.json:
        Path(args.json).write_text(json.dumps(jsonable(c.as_dict()), indent=2) + "\n")
        print(f"json: {args.json}")
    return 0 if c.robust.success else 1


def _pareto(args: argparse.Namespace) -> int:
    from optim.robust.pareto import compare_fronts

    rp = _problem(args)
    with _bar("pareto", args.front_points + 1) as tick:
        c = compare_fronts(
            rp,
            points=args.front_points,
            min_ratio=args.min_ratio,
            seed=args.seed,
            screening=args.screening,
            basins=args.basins,
            pop_size=args.pop_size,
            generations=args.generations,
            progress=tick,
            time_limit=args.time_limit,
        )
    print(c.format())
    if args.plot:
        from optim.reports.plotting import plot_pareto

        out = plot_pareto(
            {"epsilon-constraint NLP": c.front.F, "NSGA-II": c.nsga2.F},
            args.plot,
            reference=c.reference,
            xlabel=f"{rp.measure} {rp.base.objective.kind}",
            title=rp.objective.describe(),
        )
        print(f"plot: {out}")
    if args.json:
        Path(args.json).write_text(json.dumps(jsonable(c.as_dict()), indent=2) + "\n")
        print(f"json: {args.json}")
    return 0 if not c.violations else 1


def _common(p: argparse.ArgumentParser) -> None:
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


def add_robust_commands(sub: argparse._SubParsersAction) -> None:
    """Add ``robust`` and ``pareto`` to the ``seatopt`` subcommands."""
    rb = sub.add_parser(
        "robust",
        help="robust design for a population of occupants on a road mix; nominal vs robust optimum",
    )
    _common(rb)
    rb.add_argument("--starts", type=int, default=2, help="hypercube starts")
    rb.add_argument("--no-ga", action="store_true", help="skip the GA baseline")
    rb.add_argument("--no-taguchi", action="store_true", help="skip the crossed array")
    rb.add_argument("--plot", default="robust.png", help="PNG path ('' for none)")
    rb.set_defaults(func=_robust)
    pa = sub.add_parser(
        "pareto", help="comfort-travel Pareto front: epsilon-constraint NLP and NSGA-II"
    )
    _common(pa)
    pa.add_argument("--front-points", type=int, default=8, help="epsilon values")
    pa.add_argument(
        "--min-ratio",
        type=float,
        default=0.02,
        help="smallest epsilon over the unconstrained optimum's travel",
    )
    pa.add_argument("--plot", default="pareto.png", help="PNG path ('' for none)")
    pa.set_defaults(func=_pareto)

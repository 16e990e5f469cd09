"""The ``seatopt optimise`` command: one design optimisation (nlp, ga, rsm-qp, taguchi)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import optim
from optim.solvers.nlp import DEFAULT_BASINS, DEFAULT_SCREENING, DEFAULT_STARTS
from service.cli.common import Subparsers, progress_bar

__all__ = ["add_optimise"]


def _bound_part(text: str) -> str | float:
    try:
        return float(text)
    except ValueError:
        return text


def _optimise(args: argparse.Namespace) -> int:
    import dataclasses

    from optim.problem.constraints import ConstraintSettings
    from optim.problem.design_problem import DesignProblem
    from optim.problem.objectives import Objective
    from optim.solvers.dispatch import optimise, result_dict

    preset = optim.get_preset(args.preset)
    if args.supported_mass is not None:
        preset = dataclasses.replace(preset, supported_mass=args.supported_mass)
    free = tuple(args.free.split(",")) if args.free else optim.DESIGN_VARIABLES
    bounds = {name: (lo, hi) for name, lo, hi in (args.bound or [])}
    problem = DesignProblem(
        preset=preset,
        free=free,
        bounds=bounds or {},
        objective=Objective(
            kind=args.objective,
            frequency_hz=args.frequency,
            band_hz=(args.band[0], args.band[1]),
            road_class=args.road_class,
            speed=args.speed,
            daily_duration=args.hours * 3600,
        ),
        settings=ConstraintSettings.model_validity_only()
        if args.bounds_only
        else ConstraintSettings(),
    )
    total = (
        args.starts + args.basins
        if args.method == "nlp"
        else args.generations
        if args.method == "ga"
        else None
    )
    with progress_bar(args.method, total) as tick:
        res = optimise(
            problem,
            args.method,
            seed=args.seed,
            starts=args.starts,
            basins=args.basins,
            screening=args.screening,
            generations=args.generations,
            pop_size=args.pop_size,
            time_limit=args.time_limit,
            progress=tick,
        )
    print(f"{res.method}: {res.status} ({res.message})")
    print(
        f"objective: {res.objective_name} = "
        + ("n/a" if res.objective is None else f"{res.objective:.6g}")
    )
    if res.design:
        for n in optim.DESIGN_VARIABLES:
            print(f"  {optim.DESIGN_SYMBOLS[n]:<6} {n:<18} {res.design[n]:.6g}")
    active = [c.name for c in res.constraints if c.active]
    print(f"active constraints: {', '.join(active) or 'none'}")
    if res.violated:
        print(f"violated constraints: {', '.join(res.violated)}")
    print(
        f"evaluations {res.evaluations}, iterations {res.iterations}, "
        f"wall time {res.wall_time:.2f} s"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(result_dict(res), indent=2) + "\n")
        print(f"json: {args.json}")
    return 0 if res.success else 1


def add_optimise(sub: Subparsers) -> None:
    """Add ``optimise``."""
    op = sub.add_parser("optimise", help="optimise the design (nlp, ga, rsm-qp, taguchi)")
    op.add_argument("--method", default="nlp", choices=("nlp", "ga", "rsm-qp", "taguchi"))
    op.add_argument("--preset", default="study-calibrated", choices=optim.PRESET_NAMES)
    op.add_argument(
        "--objective",
        default="at_frequency",
        choices=("at_frequency", "band_peak", "weighted_rms", "vdv", "a8"),
    )
    op.add_argument(
        "--road-class",
        default="C",
        choices=("A", "B", "C", "D", "E", "F", "G", "H"),
        help="road of the comfort objectives",
    )
    op.add_argument("--speed", type=float, default=20.0, help="m/s, comfort objectives")
    op.add_argument("--hours", type=float, default=8.0, help="daily exposure, h")
    op.add_argument("--frequency", type=float, default=4.0, help="target frequency, Hz")
    op.add_argument(
        "--band",
        type=float,
        nargs=2,
        default=(0.5, 20.0),
        metavar=("LOW", "HIGH"),
        help="band of the peak objective, Hz",
    )
    op.add_argument(
        "--free", default="", help="comma-separated design variables (default all seven)"
    )
    op.add_argument(
        "--bound",
        nargs=3,
        action="append",
        metavar=("NAME", "LOW", "HIGH"),
        type=_bound_part,
        help="bounds of a free variable; repeatable",
    )
    op.add_argument(
        "--bounds-only",
        action="store_true",
        help="only the model-validity constraints (like the study's RSM/Taguchi)",
    )
    op.add_argument("--supported-mass", type=float, default=None, help="load on the isolators, kg")
    op.add_argument("--seed", type=int, default=0)
    op.add_argument(
        "--starts",
        type=int,
        default=DEFAULT_STARTS,
        help="NLP Latin-hypercube starts after the screened ones",
    )
    op.add_argument(
        "--basins",
        type=int,
        default=DEFAULT_BASINS,
        help="NLP starts from distinct basins of the screening sample",
    )
    op.add_argument(
        "--screening",
        type=int,
        default=DEFAULT_SCREENING,
        help="designs screened by the NLP's global phase (0: none)",
    )
    op.add_argument("--generations", type=int, default=60, help="GA generations")
    op.add_argument("--pop-size", type=int, default=40, help="GA population")
    op.add_argument("--time-limit", type=float, default=None, help="solver wall time, s")
    op.add_argument("--json", default=None, help="write the result as JSON to this file")
    op.set_defaults(func=_optimise)

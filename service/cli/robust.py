"""The ``seatopt robust`` and ``seatopt pareto`` commands."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from optim.jsonable import jsonable
from service.cli.common import (
    Subparsers,
    add_robust_arguments,
    progress_bar,
    robust_problem_from_args,
)

__all__ = ["add_robust", "add_pareto"]


def _robust(args: argparse.Namespace) -> int:
    from optim.robust.comparison import compare_robust

    rp = robust_problem_from_args(args)
    with progress_bar("robust", 4) as tick:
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

    rp = robust_problem_from_args(args)
    with progress_bar("pareto", args.front_points + 1) as tick:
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
        from optim.reports.plotting import objective_label, plot_pareto

        out = plot_pareto(
            {"epsilon-constraint NLP": c.front.F, "NSGA-II": c.nsga2.F},
            args.plot,
            reference=c.reference,
            xlabel=f"{rp.measure} {objective_label(rp.base.objective.kind)}",
            title=rp.objective.describe(),
        )
        print(f"plot: {out}")
    if args.json:
        Path(args.json).write_text(json.dumps(jsonable(c.as_dict()), indent=2) + "\n")
        print(f"json: {args.json}")
    return 0 if not c.violations else 1


def add_robust(sub: Subparsers) -> None:
    """Add ``robust``: nominal vs robust optimum for a population on a road mix."""
    rb = sub.add_parser(
        "robust",
        help="robust design for a population of occupants on a road mix; nominal vs robust optimum",
    )
    add_robust_arguments(rb)
    rb.add_argument("--starts", type=int, default=2, help="hypercube starts")
    rb.add_argument("--no-ga", action="store_true", help="skip the GA baseline")
    rb.add_argument("--no-taguchi", action="store_true", help="skip the crossed array")
    rb.add_argument("--plot", default="robust.png", help="PNG path ('' for none)")
    rb.set_defaults(func=_robust)


def add_pareto(sub: Subparsers) -> None:
    """Add ``pareto``: the comfort-travel front, epsilon-constraint NLP and NSGA-II."""
    pa = sub.add_parser(
        "pareto", help="comfort-travel Pareto front: epsilon-constraint NLP and NSGA-II"
    )
    add_robust_arguments(pa)
    pa.add_argument("--front-points", type=int, default=8, help="epsilon values")
    pa.add_argument(
        "--min-ratio",
        type=float,
        default=0.02,
        help="smallest epsilon over the unconstrained optimum's travel",
    )
    pa.add_argument("--plot", default="pareto.png", help="PNG path ('' for none)")
    pa.set_defaults(func=_pareto)

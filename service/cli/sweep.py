"""The ``seatopt sweep`` command: a sample of the design space x occupants x
scenarios, in this process or on a Dask cluster (``--scheduler``), to Parquet."""

from __future__ import annotations

import argparse
import json

from optim.robust.sweep import SAMPLERS, sample_design, sweep
from service.cli.common import (
    Subparsers,
    add_robust_arguments,
    progress_bar,
    robust_problem_from_args,
)

__all__ = ["add_sweep"]


def _sweep(args: argparse.Namespace) -> int:
    rp = robust_problem_from_args(args)
    U = sample_design(len(rp.free), args.sampler, args.designs, seed=args.seed, levels=args.levels)
    client = None
    if args.scheduler:
        import sys

        from service.jobs.dask_executor import connect

        try:
            client = connect(args.scheduler)
        except (ImportError, OSError) as exc:
            print(f"seatopt: error: --scheduler {args.scheduler}: {exc}", file=sys.stderr)
            return 2
    try:
        total = -(-len(U) // args.chunk_size)
        with progress_bar("sweep", total) as tick:
            res = sweep(
                rp,
                U,
                chunk_size=args.chunk_size,
                executor=client or "local",
                path=args.output,
                keep=False,
                progress=tick,
            )
    finally:
        if client is not None:
            client.close()
    print(
        json.dumps(
            {
                "path": res.path,
                "rows": res.rows,
                "designs": res.designs,
                "chunks": res.chunks,
                "feasible": res.feasible,
            }
        )
    )
    return 0


def add_sweep(sub: Subparsers) -> None:
    """Add ``sweep`` to the ``seatopt`` subcommands."""
    sw = sub.add_parser(
        "sweep",
        help="evaluate a sample of the design space x occupants x scenarios to Parquet "
        "(locally or on a Dask cluster)",
    )
    add_robust_arguments(sw)
    sw.add_argument("--sampler", default="lhs", choices=SAMPLERS)
    sw.add_argument("--designs", type=int, default=1024, help="runs of lhs and sobol")
    sw.add_argument("--levels", type=int, default=3, help="levels of factorial (2 or 3)")
    sw.add_argument("--chunk-size", type=int, default=256, help="designs per chunk (task)")
    sw.add_argument("--output", default="sweep.parquet", help="Parquet file")
    sw.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help="Dask scheduler (tcp://host:port); default: this process",
    )
    sw.set_defaults(func=_sweep)

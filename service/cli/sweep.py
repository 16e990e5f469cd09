"""The ``seatopt sweep`` command: a sample of the design space x occupants x
scenarios, in this process or on a Dask cluster (``--scheduler``), to Parquet."""

from __future__ import annotations

import argparse
import json

from optim.robust.sweep import SAMPLERS, sample_design, sweep

__all__ = ["add_sweep_command"]


def _sweep(args: argparse.Namespace) -> int:
    from .robust import _bar, _problem

    rp = _problem(args)
    U = sample_design(len(rp.free), args.sampler, args.designs, seed=args.seed, levels=args.levels)
    client = None
    if args.scheduler:
        import sys

        from ..dask_executor import connect

        try:
            client = connect(args.scheduler)
        except (ImportError, OSError) as exc:
            print(f"seatopt: error: --scheduler {args.scheduler}: {exc}", file=sys.stderr)
            return 2
    try:
        total = -(-len(U) // args.chunk_size)
        with _bar("sweep", total) as tick:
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


def add_sweep_command(sub: argparse._SubParsersAction) -> None:
    """Add ``sweep`` to the ``seatopt`` subcommands."""
    from .robust import _common

    sw = sub.add_parser(
        "sweep",
        help="evaluate a sample of the design space x occupants x scenarios to Parquet "
        "(locally or on a Dask cluster)",
    )
    _common(sw)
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

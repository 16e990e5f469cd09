"""The ``seatopt`` command line: evaluate, optimise, study, calibrate, simulate, robust,
pareto, sweep, serve, jobs, openapi."""

from __future__ import annotations

import argparse
import sys

import optim
from service.cli import jobs, model, optimise, robust, serve, study, sweep

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for tests and docs)."""
    ap = argparse.ArgumentParser(prog="seatopt", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    model.add_evaluate(sub)
    optimise.add_optimise(sub)
    study.add_study(sub)
    model.add_calibrate(sub)
    model.add_simulate(sub)
    serve.add_serve(sub)
    jobs.add_jobs(sub)
    serve.add_openapi(sub)
    robust.add_robust(sub)
    robust.add_pareto(sub)
    sweep.add_sweep(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``seatopt`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except optim.InvalidInputError as exc:
        print(f"seatopt: error: {exc}", file=sys.stderr)
        return 2

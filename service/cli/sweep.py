"""The ``seatopt sweep`` command: a sample of the design space x occupants x
scenarios, in this process or on a Dask cluster (``--scheduler``), to Parquet."""

from __future__ import annotations

import json

import click

from optim.robust.sweep import SAMPLERS, sample_design, sweep
from service.cli.common import (
    EXIT_OK,
    EXIT_USAGE,
    CliError,
    OutPath,
    counted,
    robust_options,
    robust_problem_from_options,
    write_json,
)

__all__ = ["sweep_command"]


@click.command(
    "sweep",
    help="Evaluate a sample of the design space x occupants x scenarios to Parquet "
    "(locally or on a Dask cluster).",
)
@robust_options
@click.option("--sampler", default="lhs", type=click.Choice(SAMPLERS))
@click.option("--designs", type=int, default=1024, help="runs of lhs and sobol")
@click.option("--levels", type=int, default=3, help="levels of factorial (2 or 3)")
@click.option("--chunk-size", type=int, default=256, help="designs per chunk (task)")
@click.option("--output", type=OutPath(), default="sweep.parquet", help="Parquet file")
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDR",
    help="Dask scheduler (tcp://host:port) [default: this process]",
)
def sweep_command(**o) -> int:
    rp = robust_problem_from_options(o)
    U = sample_design(len(rp.free), o["sampler"], o["designs"], seed=o["seed"], levels=o["levels"])
    client = None
    if o["scheduler"]:
        from service.jobs.dask_executor import connect

        try:
            client = connect(o["scheduler"])
        except (ImportError, OSError) as exc:
            raise CliError(
                f"--scheduler {o['scheduler']}: {exc}: start the scheduler or drop --scheduler",
                EXIT_USAGE,
            ) from None
    try:
        total = -(-len(U) // o["chunk_size"])
        with counted("sweep", "chunks", total) as tick:
            res = sweep(
                rp,
                U,
                chunk_size=o["chunk_size"],
                executor=client or "local",
                path=o["output"],
                keep=False,
                progress=tick,
            )
    finally:
        if client is not None:
            client.close()
    summary = {
        "path": res.path,
        "rows": res.rows,
        "designs": res.designs,
        "chunks": res.chunks,
        "feasible": res.feasible,
    }
    click.echo(json.dumps(summary), err=o["json_out"] == "-")
    write_json(o["json_out"], summary)
    return EXIT_OK

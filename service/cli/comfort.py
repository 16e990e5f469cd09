"""The ``seatopt comfort`` command: ISO 2631-1 evaluation of measured accelerations."""

from __future__ import annotations

from pathlib import Path
from typing import Any, get_args

import click

from optim.comfort.exposure import Purpose
from optim.comfort.metrics import OffsetMode, Weighting
from service.cli.common import (
    EXIT_OK,
    CliError,
    OutPath,
    read_json_argument,
    report_stream,
    validated,
    write_json,
)
from service.cli.tables import print_table

__all__ = ["comfort_command", "comfort_body_from_csv"]

_TIME = ("t", "time")
_AXES = ("x", "y", "z")


def comfort_body_from_csv(path: str, sample_rate: float | None) -> dict[str, Any]:
    """The /v1/comfort body of a CSV file, read as the API reads a ``text/csv`` body
    (:func:`service.operations.comfort.comfort_csv_fields`, format
    :mod:`optim.comfort.signals`): a time column (s) or ``sample_rate``; columns ``x``,
    ``y``, ``z`` (any of them) or one ``signal``; a column without a unit in m/s^2."""
    from service.operations.comfort import comfort_csv_fields

    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise CliError(f"{path}: cannot read it ({exc.strerror}): check the path") from None
    params: dict[str, Any] = {"units": "m/s^2"}
    if sample_rate is not None:
        params["sample_rate"] = sample_rate
    return comfort_csv_fields(raw, params)


@click.command(
    "comfort",
    help="ISO 2631-1 evaluation of measured accelerations (a_w, VDV, MTVV, A(8), "
    "health guidance): from --csv FILE or the /v1/comfort body (REQUEST: JSON, @FILE or -).",
)
@click.argument("request", required=False, default=None)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    default=None,
    metavar="FILE",
    help="accelerations: a time column [s] or --sample-rate; columns x, y, z or one "
    "signal; m/s^2 unless the header says [g] or [mg] (e.g. 'time [s],z [g]')",
)
@click.option("--sample-rate", type=float, default=None, help="Hz, when the CSV has no time column")
@click.option(
    "--weighting",
    type=click.Choice(get_args(Weighting)),
    default=None,
    help="weighting of a single signal [default: Wk]",
)
@click.option(
    "--purpose",
    type=click.Choice(get_args(Purpose)),
    default=None,
    help="with x, y, z: weightings and k factors [default: health]",
)
@click.option(
    "--offset",
    type=click.Choice(get_args(OffsetMode)),
    default=None,
    help="offset removal before weighting [default: detrend]",
)
@click.option("--hours", type=float, default=None, help="daily exposure, h [default: 8]")
@click.option(
    "--json",
    "json_out",
    type=OutPath(dash=True),
    default=None,
    help="write the API's response JSON to FILE ('-': stdout)",
)
def comfort_command(
    request, csv_path, sample_rate, weighting, purpose, offset, hours, json_out
) -> int:
    from service.operations.comfort import comfort
    from service.schemas.comfort import ComfortRequest

    body: dict[str, Any] = {}
    if request:
        given = read_json_argument(request)
        if not isinstance(given, dict):
            raise CliError("the request must be a JSON object with `signal` or `x`, `y`, `z`")
        body.update(given)
    if csv_path:
        body.update(comfort_body_from_csv(csv_path, sample_rate))
    elif sample_rate is not None:
        body["sample_rate"] = sample_rate
    for key, value in (
        ("weighting", weighting),
        ("purpose", purpose),
        ("offset", offset),
        ("daily_duration_h", hours),
    ):
        if value is not None:
            body[key] = value
    if not any(k in body for k in ("signal", *_AXES)):
        raise CliError("no accelerations: give --csv FILE or a request with `signal` or x, y, z")
    res = comfort(validated(ComfortRequest, body))
    out = report_stream(json_out)
    rows: list[tuple[str, str, float, float | None, float | None, float]]
    rows = [(axis, m.weighting, m.aw, m.vdv, m.mtvv, m.a8) for axis, m in (res.axes or {}).items()]
    if not rows:
        rows = [("signal", res.weighting, res.aw, res.vdv, res.mtvv, res.a8)]
    print_table(
        "ISO 2631-1 metrics",
        ["axis", "weighting", "a_w m/s^2", "VDV m/s^1.75", "MTVV m/s^2", "A(8) m/s^2"],
        rows,
        out,
    )
    if res.vibration_total_value is not None:
        click.echo(
            f"vibration total value {res.vibration_total_value:.4g} m/s^2 "
            f"(dominant axis {res.dominant_axis})",
            file=out,
        )
    click.echo(f"comfort: {', '.join(res.comfort)}", file=out)
    if res.hours_to_action is not None:
        click.echo(f"EU action value after {res.hours_to_action:.3g} h", file=out)
    write_json(json_out, res.model_dump(mode="json"))
    return EXIT_OK

"""The design-of-experiments commands: ``seatopt doe``, ``anova`` and ``taguchi``.

Each takes the API's request as JSON (inline, ``@FILE`` or ``-``), with options that
override its fields, and validates it with the API's request model, so its errors are the
API's 422s; measured responses may come from a CSV file (``--csv``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from service.cli.common import (
    EXIT_OK,
    CliError,
    OutPath,
    read_json_argument,
    report_stream,
    validated,
    write_json,
)
from service.cli.tables import print_table, read_csv

__all__ = ["doe_command", "anova_command", "taguchi_command"]


def _body(request: str | None) -> dict[str, Any]:
    body = read_json_argument(request) if request else {}
    if not isinstance(body, dict):
        raise CliError(
            f"the request must be a JSON object, got {type(body).__name__}: e.g. "
            "'{\"factors\": [...]}'"
        )
    return body


def _factors(factor: tuple[tuple[str, float, float], ...]) -> list[dict[str, Any]]:
    return [{"name": n, "low": lo, "high": hi} for n, lo, hi in factor]


_REQUEST = click.argument("request", required=False, default=None)
_FACTOR = click.option(
    "--factor",
    type=(str, float, float),
    multiple=True,
    metavar="NAME LOW HIGH",
    help="a factor and its bounds, actual units (SI, theta in degrees); repeatable; "
    "replaces the request's factors",
)
_JSON = click.option(
    "--json",
    "json_out",
    type=OutPath(dash=True),
    default=None,
    help="write the API's response JSON to FILE ('-': stdout)",
)


@click.command(
    "doe",
    help="Build a design of experiments (CCD, full factorial, Box-Behnken, LHS) and "
    "optionally evaluate each run on the model. REQUEST: the /v1/doe body as JSON, @FILE "
    "or - (options override its fields).",
)
@_REQUEST
@click.option(
    "--kind",
    type=click.Choice(("ccd", "full-factorial", "box-behnken", "lhs")),
    default=None,
    help="design family [default: the request's, else ccd]",
)
@_FACTOR
@click.option("--center", type=int, default=None, help="centre points (CCD, Box-Behnken)")
@click.option("--levels", type=click.Choice(("2", "3")), default=None, help="full-factorial levels")
@click.option("--runs", type=int, default=None, help="Latin hypercube runs")
@click.option("--seed", type=int, default=None, help="Latin hypercube seed")
@click.option(
    "--evaluate",
    is_flag=True,
    help="evaluate each run on the model (the 4 Hz head/road transmissibility of the "
    "study-calibrated preset unless the request's `evaluate` says otherwise)",
)
@_JSON
def doe_command(request, kind, factor, center, levels, runs, seed, evaluate, json_out) -> int:
    from service.config import load_settings
    from service.operations.doe import doe, prepare_doe
    from service.schemas.doe import DoeRequest

    body = _body(request)
    for key, value in (("kind", kind), ("center", center), ("runs", runs), ("seed", seed)):
        if value is not None:
            body[key] = value
    if levels is not None:
        body["levels"] = int(levels)
    if factor:
        body["factors"] = _factors(factor)
    if evaluate and body.get("evaluate") is None:
        body["evaluate"] = {}
    if "factors" not in body:
        raise CliError(
            "no factors: give --factor NAME LOW HIGH (e.g. --factor beam_length 0.004 0.0117) "
            "or a request with `factors`"
        )
    req = validated(DoeRequest, body)
    plan = prepare_doe(req, load_settings())
    res = doe(req, built=plan.product)
    out = report_stream(json_out)
    cols = ["run", *res.factors] + (["response"] if res.responses is not None else [])
    rows = []
    for i, actual in enumerate(res.actual):
        row: list[Any] = [i + 1, *actual]
        if res.responses is not None:
            row.append(res.responses[i])
        rows.append(row)
    print_table(f"{req.kind} design: {len(rows)} runs (actual units)", cols, rows, out)
    write_json(json_out, res.model_dump(mode="json"))
    return EXIT_OK


def _anova_csv(path: str, response: str | None, body: dict[str, Any]) -> None:
    csv = read_csv(path)
    name = (response or csv.names[-1]).lower()
    if name not in csv.columns:
        raise CliError(
            f"{path}: no column {name!r}: --response must name one of {', '.join(csv.names)}"
        )
    if body.get("factors"):
        names = [f["name"].lower() for f in body["factors"]]
        missing = [n for n in names if n not in csv.columns]
        if missing:
            raise CliError(
                f"{path}: no column for factor {', '.join(missing)}: name the CSV's columns "
                "after the factors"
            )
    else:
        names = [n for n in csv.names if n != name]
        if not body.get("coded"):
            body["factors"] = [
                {"name": n, "low": float(csv.columns[n].min()), "high": float(csv.columns[n].max())}
                for n in names
            ]
    body["runs"] = [[float(csv.columns[n][i]) for n in names] for i in range(len(csv))]
    body["responses"] = [float(v) for v in csv.columns[name]]


@click.command(
    "anova",
    help="Fit a response surface with ANOVA to measured runs (--csv, or the request's "
    "`runs` and `responses`) or to a design evaluated on the model (the request's "
    "`design`). REQUEST: the /v1/anova body as JSON, @FILE or -.",
)
@_REQUEST
@click.option(
    "--order",
    type=click.Choice(("linear", "2fi", "quadratic", "cubic")),
    default=None,
    help="model order [default: the request's, else quadratic]",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    default=None,
    metavar="FILE",
    help="measured runs: a column per factor and one of responses (the last, or "
    "--response); factor bounds from --factor or the columns' ranges",
)
@click.option("--response", default=None, help="the CSV's response column [default: the last]")
@_FACTOR
@click.option("--coded", is_flag=True, help="the runs are already coded (-1..1)")
@_JSON
def anova_command(request, order, csv_path, response, factor, coded, json_out) -> int:
    from service.operations.doe import anova
    from service.schemas.doe import AnovaRequest

    body = _body(request)
    if order:
        body["order"] = order
    if factor:
        body["factors"] = _factors(factor)
    if coded:
        body["coded"] = True
    if csv_path:
        _anova_csv(csv_path, response, body)
    if "runs" not in body and "design" not in body:
        raise CliError(
            "nothing to fit: give --csv FILE of measured runs, or a request with `runs` and "
            "`responses` or a `design`"
        )
    res = anova(validated(AnovaRequest, body))
    out = report_stream(json_out)
    print_table(
        "ANOVA (Type III partial sums of squares)",
        ["source", "SS", "df", "MS", "F", "p"],
        [(r.source, r.ss, r.df, r.ms, r.f, r.p) for r in res.anova],
        out,
    )
    print_table(
        "coefficients (coded units)",
        ["term", "estimate", "std error", "actual units"],
        [(c.term, c.estimate, c.std_error, c.actual) for c in res.coefficients],
        out,
    )
    s = res.fit_statistics
    click.echo(
        f"R^2 {s.r2 if s.r2 is not None else 'n/a'}, adjusted {s.adj_r2}, predicted "
        f"{s.pred_r2}; std dev {s.std_dev:.4g}, mean {s.mean:.4g}",
        file=out,
    )
    for note in res.notes:
        click.echo(f"note: {note}", file=out)
    write_json(json_out, res.model_dump(mode="json"))
    return EXIT_OK


class TaguchiFactor(click.ParamType):
    """``NAME=L1,L2[,L3]``."""

    name = "NAME=L1,L2[,L3]"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None):
        if isinstance(value, dict):
            return value
        name, _, levels = str(value).partition("=")
        try:
            values = [float(v) for v in levels.split(",")]
        except ValueError:
            values = []
        if not name or len(values) not in (2, 3):
            self.fail(
                f"{value!r}: expected NAME=L1,L2 or NAME=L1,L2,L3 with numbers (SI, theta in "
                "degrees), e.g. spring_stiffness=30000,45000",
                param,
                ctx,
            )
        return {"name": name, "levels": values}


@click.command(
    "taguchi",
    help="Analyse an orthogonal-array experiment: measured responses (--csv, one row per "
    "run, a column per replicate) or the model's (--evaluate). REQUEST: the /v1/taguchi "
    "body as JSON, @FILE or -.",
)
@_REQUEST
@click.option(
    "--array",
    type=click.Choice(("L4", "L8", "L9", "L12", "L16", "L18", "L27")),
    default=None,
    help="orthogonal array [default: the request's, else L8]",
)
@click.option(
    "--factor",
    type=TaguchiFactor(),
    multiple=True,
    help="a factor and its levels; repeatable; replaces the request's factors",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(dir_okay=False),
    default=None,
    metavar="FILE",
    help="measured responses: one row per run of the array, one column per replicate "
    "(columns named after a factor are skipped)",
)
@click.option("--evaluate", is_flag=True, help="evaluate the runs on the model instead")
@click.option(
    "--kind",
    type=click.Choice(("smaller", "larger", "nominal", "nominal-taguchi", "nominal-variance")),
    default=None,
    help="S/N ratio [default: the request's, else smaller]",
)
@_JSON
def taguchi_command(request, array, factor, csv_path, evaluate, kind, json_out) -> int:
    from service.operations.doe import taguchi
    from service.schemas.doe import TaguchiRequest

    body = _body(request)
    if array:
        body["array"] = array
    if kind:
        body["kind"] = kind
    if factor:
        body["factors"] = list(factor)
    if evaluate and body.get("evaluate") is None:
        body["evaluate"] = {}
    if csv_path and not body.get("factors"):
        # factor columns and replicates, read as the API reads a text/csv body
        from service.operations.doe import taguchi_csv_fields

        try:
            raw = Path(csv_path).read_bytes()
        except OSError as exc:
            raise CliError(f"{csv_path}: cannot read it ({exc.strerror}): check the path") from None
        params = {k: body[k] for k in ("array", "kind") if body.get(k)}
        body.update(taguchi_csv_fields(raw, params))
    elif csv_path:
        csv = read_csv(csv_path)
        names = {f.get("name", "").lower() for f in body.get("factors", [])}
        reps = [n for n in csv.names if n not in names]
        if not reps:
            raise CliError(f"{csv_path}: no response column: add one column per replicate")
        body["responses"] = [[float(csv.columns[n][i]) for n in reps] for i in range(len(csv))]
    if not body.get("factors"):
        raise CliError(
            "no factors: give --factor NAME=L1,L2 (e.g. --factor theta_deg=90,110) or a "
            "request with `factors`"
        )
    if body.get("responses") is None and body.get("evaluate") is None:
        raise CliError("no responses: give --csv FILE of measured responses, or --evaluate")
    res = taguchi(validated(TaguchiRequest, body))
    out = report_stream(json_out)
    print_table(
        "response table (S/N per level, dB)",
        ["factor", "S/N by level", "delta dB", "rank", "best level"],
        [
            (
                t.factor,
                ", ".join(f"{v:.3f}" for v in t.sn_db),
                t.delta_sn_db,
                t.rank_sn,
                t.best_level + 1,
            )
            for t in res.tables
        ],  # fmt: skip
        out,
    )
    print_table(
        "ANOVA",
        ["source", "SS", "df", "F", "p", "contribution %"],
        [(a.source, a.ss, a.df, a.f, a.p, a.contribution_percent) for a in res.anova],
        out,
    )
    click.echo(
        f"predicted at the optimum: mean {res.predicted_mean:.6g}, S/N "
        f"{res.predicted_sn_db:.3f} dB; best run {res.best_run + 1}",
        file=out,
    )
    for note in res.notes:
        click.echo(f"note: {note}", file=out)
    write_json(json_out, res.model_dump(mode="json"))
    return EXIT_OK

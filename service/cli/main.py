"""The ``seatopt`` command line: evaluate, optimise, study, calibrate, simulate, robust,
pareto, serve, jobs, openapi."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import optim
from optim.solvers.nlp import DEFAULT_BASINS, DEFAULT_SCREENING, DEFAULT_STARTS

__all__ = ["main"]


def _params(args: argparse.Namespace) -> optim.SystemParameters:
    """The preset's parameters, or its baseline design changed by ``--set``."""
    preset = optim.get_preset(args.preset)
    if not args.set:
        return preset.parameters
    return preset.design.replace(**dict(args.set)).parameters(preset)


def _evaluate(args: argparse.Namespace) -> int:
    params = _params(args)
    band = (args.start, args.stop)
    peaks = optim.find_peaks(params, args.dof, args.reference, band_hz=band)
    print(f"preset {args.preset}: {args.dof} / {args.reference} transmissibility")
    print(f"{'peak Hz':>9} {'|T|':>9} {'dB':>9}")
    for p in peaks:
        print(f"{p.frequency_hz:9.4f} {p.magnitude:9.5f} {p.level_db:9.3f}")
    t = optim.value_at(params, 4.0, args.dof, args.reference)
    print(f"{'@ 4 Hz':>9} {t.magnitude:9.5f} {t.level_db:9.3f}")
    if args.plot:
        from optim.reports.plotting import plot_transmissibility

        out = plot_transmissibility({args.preset: params}, args.plot, dof=args.dof, band_hz=band)
        print(f"plot: {out}")
    return 0


@contextlib.contextmanager
def _progress(title: str, total: int | None = None) -> Iterator[Callable[[int], None] | None]:
    """A progress bar on a terminal (alive-progress, pymoo's own), nothing otherwise."""
    if not sys.stderr.isatty():
        yield None
        return
    from alive_progress import alive_bar

    with alive_bar(total, title=title, file=sys.stderr, enrich_print=False) as bar:
        yield lambda _n: bar()


def _study(args: argparse.Namespace) -> int:
    from optim.reports.study import STUDY_STEPS, run_study

    with _progress("study", STUDY_STEPS) as tick:
        report = run_study(args.output_dir or None, progress=tick)
    print(report.format())
    if args.markdown:
        from optim.reports.markdown import fill_sections, stale_sections, study_sections

        path = Path(args.markdown)
        text = path.read_text()
        sections = study_sections(report)
        stale = stale_sections(text, sections)
        if args.check:
            if stale:
                print(
                    f"{path}: stale sections: {', '.join(stale)} (run seatopt study "
                    f"--markdown {path})",
                    file=sys.stderr,
                )
                return 1
            print(f"{path}: every generated section is current")
            return 0
        path.write_text(fill_sections(text, sections))
        print(
            f"{path}: wrote sections {', '.join(sections)}"
            + (f" (changed: {', '.join(stale)})" if stale else " (unchanged)")
        )
    return 0


def _calibrate(args: argparse.Namespace) -> int:
    from optim.physics.calibrate import calibrate_to_study

    res = calibrate_to_study(optim.get_preset("literature"), starts=args.starts)
    print(f"success: {res.success} ({res.message})")
    print(f"cost: {res.cost:.3e}, residuals: {res.residuals}, nfev: {res.nfev}")
    print("bounds:", res.bounds)
    print("STUDY_CALIBRATED_FIT = {")
    for k, v in res.values.items():
        print(f"    {k!r}: {v!r},")
    print("}")
    return 0 if res.success else 1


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
    with _progress(args.method, total) as tick:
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


def _simulate(args: argparse.Namespace) -> int:
    from optim.comfort.ride import simulate_ride
    from optim.reports.plotting import plot_head_acceleration, ride_title

    params = _params(args)
    sim = simulate_ride(
        params,
        args.road_class,
        args.speed,
        duration=args.duration,
        sample_rate=args.sample_rate,
        method=args.method,
        seed=args.seed,
        daily_duration=args.hours * 3600,
    )
    m = sim.metrics
    print(
        f"class {args.road_class} road at {args.speed:g} m/s, {args.duration:g} s, "
        f"{args.method}, seed {args.seed}"
    )
    print(
        f"head a_w {m.aw:.4g} m/s^2 ({', '.join(m.comfort)}), VDV {m.vdv:.4g} m/s^1.75, "
        f"MTVV {m.mtvv:.4g} m/s^2, crest factor {m.crest_factor:.3g}"
    )
    print(
        f"A(8) for {args.hours:g} h: {m.a8:.4g} m/s^2; EU action value after "
        f"{m.hours_to_action:.3g} h, limit after {m.hours_to_limit:.3g} h"
    )
    if args.plot:
        out = plot_head_acceleration(
            sim.time,
            sim.head_acceleration,
            args.sample_rate,
            args.plot,
            title=ride_title(args.road_class, args.speed),
        )
        print(f"plot: {out}")
    return 0


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from ..app import create_app
    from ..config import SettingsError, load_settings

    overrides = {}
    if args.dask_scheduler:
        overrides["dask_scheduler"] = args.dask_scheduler
    if args.job_db:
        overrides["job_db"] = args.job_db
    try:
        settings = load_settings(**overrides)
    except SettingsError as exc:
        print(f"seatopt: {exc}", file=sys.stderr)
        return 2
    uvicorn.run(create_app(settings), host=args.host, port=args.port, timeout_graceful_shutdown=5)
    return 0


def _openapi(args: argparse.Namespace) -> int:
    from ..app import create_app

    text = json.dumps(create_app().openapi(), indent=2, sort_keys=True) + "\n"
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


# -- jobs on a running service ---------------------------------------------------------


def _http(method: str, url: str, body: dict | None = None) -> tuple[int, dict, dict]:
    """One HTTP call to the service: status, JSON body, headers (stdlib only)."""
    import urllib.error
    import urllib.request

    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(
        url, data=data, method=method, headers={"content-type": "application/json"}
    )
    try:
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.status, json.loads(r.read() or b"null"), dict(r.headers)
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"null"), dict(e.headers)


def _fail(status: int, body) -> int:
    if isinstance(body, dict) and "detail" in body:
        print(f"seatopt: error {status}: {body['detail']}", file=sys.stderr)
    else:
        print(f"seatopt: error {status}: {body}", file=sys.stderr)
    return 2 if status < 500 else 1


def _job_line(j: dict) -> str:
    p = j["progress"]
    extra = f" - {j['message']}" if j.get("message") else ""
    return (
        f"{j['id']} {j['kind']:<8} {j['status']:<11} {p['done']}/{p['total']} {p['unit']}" + extra
    )


def _watch(url: str, job_id: str, interval: float, output: str | None) -> int:
    import time

    status, j, _ = _http("GET", f"{url}/v1/jobs/{job_id}")
    if status != 200:
        return _fail(status, j)
    shown = 0
    with _progress(f"{j['kind']} {j['progress']['unit']}", j["progress"]["total"]) as tick:
        while True:
            done = j["progress"]["done"]
            if tick is not None:
                for _ in range(max(0, done - shown)):
                    tick(0)
            shown = max(shown, done)
            if j["status"] not in ("queued", "running"):
                break
            time.sleep(interval)
            status, j, _ = _http("GET", f"{url}/v1/jobs/{job_id}")
            if status != 200:
                return _fail(status, j)
    print(_job_line(j))
    return _show(j, output)


def _show(j: dict, output: str | None) -> int:
    if j["status"] == "failed" and j.get("error"):
        print(f"error: {j['error']['detail']}", file=sys.stderr)
    if j.get("result") is not None:
        text = json.dumps(j["result"], indent=2) + "\n"
        if output:
            Path(output).write_text(text)
            print(f"result: {output}")
        else:
            sys.stdout.write(text)
    return 0 if j["status"] == "succeeded" else 1


def _request_arg(text: str) -> dict:
    if text == "-":
        return json.loads(sys.stdin.read())
    if text.startswith("@"):
        return json.loads(Path(text[1:]).read_text())
    return json.loads(text)


def _jobs(args: argparse.Namespace) -> int:
    url = args.url.rstrip("/")
    if args.action == "submit":
        status, j, headers = _http(
            "POST", f"{url}/v1/jobs", {"kind": args.kind, "request": _request_arg(args.request)}
        )
        if status != 202:
            return _fail(status, j)
        print(f"submitted {j['id']} ({headers.get('Location') or headers.get('location')})")
        if args.watch:
            return _watch(url, j["id"], args.interval, args.output)
        return 0
    if args.action == "watch":
        return _watch(url, args.id, args.interval, args.output)
    if args.action == "get":
        status, j, _ = _http("GET", f"{url}/v1/jobs/{args.id}")
        if status != 200:
            return _fail(status, j)
        print(_job_line(j), file=sys.stderr)
        return _show(j, args.output)
    if args.action == "cancel":
        status, j, _ = _http("DELETE", f"{url}/v1/jobs/{args.id}")
        if status not in (200, 202):
            return _fail(status, j)
        print(_job_line(j))
        return 0
    query = f"?limit={args.limit}" + (f"&status={args.status}" if args.status else "")
    status, page, _ = _http("GET", f"{url}/v1/jobs{query}")
    if status != 200:
        return _fail(status, page)
    for j in page["items"]:
        print(_job_line(j))
    return 0


def _kv(text: str) -> tuple[str, float]:
    name, _, value = text.partition("=")
    if name not in optim.DESIGN_VARIABLES or not value:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE with NAME in {', '.join(optim.DESIGN_VARIABLES)}, got {text!r}"
        )
    return name, float(value)


def _bound_part(text: str) -> str | float:
    try:
        return float(text)
    except ValueError:
        return text


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for tests and docs)."""
    ap = argparse.ArgumentParser(prog="seatopt", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    ev = sub.add_parser("evaluate", help="peak table and plot of a preset or design")
    ev.add_argument("--preset", default="study-calibrated", choices=optim.PRESET_NAMES)
    ev.add_argument(
        "--set",
        type=_kv,
        action="append",
        metavar="NAME=VALUE",
        help="change a design variable of the study's run-1 design (SI, theta "
        "in degrees); repeatable",
    )
    ev.add_argument("--dof", default="head", choices=optim.DOF_NAMES)
    ev.add_argument("--reference", default="road", choices=("road", "floor"))
    ev.add_argument("--start", type=float, default=0.5, help="band start, Hz")
    ev.add_argument("--stop", type=float, default=20.0, help="band stop, Hz")
    ev.add_argument("--plot", default="transmissibility.png", help="PNG path ('' for none)")
    ev.set_defaults(func=_evaluate)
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
    st = sub.add_parser("study", help="run the whole study on built-in defaults")
    st.add_argument("--output-dir", default="seatopt-study", help="where plots go ('' for none)")
    st.add_argument(
        "--markdown",
        default=None,
        metavar="FILE",
        help="write the study's tables into the marked sections of FILE "
        "(e.g. README.md; markers <!-- seatopt:NAME:begin/end -->)",
    )
    st.add_argument(
        "--check",
        action="store_true",
        help="with --markdown: only check that FILE is current (exit 1 if not)",
    )
    st.set_defaults(func=_study)
    ca = sub.add_parser(
        "calibrate",
        help="re-identify the study-calibrated preset's fit "
        "(prints optim.physics.presets.STUDY_CALIBRATED_FIT)",
    )
    ca.add_argument("--starts", type=int, default=5, help="least-squares starts")
    ca.set_defaults(func=_calibrate)
    si = sub.add_parser("simulate", help="head acceleration on an ISO 8608 road, with metrics")
    si.add_argument("--preset", default="study-calibrated", choices=optim.PRESET_NAMES)
    si.add_argument(
        "--set",
        type=_kv,
        action="append",
        metavar="NAME=VALUE",
        help="change a design variable of the study's run-1 design",
    )
    si.add_argument("--road-class", default="C", choices=("A", "B", "C", "D", "E", "F", "G", "H"))
    si.add_argument("--speed", type=float, default=20.0, help="m/s")
    si.add_argument("--duration", type=float, default=60.0, help="s")
    si.add_argument("--sample-rate", type=float, default=400.0, help="Hz")
    si.add_argument("--method", default="harmonics", choices=("harmonics", "filtered-noise"))
    si.add_argument("--seed", type=int, default=0)
    si.add_argument("--hours", type=float, default=8.0, help="daily exposure, h")
    si.add_argument("--plot", default="head_acceleration.png", help="PNG path ('' for none)")
    si.set_defaults(func=_simulate)
    sv = sub.add_parser("serve", help="run the HTTP service")
    sv.add_argument(
        "--host",
        default=os.environ.get("SEATOPT_HOST", "127.0.0.1"),
        help="address (default $SEATOPT_HOST or 127.0.0.1)",
    )
    sv.add_argument(
        "--port",
        type=int,
        default=int(os.environ.get("SEATOPT_PORT", "8000")),
        help="port (default $SEATOPT_PORT or 8000)",
    )
    sv.add_argument(
        "--dask-scheduler",
        default=None,
        metavar="ADDR",
        help="run jobs on this Dask cluster, tcp://host:port (default "
        "$SEATOPT_DASK_SCHEDULER, else local worker processes)",
    )
    sv.add_argument(
        "--job-db",
        default=None,
        metavar="PATH_OR_URL",
        help="job store: SQLite file or postgresql:// URL (default $SEATOPT_JOB_DB)",
    )
    sv.set_defaults(func=_serve)
    jb = sub.add_parser("jobs", help="submit, watch, get, cancel or list jobs of a running service")
    jb.add_argument(
        "--url",
        default=os.environ.get("SEATOPT_URL", "http://127.0.0.1:8000"),
        help="service URL (default $SEATOPT_URL or http://127.0.0.1:8000)",
    )
    jsub = jb.add_subparsers(dest="action", required=True)
    js = jsub.add_parser("submit", help="submit a job")
    js.add_argument("kind", choices=("optimise", "study", "doe", "simulate"))
    js.add_argument(
        "request",
        nargs="?",
        default="{}",
        help="the operation's JSON body, @FILE, or - for stdin (default {})",
    )
    js.add_argument("--watch", action="store_true", help="then watch it to the end")
    for name, help_ in (
        ("watch", "show progress until the job ends, then its result"),
        ("get", "print a job's result"),
        ("cancel", "cancel a job"),
    ):
        p = jsub.add_parser(name, help=help_)
        p.add_argument("id")
    for p in (js, jsub.choices["watch"], jsub.choices["get"]):
        p.add_argument("--output", default=None, help="write the result JSON to this file")
        p.add_argument("--interval", type=float, default=0.5, help="poll interval, s")
    jl = jsub.add_parser("list", help="list recent jobs")
    jl.add_argument(
        "--status",
        default=None,
        choices=("queued", "running", "succeeded", "failed", "cancelled", "interrupted"),
    )
    jl.add_argument("--limit", type=int, default=20)
    jb.set_defaults(func=_jobs)
    oa = sub.add_parser("openapi", help="print or write the OpenAPI spec")
    oa.add_argument("--output", default=None)
    oa.set_defaults(func=_openapi)
    from .robust import add_robust_commands

    add_robust_commands(sub)
    from .sweep import add_sweep_command

    add_sweep_command(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``seatopt`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except optim.InvalidInputError as exc:
        print(f"seatopt: error: {exc}", file=sys.stderr)
        return 2

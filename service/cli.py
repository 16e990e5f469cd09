"""The ``seatopt`` command line: evaluate, study, serve, openapi."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import optim

__all__ = ["main"]


def _evaluate(args: argparse.Namespace) -> int:
    params = optim.TAGUCHI_RUN1.replace(**dict(args.set or [])).parameters(
        optim.get_preset(args.preset)) if args.set else optim.get_preset(args.preset).parameters
    band = (args.start, args.stop)
    peaks = optim.find_peaks(params, args.dof, args.reference, band_hz=band)
    print(f"preset {args.preset}: {args.dof} / {args.reference} transmissibility")
    print(f"{'peak Hz':>9} {'|T|':>9} {'dB':>9}")
    for p in peaks:
        print(f"{p.frequency_hz:9.4f} {p.magnitude:9.5f} {p.level_db:9.3f}")
    t = optim.value_at(params, 4.0, args.dof, args.reference)
    print(f"{'@ 4 Hz':>9} {t.magnitude:9.5f} {t.level_db:9.3f}")
    if args.plot:
        from optim.plotting import plot_transmissibility

        out = plot_transmissibility({args.preset: params}, args.plot, dof=args.dof,
                                    band_hz=band)
        print(f"plot: {out}")
    return 0


def _study(args: argparse.Namespace) -> int:
    from optim.study import run_study

    print(run_study(args.output_dir).format())
    return 0


def _serve(args: argparse.Namespace) -> int:
    import uvicorn

    from .app import create_app

    uvicorn.run(create_app(), host=args.host, port=args.port)
    return 0


def _openapi(args: argparse.Namespace) -> int:
    from .app import create_app

    text = json.dumps(create_app().openapi(), indent=2, sort_keys=True) + "\n"
    if args.output:
        Path(args.output).write_text(text)
    else:
        sys.stdout.write(text)
    return 0


def _kv(text: str) -> tuple[str, float]:
    name, _, value = text.partition("=")
    if name not in optim.DESIGN_VARIABLES or not value:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE with NAME in {', '.join(optim.DESIGN_VARIABLES)}, got {text!r}")
    return name, float(value)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (exposed for tests and docs)."""
    ap = argparse.ArgumentParser(prog="seatopt", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    ev = sub.add_parser("evaluate", help="peak table and plot of a preset or design")
    ev.add_argument("--preset", default="study-calibrated", choices=optim.PRESET_NAMES)
    ev.add_argument("--set", type=_kv, action="append", metavar="NAME=VALUE",
                    help="change a design variable of the study's run-1 design (SI, theta "
                    "in degrees); repeatable")
    ev.add_argument("--dof", default="head", choices=optim.DOF_NAMES)
    ev.add_argument("--reference", default="road", choices=("road", "floor"))
    ev.add_argument("--start", type=float, default=0.5, help="band start, Hz")
    ev.add_argument("--stop", type=float, default=20.0, help="band stop, Hz")
    ev.add_argument("--plot", default="transmissibility.png", help="PNG path ('' for none)")
    ev.set_defaults(func=_evaluate)
    st = sub.add_parser("study", help="run the whole study on built-in defaults")
    st.add_argument("--output-dir", default="seatopt-study", help="where plots go")
    st.set_defaults(func=_study)
    sv = sub.add_parser("serve", help="run the HTTP service")
    sv.add_argument("--host", default="127.0.0.1")
    sv.add_argument("--port", type=int, default=8000)
    sv.set_defaults(func=_serve)
    oa = sub.add_parser("openapi", help="print or write the OpenAPI spec")
    oa.add_argument("--output", default=None)
    oa.set_defaults(func=_openapi)
    return ap


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``seatopt`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except optim.InvalidInputError as exc:
        print(f"seatopt: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())

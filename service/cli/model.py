"""The model commands: ``seatopt evaluate``, ``calibrate`` and ``simulate``."""

from __future__ import annotations

import argparse

import optim
from service.cli.common import Subparsers

__all__ = ["add_evaluate", "add_calibrate", "add_simulate"]


def _params(args: argparse.Namespace) -> optim.SystemParameters:
    """The preset's parameters, or its baseline design changed by ``--set``."""
    preset = optim.get_preset(args.preset)
    if not args.set:
        return preset.parameters
    return preset.design.replace(**dict(args.set)).parameters(preset)


def _kv(text: str) -> tuple[str, float]:
    name, _, value = text.partition("=")
    if name not in optim.DESIGN_VARIABLES or not value:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE with NAME in {', '.join(optim.DESIGN_VARIABLES)}, got {text!r}"
        )
    return name, float(value)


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

        out = plot_transmissibility(
            {args.preset: params}, args.plot, dof=args.dof, band_hz=band, reference=args.reference
        )
        print(f"plot: {out}")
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


def add_evaluate(sub: Subparsers) -> None:
    """Add ``evaluate``: the peak table and plot of a preset or design."""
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


def add_calibrate(sub: Subparsers) -> None:
    """Add ``calibrate``: re-identify the study-calibrated preset's fit."""
    ca = sub.add_parser(
        "calibrate",
        help="re-identify the study-calibrated preset's fit "
        "(prints optim.physics.presets.STUDY_CALIBRATED_FIT)",
    )
    ca.add_argument("--starts", type=int, default=5, help="least-squares starts")
    ca.set_defaults(func=_calibrate)


def add_simulate(sub: Subparsers) -> None:
    """Add ``simulate``: head acceleration on an ISO 8608 road."""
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

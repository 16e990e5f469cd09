"""The model commands: ``seatopt evaluate``, ``calibrate`` and ``simulate``."""

from __future__ import annotations

import click

import optim
from service.cli.common import EXIT_FAILED, EXIT_OK, ROAD_CLASSES, DesignAssignment, OutPath

__all__ = ["evaluate", "calibrate", "simulate"]


def _params(preset_name: str, assignments: tuple[tuple[str, float], ...]) -> optim.SystemParameters:
    """The preset's parameters, or its baseline design changed by ``--set``."""
    preset = optim.get_preset(preset_name)
    if not assignments:
        return preset.parameters
    return preset.design.replace(**dict(assignments)).parameters(preset)


def _set_option(help_: str):
    return click.option(
        "--set",
        "assignments",
        type=DesignAssignment(),
        multiple=True,
        metavar="NAME=VALUE",
        help=help_,
    )


_PRESET = click.option(
    "--preset", default="study-calibrated", type=click.Choice(optim.PRESET_NAMES)
)


@click.command("evaluate", help="Peak table and transmissibility plot of a preset or design.")
@_PRESET
@_set_option(
    "change a design variable of the study's run-1 design (SI number, theta in degrees); repeatable"
)
@click.option("--dof", default="head", type=click.Choice(optim.DOF_NAMES))
@click.option("--reference", default="road", type=click.Choice(("road", "floor")))
@click.option("--start", type=float, default=0.5, help="band start, Hz")
@click.option("--stop", type=float, default=20.0, help="band stop, Hz")
@click.option(
    "--plot", type=OutPath(), default="transmissibility.png", help="PNG path ('' for none)"
)
def evaluate(preset, assignments, dof, reference, start, stop, plot) -> int:
    params = _params(preset, assignments)
    band = (start, stop)
    peaks = optim.find_peaks(params, dof, reference, band_hz=band)
    click.echo(f"preset {preset}: {dof} / {reference} transmissibility")
    click.echo(f"{'peak Hz':>9} {'|T|':>9} {'dB':>9}")
    for p in peaks:
        click.echo(f"{p.frequency_hz:9.4f} {p.magnitude:9.5f} {p.level_db:9.3f}")
    t = optim.value_at(params, 4.0, dof, reference)
    click.echo(f"{'@ 4 Hz':>9} {t.magnitude:9.5f} {t.level_db:9.3f}")
    if plot:
        from optim.reports.plotting import plot_transmissibility

        out = plot_transmissibility(
            {preset: params}, plot, dof=dof, band_hz=band, reference=reference
        )
        click.echo(f"plot: {out}")
    return EXIT_OK


@click.command(
    "calibrate",
    help="Re-identify the study-calibrated preset's fit (prints "
    "optim.physics.presets.STUDY_CALIBRATED_FIT).",
)
@click.option("--starts", type=int, default=5, help="least-squares starts")
def calibrate(starts) -> int:
    from optim.physics.calibrate import calibrate_to_study

    res = calibrate_to_study(optim.get_preset("literature"), starts=starts)
    click.echo(f"success: {res.success} ({res.message})")
    click.echo(f"cost: {res.cost:.3e}, residuals: {res.residuals}, nfev: {res.nfev}")
    click.echo(f"bounds: {res.bounds}")
    click.echo("STUDY_CALIBRATED_FIT = {")
    for k, v in res.values.items():
        click.echo(f"    {k!r}: {v!r},")
    click.echo("}")
    return EXIT_OK if res.success else EXIT_FAILED


@click.command("simulate", help="Head acceleration on an ISO 8608 road, with ISO 2631 metrics.")
@_PRESET
@_set_option("change a design variable of the study's run-1 design (SI number); repeatable")
@click.option("--road-class", default="C", type=click.Choice(ROAD_CLASSES))
@click.option("--speed", type=float, default=20.0, help="m/s")
@click.option("--duration", type=float, default=60.0, help="s")
@click.option("--sample-rate", type=float, default=400.0, help="Hz")
@click.option("--method", default="harmonics", type=click.Choice(("harmonics", "filtered-noise")))
@click.option("--seed", type=int, default=0)
@click.option("--hours", type=float, default=8.0, help="daily exposure, h")
@click.option(
    "--plot", type=OutPath(), default="head_acceleration.png", help="PNG path ('' for none)"
)
def simulate(
    preset, assignments, road_class, speed, duration, sample_rate, method, seed, hours, plot
) -> int:
    from optim.comfort.ride import simulate_ride
    from optim.reports.plotting import plot_head_acceleration, ride_title

    params = _params(preset, assignments)
    sim = simulate_ride(
        params,
        road_class,
        speed,
        duration=duration,
        sample_rate=sample_rate,
        method=method,
        seed=seed,
        daily_duration=hours * 3600,
    )
    m = sim.metrics
    click.echo(f"class {road_class} road at {speed:g} m/s, {duration:g} s, {method}, seed {seed}")
    click.echo(
        f"head a_w {m.aw:.4g} m/s^2 ({', '.join(m.comfort)}), VDV {m.vdv:.4g} m/s^1.75, "
        f"MTVV {m.mtvv:.4g} m/s^2, crest factor {m.crest_factor:.3g}"
    )
    click.echo(
        f"A(8) for {hours:g} h: {m.a8:.4g} m/s^2; EU action value after "
        f"{m.hours_to_action:.3g} h, limit after {m.hours_to_limit:.3g} h"
    )
    if plot:
        out = plot_head_acceleration(
            sim.time,
            sim.head_acceleration,
            sample_rate,
            plot,
            title=ride_title(road_class, speed),
        )
        click.echo(f"plot: {out}")
    return EXIT_OK

"""The ``seatopt study`` command: the whole study, optionally written into a Markdown file."""

from __future__ import annotations

from pathlib import Path

import click

from service.cli.common import EXIT_FAILED, EXIT_OK, Steps

__all__ = ["study", "STUDY_STEP_COSTS"]

#: The steps ``run_study`` reports, with their wall time in seconds as measured once on the
#: 2-core development machine (shared, load about 5); only their ratios matter: they weight
#: the progress bar, so its ETA holds through the band-peak NLP, which costs most.
STUDY_STEP_COSTS = (
    ("baseline of each preset", 2.0),
    ("directional checks", 0.05),
    ("response surface (CCD)", 0.03),
    ("Taguchi L8", 0.04),
    ("NLP 4 Hz, bounds only", 2.3),
    ("GA 4 Hz, bounds only", 3.1),
    ("NLP 4 Hz, constrained", 1.3),
    ("GA 4 Hz, constrained", 2.5),
    ("NLP band peak, constrained", 28.8),
    ("NLP A(8) class C, constrained", 5.8),
)


@click.command("study", help="Run the whole study on built-in defaults.")
@click.option(
    "--output-dir",
    default="seatopt-study",
    help="where plots go ('' for none; created if missing)",
)
@click.option(
    "--markdown",
    default=None,
    metavar="FILE",
    type=click.Path(exists=True, dir_okay=False),
    help="write the study's tables into the marked sections of FILE "
    "(e.g. docs/fidelity.md, between its seatopt:NAME:begin/end comment markers)",
)
@click.option(
    "--check",
    is_flag=True,
    help="with --markdown: only check that FILE is current (exit 1 if not)",
)
def study(output_dir, markdown, check) -> int:
    from optim.reports.study import STUDY_STEPS, run_study

    assert len(STUDY_STEP_COSTS) == STUDY_STEPS
    with Steps("study", STUDY_STEP_COSTS) as steps:
        report = run_study(output_dir or None, progress=steps)
    click.echo(report.format())
    if markdown:
        from optim.reports.markdown import fill_sections, stale_sections, study_sections

        path = Path(markdown)
        text = path.read_text()
        sections = study_sections(report)
        stale = stale_sections(text, sections)
        if check:
            if stale:
                click.echo(
                    f"{path}: stale sections: {', '.join(stale)} (run seatopt study "
                    f"--markdown {path})",
                    err=True,
                )
                return EXIT_FAILED
            click.echo(f"{path}: every generated section is current")
            return EXIT_OK
        path.write_text(fill_sections(text, sections))
        click.echo(
            f"{path}: wrote sections {', '.join(sections)}"
            + (f" (changed: {', '.join(stale)})" if stale else " (unchanged)")
        )
    return EXIT_OK

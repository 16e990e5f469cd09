"""The ``seatopt study`` command: the whole study, optionally written into a Markdown file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from service.cli.common import Subparsers, progress_bar

__all__ = ["add_study"]


def _study(args: argparse.Namespace) -> int:
    from optim.reports.study import STUDY_STEPS, run_study

    with progress_bar("study", STUDY_STEPS) as tick:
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


def add_study(sub: Subparsers) -> None:
    """Add ``study``."""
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

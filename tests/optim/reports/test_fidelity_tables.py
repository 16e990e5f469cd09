"""The generated tables of docs/fidelity.md are what the program prints (optim.reports.markdown)."""

import difflib
from pathlib import Path

import pytest

from optim import InvalidInputError
from optim.reports.markdown import SECTIONS, fill_sections, stale_sections, study_sections
from optim.reports.study import run_study

ROOT = Path(__file__).resolve().parents[3]
FIDELITY = ROOT / "docs" / "fidelity.md"


@pytest.mark.slow
def test_fidelity_tables_are_what_the_study_prints():
    text = FIDELITY.read_text()
    sections = study_sections(run_study(None))
    assert set(sections) == set(SECTIONS)
    filled = fill_sections(text, sections)
    diff = "\n".join(
        difflib.unified_diff(
            text.splitlines(),
            filled.splitlines(),
            "docs/fidelity.md",
            "seatopt study --markdown",
            lineterm="",
            n=1,
        )
    )
    assert filled == text, (
        "docs/fidelity.md is stale; run "
        "`seatopt study --output-dir '' --markdown docs/fidelity.md`\n" + diff
    )


def test_fill_sections_replaces_only_between_markers():
    text = (
        "intro\n<!-- seatopt:a:begin -->\nold\nlines\n<!-- seatopt:a:end -->\n"
        "outro 1.23\n<!-- seatopt:b:begin -->\n<!-- seatopt:b:end -->\n"
    )
    new = fill_sections(text, {"a": "| x |\n|---|\n| 1 |", "b": "B"})
    assert new == (
        "intro\n<!-- seatopt:a:begin -->\n| x |\n|---|\n| 1 |\n"
        "<!-- seatopt:a:end -->\noutro 1.23\n<!-- seatopt:b:begin -->\nB\n"
        "<!-- seatopt:b:end -->\n"
    )
    assert fill_sections(new, {"a": "| x |\n|---|\n| 1 |", "b": "B"}) == new  # idempotent
    assert stale_sections(new, {"a": "| x |\n|---|\n| 1 |", "b": "C"}) == ["b"]


def test_missing_markers_are_an_error():
    with pytest.raises(InvalidInputError) as info:
        fill_sections("no markers here", {"methods": "x"})
    assert info.value.field == "methods"

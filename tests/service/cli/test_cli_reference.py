"""docs/cli.md cannot drift from the command line (issue 21, acceptance 5): its reference
section is what the CLI generates, every command and option appears in the page, every
``seatopt`` line of the page parses, and every command has an example."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import click

from service.cli import reference
from service.cli.main import build_parser, cli

PAGE = Path(__file__).resolve().parents[3] / "docs" / "cli.md"


def _examples() -> list[list[str]]:
    """The ``seatopt`` lines of the page's sh blocks, as words (comments off)."""
    text = PAGE.read_text()
    lines = []
    for block in re.findall(r"```sh\n(.*?)```", text, flags=re.S):
        for line in block.splitlines():
            words = shlex.split(line, comments=True)
            if words and words[0] == "seatopt":
                lines.append(words[1:])
    return lines


def test_the_reference_section_is_generated_from_the_cli():
    text = PAGE.read_text()
    assert reference.fill(text, reference.reference()) == text, (
        "docs/cli.md is stale: run python -m service.cli.reference docs/cli.md"
    )
    assert reference.main(["--check", str(PAGE)]) == 0


def test_a_stale_page_is_caught(tmp_path, capsys):
    stale = tmp_path / "cli.md"
    stale.write_text(PAGE.read_text().replace("| `--speed` FLOAT |", "| `--sped` FLOAT |"))
    assert reference.main(["--check", str(stale)]) == 1
    assert "stale" in capsys.readouterr().err


def test_every_command_and_option_is_on_the_page():
    text = PAGE.read_text()
    seen = 0
    for path, cmd, _ctx in reference.commands(cli):
        assert f"`{path}`" in text, path
        for p in cmd.params:
            for opt in (*p.opts, *p.secondary_opts):
                if opt.startswith("-"):
                    assert f"`{opt}`" in text, f"{path} {opt}"
                    seen += 1
    assert seen > 100  # the walk did reach the options


def test_every_command_line_of_the_page_parses_and_every_command_has_an_example():
    parser = build_parser()
    leaves = {
        path.removeprefix("seatopt ")
        for path, cmd, _ in reference.commands(cli)
        if not isinstance(cmd, click.Group)
    }
    covered = set()
    for argv in _examples():
        ns = parser.parse_args(argv)
        assert callable(ns.func)
        covered.add(ns.command.removeprefix("seatopt "))
    assert leaves <= covered, f"commands without an example: {sorted(leaves - covered)}"

"""The command reference of ``docs/cli.md``, generated from the command line itself.

``python -m service.cli.reference docs/cli.md`` rewrites the page's generated section
(between ``<!-- seatopt:cli-reference:begin -->`` and ``...:end -->``); ``--check``
only tells whether it is current (a test runs it), so the page cannot drift from the CLI.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path

import click

__all__ = ["BEGIN", "END", "commands", "reference", "fill", "main"]

BEGIN = "<!-- seatopt:cli-reference:begin -->"
END = "<!-- seatopt:cli-reference:end -->"


def commands(
    cmd: click.Command, path: str = "seatopt", parent: click.Context | None = None
) -> Iterator[tuple[str, click.Command, click.Context]]:
    """Every command and group under ``cmd``, with its path and a context, in help order."""
    ctx = click.Context(cmd, info_name=path.rsplit(" ", 1)[-1], parent=parent)
    yield path, cmd, ctx
    if isinstance(cmd, click.Group):
        for name in cmd.list_commands(ctx):
            sub = cmd.get_command(ctx, name)
            if sub is not None and not sub.hidden:
                yield from commands(sub, f"{path} {name}", ctx)


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _default(p: click.Parameter, ctx: click.Context) -> str:
    if isinstance(p, click.Option) and p.is_flag and not p.secondary_opts:
        return ""
    if isinstance(p, click.Option) and isinstance(p.show_default, str):
        return p.show_default
    if getattr(p, "multiple", False):
        return ""
    value = p.default
    if callable(value) or value is None or value == () or p.required:
        return ""
    if isinstance(value, (tuple, list)):
        return " ".join(str(v) for v in value)
    return "''" if value == "" else str(value)


def _option_row(p: click.Parameter, ctx: click.Context) -> str:
    names = ", ".join(f"`{o}`" for o in (*p.opts, *p.secondary_opts))
    if isinstance(p, click.Option) and not p.is_flag and not isinstance(p.type, click.Choice):
        names += f" {_cell(p.make_metavar(ctx))}"
    what = p.help if isinstance(p, click.Option) and p.help else ""
    if isinstance(p.type, click.Choice):
        what = (
            (what + "; " if what else "") + "one of " + ", ".join(f"`{c}`" for c in p.type.choices)
        )
    default = _default(p, ctx)
    return f"| {names} | {_cell(what)} | {f'`{default}`' if default else ''} |"


def reference(root: click.Group | None = None) -> str:
    """The Markdown reference of every command: usage, description, arguments, options."""
    if root is None:
        from service.cli.main import cli

        root = cli
    out: list[str] = []
    for path, cmd, ctx in commands(root):
        depth = path.count(" ")
        out.append(f"{'#' * min(2 + depth, 4)} `{path}`\n")
        pieces = " ".join(cmd.collect_usage_pieces(ctx))
        out.append(f"```text\n{path} {pieces}\n```\n")
        if cmd.help:
            out.append(" ".join(cmd.help.split()) + "\n")
        args = [p for p in cmd.params if isinstance(p, click.Argument)]
        for a in args:
            choices = (
                " (one of " + ", ".join(f"`{c}`" for c in a.type.choices) + ")"
                if isinstance(a.type, click.Choice)
                else ""
            )
            default = "" if a.required or a.default is None else f", default `{a.default}`"
            out.append(f"- argument `{a.human_readable_name}`{choices}{default}\n")
        opts = [p for p in cmd.params if isinstance(p, click.Option) and not p.hidden]
        if opts:
            out.append("| option | meaning | default |\n| --- | --- | --- |")
            out.extend(_option_row(p, ctx) for p in opts)
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def fill(page: str, text: str) -> str:
    """``page`` with its generated section replaced by ``text``."""
    if BEGIN not in page or END not in page:
        raise ValueError(f"the page has no {BEGIN} ... {END} section")
    head, rest = page.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{BEGIN}\n{text}{END}{tail}"


def main(argv: list[str] | None = None) -> int:
    """``python -m service.cli.reference [--check] PAGE``."""
    args = list(sys.argv[1:] if argv is None else argv)
    check = "--check" in args
    paths = [a for a in args if a != "--check"] or ["docs/cli.md"]
    page = Path(paths[0])
    text = page.read_text()
    new = fill(text, reference())
    if check:
        if new != text:
            print(
                f"{page}: the command reference is stale: run python -m service.cli.reference "
                f"{page}",
                file=sys.stderr,
            )
            return 1
        return 0
    page.write_text(new)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

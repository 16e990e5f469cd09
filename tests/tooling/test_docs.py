"""The examples of the README and of the documentation pages work.

* A Python block preceded by the line ``<!-- docs-test: run -->`` is run.
* A shell block preceded by ``<!-- docs-test: http -->`` holds one ``curl``
  request, which is sent to the app (FastAPI's test client) and must succeed.
* Every ``seatopt`` command line in any shell block must parse with the CLI's
  own parser.
* The API reference's page of the public face names every ``optim.__all__``.
"""

from __future__ import annotations

import importlib
import json
import re
import shlex
from dataclasses import dataclass
from pathlib import Path

import pytest

import optim

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
FENCE = re.compile(r"^```(\w*)\s*$")
MARK = re.compile(r"^<!-- docs-test: (\w+) -->$")
SHELLS = ("sh", "bash", "console", "shell")


@dataclass(frozen=True)
class Block:
    path: Path
    line: int  # 1-based line of the opening fence
    lang: str
    mark: str | None
    code: str

    @property
    def id(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


def blocks(path: Path) -> list[Block]:
    """The fenced code blocks of a Markdown file, each with its docs-test mark."""
    out: list[Block] = []
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        mark = MARK.match(lines[i - 1]) if i else None
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        code = "\n".join(lines[i + 1 : j])
        out.append(Block(path, i + 1, m.group(1), mark.group(1) if mark else None, code))
        i = j + 1
    return out


ALL = [b for p in PAGES for b in blocks(p)]
RUNNABLE = [b for b in ALL if b.mark == "run"]
HTTP = [b for b in ALL if b.mark == "http"]
SHELL = [b for b in ALL if b.lang in SHELLS]


def test_the_examples_are_found():
    marks = {b.mark for b in ALL if b.mark}
    assert marks <= {"run", "http"}, f"unknown docs-test marks: {marks}"
    assert any(b.path.name == "README.md" for b in RUNNABLE), "the README's library example"
    assert any(b.path.name == "README.md" for b in HTTP), "the README's HTTP example"
    assert any(b.path.parent.name == "docs" for b in RUNNABLE)
    assert all(b.lang == "python" for b in RUNNABLE)


@pytest.mark.parametrize("block", RUNNABLE, ids=lambda b: b.id)
def test_python_example_runs(block, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # whatever an example writes lands here
    code = compile(block.code, block.id, "exec")
    exec(code, {"__name__": "__docs_example__"})


def build_parser():
    """The CLI's parser, wherever the ``service.cli`` package keeps it."""
    for name in ("service.cli.main", "service.cli"):
        try:
            module = importlib.import_module(name)
        except ImportError:
            continue
        if hasattr(module, "build_parser"):
            return module.build_parser()
    raise AssertionError("no build_parser in service.cli.main or service.cli")


def command_lines(code: str) -> list[list[str]]:
    """Each simple command of a shell block, as words (comments, env assignments off)."""
    out = []
    # a newline outside quotes ends a command, like ; && | &
    lexer = shlex.shlex(code.replace("\\\n", " "), posix=True, punctuation_chars=";&|\n")
    lexer.whitespace = " \t\r"
    lexer.whitespace_split = True
    lexer.commenters = ""  # shlex's comments would swallow the newline that ends the command
    words: list[str] = []
    comment = False
    for tok in [*lexer, ";"]:
        if tok and set(tok) <= set(";&|\n"):
            if words:
                out.append(words)
            words = []
            comment = comment and "\n" not in tok
        elif comment or tok.startswith("#"):
            comment = True
        else:
            words.append(tok)
    return [w for w in (strip_env(c) for c in out) if w]


def strip_env(words: list[str]) -> list[str]:
    i = 0
    while i < len(words) and re.match(r"^[A-Z_][A-Z0-9_]*=", words[i]):
        i += 1
    return words[i:]


def seatopt_commands() -> list[tuple[str, list[str]]]:
    found = []
    for b in SHELL:
        for words in command_lines(b.code):
            if Path(words[0]).name == "seatopt":
                found.append((b.id, words[1:]))
    return found


def test_command_lines_are_split_like_a_shell():
    assert command_lines(
        "A=1 B=2 seatopt x --y 'a b'  # note\nseatopt p; seatopt q && echo r &\n"
        "seatopt s \\\n  --t 1 | tee out"
    ) == [
        ["seatopt", "x", "--y", "a b"],
        ["seatopt", "p"],
        ["seatopt", "q"],
        ["echo", "r"],
        ["seatopt", "s", "--t", "1"],
        ["tee", "out"],
    ]


def test_every_seatopt_command_line_parses():
    commands = seatopt_commands()
    assert len(commands) >= 15, commands  # the CLI page alone has more
    parser = build_parser()
    bad = []
    for where, argv in commands:
        try:
            parser.parse_args(argv)
        except SystemExit:
            bad.append(f"{where}: seatopt {shlex.join(argv)}")
    assert bad == []


def test_a_wrong_command_line_is_caught():
    with pytest.raises(SystemExit):
        build_parser().parse_args(["optimise", "--no-such-option"])


def curl_request(code: str) -> tuple[str, str, object]:
    """Method, path and JSON body of the one ``curl`` command in ``code``."""
    (words,) = [w for w in command_lines(code) if w[0] == "curl"]
    method, path, body = "GET", None, None
    it = iter(words[1:])
    for w in it:
        if w in ("-d", "--data"):
            body = json.loads(next(it))
            method = "POST" if method == "GET" else method
        elif w == "-X":
            method = next(it)
        elif w == "-H":
            next(it)
        elif not w.startswith("-"):
            path = "/" + w.split("/", 1)[1]
    assert path, words
    return method, path, body


@pytest.mark.parametrize("block", HTTP, ids=lambda b: b.id)
def test_http_example_answers(block, tmp_path, monkeypatch):
    from fastapi.testclient import TestClient

    from service.app import create_app

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SEATOPT_JOB_DB", str(tmp_path / "jobs.sqlite3"))
    method, path, body = curl_request(block.code)
    response = TestClient(create_app()).request(method, path, json=body)
    assert response.status_code == 200, response.text


def test_the_reference_names_the_whole_public_face():
    page = (ROOT / "docs" / "reference" / "optim.md").read_text()
    missing = [n for n in optim.__all__ if n != "__version__" and f"`{n}`" not in page]
    assert missing == []

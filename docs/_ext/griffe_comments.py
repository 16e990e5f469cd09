"""A griffe extension: ``#:`` comments above an attribute are its docstring.

optim documents its constants the Sphinx way, with ``#:`` comment lines just
above the assignment; griffe reads only string literals after it. This
extension (listed in ``mkdocs.yml``) gives such an attribute the comment's text
as its docstring, so the API reference shows it and cross-references to it
resolve.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path
from typing import Any

from griffe import Attribute, Docstring, Extension


@cache
def _lines(path: str) -> tuple[str, ...]:
    return tuple(Path(path).read_text().splitlines())


class CommentDocstrings(Extension):
    """Read ``#:`` comment blocks above attributes into their docstrings."""

    def on_attribute_instance(self, *, node: ast.AST | Any, attr: Attribute, **kwargs: Any) -> None:
        if attr.docstring is not None or attr.lineno is None:
            return
        lines = _lines(str(attr.filepath))
        i = attr.lineno - 2  # the line above the assignment, 0-based
        block: list[str] = []
        while i >= 0 and lines[i].strip().startswith("#:"):
            block.insert(0, lines[i].strip()[2:].strip())
            i -= 1
        if block:
            attr.docstring = Docstring(
                "\n".join(block), lineno=i + 2, endlineno=attr.lineno - 1, parent=attr
            )

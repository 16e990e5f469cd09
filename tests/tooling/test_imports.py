"""Tooling checks of the whole tree's imports: no circle, service's layers, no private
name crossing a file.

Imports are read from the source (any depth, also inside functions), so a lazy
import that closes a circle counts as one.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("optim", "service")

#: service's layers, low to high: a module imports only from its own layer or lower.
SERVICE_LAYERS: dict[str, int] = {
    "config": 0,
    "problems": 0,
    "schemas": 0,
    "operations": 1,
    "jobs": 2,
    "api": 3,
    "app": 4,
    "cli": 5,
}
#: What each layer of service must never import.
SERVICE_FORBIDDEN: dict[str, tuple[str, ...]] = {
    "config": ("fastapi", "starlette"),
    "problems": ("fastapi", "starlette"),
    "schemas": ("fastapi", "starlette"),
    "operations": ("fastapi", "starlette"),
    "jobs": ("fastapi", "starlette"),
}


def module_of(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def is_module(name: str) -> bool:
    base = ROOT / Path(*name.split("."))
    return base.with_suffix(".py").exists() or (base / "__init__.py").exists()


def project_files(*tops: str) -> list[Path]:
    return sorted(p for top in tops for p in (ROOT / top).rglob("*.py"))


def imports(path: Path, module: str | None = None) -> list[tuple[str, str | None, ast.AST]]:
    """(module, imported name or None, node) of every import of ``path``, the module
    ``module`` (default: the module ``path`` is in the checkout)."""
    me = module or module_of(path)
    package = me if path.name == "__init__.py" else me.rpartition(".")[0]
    out: list[tuple[str, str | None, ast.AST]] = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [(a.name, None, node) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            out += [(base, a.name, node) for a in node.names]
    return out


def edges(path: Path, module: str | None = None) -> set[str]:
    """Project modules ``path`` imports (``from a import b`` is ``a.b`` when b is a module).

    Importing ``a.b.c`` also runs ``a/b/__init__.py``; that adds no edge because
    every subpackage face imports nothing (tested below).
    """
    out = set()
    for mod, name, _ in imports(path, module):
        if mod.split(".")[0] not in PACKAGES:
            continue
        out.add(f"{mod}.{name}" if name and is_module(f"{mod}.{name}") else mod)
    return out


def test_subpackage_faces_import_nothing_of_the_project():
    """Importing one module of a package must not load the whole package (nor hide a
    loop face -> submodule -> face); only the top face ``optim`` re-exports."""
    faces = [p for p in project_files(*PACKAGES) if p.name == "__init__.py"]
    faces = [p for p in faces if p.parent != ROOT / "optim"]
    assert len(faces) > 10
    for face in faces:
        assert edges(face) == set(), face


def graph() -> dict[str, set[str]]:
    return {module_of(p): edges(p) for p in project_files(*PACKAGES)}


def circles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module, or a self-import."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
            if w not in g:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in g.get(v, ()):
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def test_the_import_graph_has_no_circle():
    assert circles(graph()) == []


def test_the_circle_check_can_fail():
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"a": {"a"}}) == [["a"]]
    assert circles({"a": {"b"}, "b": set()}) == []


def service_layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "face"


def layer_violations(path: Path, module: str | None = None) -> list[str]:
    me = module or module_of(path)
    mine = service_layer(me)
    out = []
    for mod, _, _ in imports(path, me):
        top = mod.split(".")[0]
        if top in SERVICE_FORBIDDEN.get(mine, ()):
            out.append(f"{me} imports {mod}")
        if top != "service" or mod == "service":
            continue
        theirs = service_layer(mod)
        if SERVICE_LAYERS[theirs] > SERVICE_LAYERS[mine]:
            out.append(f"{me} ({mine}) imports {mod} ({theirs}), a layer above")
    return out


SERVICE_MODULES = [
    p for p in project_files("service") if p.parent != ROOT / "service" or p.stem in SERVICE_LAYERS
]


def test_every_top_module_of_service_is_a_layer():
    tops = {p.stem for p in (ROOT / "service").glob("*.py") if p.stem != "__init__"}
    tops |= {p.name for p in (ROOT / "service").iterdir() if (p / "__init__.py").exists()}
    assert tops <= set(SERVICE_LAYERS), tops - set(SERVICE_LAYERS)


@pytest.mark.parametrize("path", SERVICE_MODULES, ids=lambda p: module_of(p))
def test_service_modules_import_only_their_layer_or_lower(path):
    assert layer_violations(path) == []


def test_the_service_layer_check_can_fail(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text("import fastapi\nfrom service.api.deps import manager\n")
    found = layer_violations(probe, "service.operations._probe_for_layer_test")
    assert "service.operations._probe_for_layer_test imports fastapi" in found
    assert any("(operations) imports service.api.deps (api), a layer above" in v for v in found)


#: Top packages whose private names must stay in their file (tests and bench too).
CHECKED = (*PACKAGES, "tests", "bench")


def _dotted(node: ast.AST) -> list[str] | None:
    """``a.b.c`` of a chain of names and attributes, or None."""
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if not isinstance(node, ast.Name):
        return None
    return [node.id, *reversed(parts)]


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_uses(path: Path, module: str | None = None) -> list[str]:
    """Private names of another project file that ``path`` imports or reads.

    Caught: ``from m import _x``, ``import m._x``, ``alias._x`` and longer chains
    (``optim.physics.compiled._state``, ``physics.response._x``) through any name
    bound to a project module or to a name imported from one (a class's private
    members too), and ``getattr``/``setattr``/``monkeypatch.setattr`` with a
    private name in a string. Not caught: private attributes of an object whose
    type is only known at run time (``obj._x`` of a local variable).
    """
    out = []
    bound: dict[str, str] = {}  # local name -> the project path it stands for
    for mod, name, node in imports(path, module):
        if mod.split(".")[0] not in CHECKED:
            continue
        target = f"{mod}.{name}" if name else mod
        if any(_private(p) for p in target.split(".")):
            out.append(f"line {node.lineno}: imports {target}")
        assert isinstance(node, ast.Import | ast.ImportFrom)
        for a in node.names:
            if name is None and a.name == mod:
                bound[a.asname or mod.split(".")[0]] = mod if a.asname else mod.split(".")[0]
            elif name == a.name:
                bound[a.asname or a.name] = target
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            chain = _dotted(node)
            if chain and chain[0] in bound:
                full = ".".join([bound[chain[0]], *chain[1:]])
                out.append(f"line {node.lineno}: reads {full}")
        elif isinstance(node, ast.Call) and len(node.args) >= 2:
            func = _dotted(node.func)
            target, attr = _dotted(node.args[0]), node.args[1]
            if (
                func
                and func[-1] in ("getattr", "setattr", "delattr")
                and target
                and target[0] in bound
                and isinstance(attr, ast.Constant)
                and isinstance(attr.value, str)
                and _private(attr.value)
            ):
                full = ".".join([bound[target[0]], *target[1:], attr.value])
                out.append(f"line {node.lineno}: {func[-1]} {full}")
    return out


@pytest.mark.parametrize(
    "path",
    project_files("optim", "service", "tests", "bench"),
    ids=lambda p: str(p.relative_to(ROOT)),
)
def test_no_private_name_crosses_a_file(path):
    assert private_uses(path) == []


def test_the_private_name_check_can_fail(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text(
        "from optim.physics import response\n"
        "from optim.physics.response import _x\n"
        "import optim.physics.compiled as c\n"
        "import optim.physics.model\n"
        "from optim import physics\n"
        "from optim.solvers.nlp import DesignNLP\n"
        "from tests.optim.doe.test_rsm import _helper\n"
        "response._ratios(1)\n"
        "c._state\n"
        "optim.physics.model._MASSES\n"
        "physics.response._y\n"
        "DesignNLP._start\n"
        "monkeypatch.setattr(c, '_BLOCK', 1)\n"
        "getattr(response, '_z')\n"
        "self._mine\n"
    )
    found = private_uses(probe, "tests.probe")
    assert sorted(found, key=lambda s: int(s.split()[1].rstrip(":"))) == [
        "line 2: imports optim.physics.response._x",
        "line 7: imports tests.optim.doe.test_rsm._helper",
        "line 8: reads optim.physics.response._ratios",
        "line 9: reads optim.physics.compiled._state",
        "line 10: reads optim.physics.model._MASSES",
        "line 11: reads optim.physics.response._y",
        "line 12: reads optim.solvers.nlp.DesignNLP._start",
        "line 13: setattr optim.physics.compiled._BLOCK",
        "line 14: getattr optim.physics.response._z",
    ]

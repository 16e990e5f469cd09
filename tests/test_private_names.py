"""Tooling check: no private name of :mod:`optim` is used outside its own module.

A name with a leading underscore is its module's own; a helper another file
needs is public, with a docstring. The check reads every Python file of
``optim/``, ``tests/`` and ``bench/`` and reports ``from optim.x import _name``
and ``module._name`` where ``module`` is an imported module of optim.
(``service/`` is checked by its own test once its helpers have a public home.)
"""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TREES = ("optim", "tests", "bench")


def _module(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


OPTIM_MODULES = {_module(p) for p in (ROOT / "optim").rglob("*.py")}


def private_uses(source: str, here: str, label: str) -> list[str]:
    """Where ``source`` (module ``here``, shown as ``label``) uses a private
    name of another module of optim."""
    tree = ast.parse(source)
    modules: dict[str, str] = {}  # local name -> optim module it is bound to
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "optim":
                    local = a.asname or a.name.split(".")[0]
                    modules[local] = a.name if a.asname else "optim"
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "optim":
            for a in node.names:
                full = f"{node.module}.{a.name}"
                if a.name.startswith("_") and not a.name.startswith("__") and node.module != here:
                    out.append(f"{label}:{node.lineno}: from {node.module} import {a.name}")
                if full in OPTIM_MODULES:
                    modules[a.asname or a.name] = full
    for node in ast.walk(tree):
        if not isinstance(node, ast.Attribute) or not node.attr.startswith("_"):
            continue
        if node.attr.startswith("__"):
            continue
        base = node.value
        while isinstance(base, ast.Attribute):
            base = base.value
        if isinstance(base, ast.Name) and base.id in modules and modules[base.id] != here:
            out.append(f"{label}:{node.lineno}: {base.id}....{node.attr}")
    return out


def test_no_private_name_of_optim_is_used_across_files():
    found = [
        use
        for tree in TREES
        for p in sorted((ROOT / tree).rglob("*.py"))
        for use in private_uses(p.read_text(), _module(p), str(p.relative_to(ROOT)))
    ]
    assert found == [], "make these public (with a docstring) or stop using them:\n" + "\n".join(
        found
    )


def test_the_check_sees_both_forms_and_a_module_its_own_names():
    probe = (
        "import optim.physics.response as r\n"
        "from optim.physics import response\n"
        "from optim.solvers.dispatch import _jsonable\n"
        "response._NAMES, r._NAMES\n"
    )
    assert len(private_uses(probe, "tests.probe", "probe")) == 3
    assert private_uses(probe, "optim.physics.response", "probe") == [
        "probe:3: from optim.solvers.dispatch import _jsonable"
    ]

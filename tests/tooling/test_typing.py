"""Tooling check: ``mypy`` over ``optim`` and ``service`` reports no errors.

The configuration is ``[tool.mypy]`` in pyproject.toml (the files checked, the
pydantic plugin, the third-party libraries without types). About 30-60 s on a
cold cache (``.mypy_cache``, git-ignored); a few seconds when warm. Deselect with
``-m 'not tooling'``.
"""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

pytestmark = pytest.mark.tooling


def test_mypy_reports_no_errors():
    # a subprocess, so that mypy's run shares no state with the tests; from the
    # project root, where the configuration's relative `files` are resolved
    proc = subprocess.run(
        [sys.executable, "-m", "mypy", "--config-file", "pyproject.toml"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, f"mypy found errors:\n{proc.stdout}{proc.stderr}"
    assert "Success: no issues found" in proc.stdout, proc.stdout

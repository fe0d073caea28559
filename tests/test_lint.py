"""The linters CI runs, run by the suite too: ruff and mypy (configured in pyproject.toml) find nothing.

A failure shows the tool's own report, file and line first.
"""
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def run_tool(module: str, *args: str) -> subprocess.CompletedProcess:
    """``python -m module args`` from the repository root (where pyproject.toml configures it)."""
    if importlib.util.find_spec(module) is None:
        pytest.fail(f"{module} is not installed: pip install -e '.[test]' installs the linters with the tests")
    return subprocess.run([sys.executable, "-m", module, *args], cwd=REPO, capture_output=True, text=True,
                          check=False)


def test_ruff_finds_nothing():
    result = run_tool("ruff", "check", ".", "--no-cache", "--output-format", "concise")
    assert result.returncode == 0, f"ruff check . found problems:\n{result.stdout}{result.stderr}"


def test_mypy_finds_nothing(tmp_path_factory):
    cache = tmp_path_factory.getbasetemp() / "mypy-cache"
    result = run_tool("mypy", "--cache-dir", str(cache))
    assert result.returncode == 0, f"mypy found problems:\n{result.stdout}{result.stderr}"
    assert "Success: no issues found" in result.stdout, result.stdout

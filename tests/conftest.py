"""Fixtures shared by several test files (the input texts themselves: tests/input_files.py)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from input_files import saloon_four_cases
from models.runtime.paths import PROJECT_ROOT


@pytest.fixture
def saloon_study(tmp_path):
    """Write the four-case saloon study (tests/input_files.py) into the test's folder:
    ``saloon_study(name="saloon4", kerb=1.0, pothole=1.5)`` -> the path of ``<name>.toml``,
    its kerb and pothole events ``kerb`` and ``pothole`` s long."""

    def write(name: str = "saloon4", kerb: float = 1.0, pothole: float = 1.5) -> Path:
        path = tmp_path / f"{name}.toml"
        path.write_text(saloon_four_cases(kerb, pothole))
        return path

    return write


@pytest.fixture
def durability_process():
    """Run ``durability ARGS`` (the project's .venv) in a process of its own from the project's
    folder: ``durability_process(*args, timeout=300)`` -> its CompletedProcess (text output)."""

    def run(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(PROJECT_ROOT / ".venv" / "bin" / "durability"), *args],
            cwd=PROJECT_ROOT,
            capture_output=True,
            text=True,
            timeout=timeout,
        )

    return run

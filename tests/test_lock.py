"""tools/check_lock.py: the shipped lock holds against pyproject.toml; a doctored one fails with
exit 2 and one line naming the package and the problem."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

from models.runtime.paths import PROJECT_ROOT

LOCK = PROJECT_ROOT / "requirements.lock"
PYPROJECT = PROJECT_ROOT / "pyproject.toml"


def check_lock(lock: Path) -> tuple[int, str]:
    done = subprocess.run(
        [
            sys.executable,
            str(PROJECT_ROOT / "tools" / "check_lock.py"),
            "--lock",
            str(lock),
            "--pyproject",
            str(PYPROJECT),
        ],
        capture_output=True,
        text=True,
    )
    return done.returncode, done.stderr


def doctored(tmp_path: Path, pattern: str, replacement: str) -> Path:
    """The shipped lock with the one match of pattern (a multi-line regex) replaced."""
    text, count = re.subn(pattern, replacement, LOCK.read_text(), flags=re.MULTILINE)
    assert count == 1, pattern
    path = tmp_path / "requirements.lock"
    path.write_text(text)
    return path


def block(name: str) -> str:
    """A regex for one pin's lines: its `name==version` line and the indented ones under it."""
    return rf"^{name}==\S+ \\\n(?:    .*\n)*"


def test_shipped_lock_holds():
    assert check_lock(LOCK) == (0, "")


@pytest.mark.parametrize(
    ("pattern", "replacement", "line"),
    [
        (
            r"^numpy==1\.26\.4 ",
            "numpy==2.0.2 ",
            "requirements.lock: numpy==2.0.2 is outside the range of pyproject.toml "
            "(numpy<2,>=1.26)",
        ),
        (
            block("scipy"),
            "",
            "requirements.lock: scipy: required by pyproject.toml (scipy>=1.11) but not pinned",
        ),
        (
            r"^(tqdm==4\.70\.2) \\\n(?:    --hash=.*\n)+",
            r"\1\n",
            "requirements.lock: tqdm==4.70.2 has no hash",
        ),
        (
            r"\Z",
            "six==1.17.0 --hash=sha256:" + 64 * "0" + "\n",
            "requirements.lock: six==1.17.0 is neither required by pyproject.toml "
            "nor a dependency of a pinned package",
        ),
        (
            r"^(pytest==)",
            r"pytest>=7.4\n\1",
            "requirements.lock: pytest>=7.4 is not pinned to one version with ==",
        ),
    ],
    ids=["version-outside-range", "package-missing", "pin-without-hash", "unrequired-pin", "range"],
)
def test_doctored_lock_fails_with_one_line(tmp_path, pattern, replacement, line):
    assert check_lock(doctored(tmp_path, pattern, replacement)) == (2, line + "\n")

"""The default run (``durability run``, models/runs/default.toml) writes the recorded bytes.

Every artifact, provenance file and report page of the default run, on two worker processes,
against tests/data/default-run.sha256 (recorded before the code moved into domain packages):
a move, a rename or a clean-up changes no result. A deliberate change of results re-records the
manifest (tools/artifact_manifest.py says how). About a minute on two idle cores.
"""

from __future__ import annotations

import subprocess
import sys

from models.runtime.paths import PROJECT_ROOT

MANIFEST = PROJECT_ROOT / "tests" / "data" / "default-run.sha256"
TOOL = PROJECT_ROOT / "tools" / "artifact_manifest.py"


def test_default_run_writes_the_recorded_bytes(tmp_path, durability_process):
    build = tmp_path / "build"
    run = durability_process("--quiet", "run", "--jobs", "2", "--build", str(build), timeout=900)
    assert run.returncode == 0, run.stderr
    check = subprocess.run(
        [sys.executable, str(TOOL), str(build), "--check", str(MANIFEST)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert check.stdout == "" and check.returncode == 0, check.stdout + check.stderr

"""``durability run --jobs N``: the plan's steps on N worker processes write the same bytes as
Make's rules (one process per step) and as the serial run; the scheduler's order starts the
longest chains first and never runs a step before the steps writing its inputs.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from models.runtime.paths import PROJECT_ROOT
from pipeline.plan import default_plan, load_run
from pipeline.runner import step_graph

DUR = PROJECT_ROOT / ".venv" / "bin" / "durability"
SALOON_RUN = PROJECT_ROOT / "studies" / "runs" / "saloon.toml"


def _artifacts(build: Path) -> dict[str, bytes]:
    """Every artifact and provenance file below ``build`` (not its rules or options files), as
    bytes: nothing in them may depend on the run (wall times are printed, never stored)."""
    return {
        p.relative_to(build).as_posix(): p.read_bytes()
        for p in sorted(build.rglob("*"))
        if p.is_file() and not p.relative_to(build).as_posix().startswith(".")
    }


@pytest.mark.skipif(shutil.which("make") is None, reason="GNU make not installed")
def test_jobs_run_and_make_write_the_same_bytes(tmp_path, durability_process):
    saloon = ["--run", str(SALOON_RUN), "--build", str(tmp_path / "j")]
    jobs = durability_process("--quiet", "run", *saloon, "--jobs", "2")
    assert jobs.returncode == 0, jobs.stderr
    make = subprocess.run(
        ["make", "-C", str(PROJECT_ROOT), "--no-print-directory", f"BUILD={tmp_path / 'm'}"]
        + [f"RUN={SALOON_RUN}", f"DUR={DUR}", "STAMP=", "simulate"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert make.returncode == 0, make.stderr
    a, b = _artifacts(tmp_path / "j"), _artifacts(tmp_path / "m")
    assert len(a) == 8 and sorted(a) == sorted(b)  # 4 simulations, each npz + json
    assert [k for k in a if a[k] != b[k]] == []
    # and a second run with jobs finds everything up to date
    again = durability_process("run", *saloon, timeout=120)
    assert again.returncode == 0 and "0 of 4 steps ran" in again.stderr, again.stderr


def test_longest_chains_start_first_and_inputs_come_first():
    steps = default_plan(load_run(), Path("/tmp/never-written"))
    needs, height = step_graph(steps)
    name = {s.name: i for i, s in enumerate(steps)}
    for i, deps in enumerate(needs):
        assert all(height[d] > height[i] for d in deps)  # a writer is higher than its reader
    # the flexible arm's chain gates everything after it: its mesh is the highest step, and
    # the reduction is above every simulation, whose stress chain is above the paper studies'
    assert height[name["mesh"]] == max(height)
    assert height[name["reduce"]] > max(h for s, h in zip(steps, height) if s.stage == "simulate")
    assert height[name["report"]] == 1
    sims = [i for i, s in enumerate(steps) if s.command == "simulate"]
    saloon = [i for i in sims if "saloon" in steps[i].name]
    corner = [
        i
        for i in sims
        if steps[i].name.startswith("simulate mpv-") and "paper" not in steps[i].name
    ]
    assert saloon and corner
    assert min(height[i] for i in corner) > max(height[i] for i in saloon)

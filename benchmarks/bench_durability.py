"""Wall time of the default durability run per stage, cold (empty build folder) and warm
(everything up to date), on this machine's cores; plus one event edited (only its dependents
rerun). The aim: the whole cold run under 90 s on 2 cores once the virtual environment exists.

Runs ``durability run --times`` (the same plan ``make durability`` executes, with one worker
process per core) into a fresh folder under /tmp, so the project's own build/ is left alone.
Prints one table (each stage's summed step time), the ratios cold / 90 s (the aim), the steps'
summed time / the cold wall time (how well the workers overlap) and warm / cold, and the load
average before and after (the machine may be shared).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DUR = Path(sys.executable).with_name("durability")
AIM_S = 90.0  # s, the default run on 2 cores


def timed_run(build: Path, run_file: Path, label: str) -> dict:
    times = build / f"times-{label}.json"
    t0 = time.perf_counter()
    subprocess.run(
        [
            str(DUR),
            "--quiet",
            "run",
            "--run",
            str(run_file),
            "--build",
            str(build),
            "--times",
            str(times),
        ],
        check=True,
        cwd=ROOT,
    )
    wall = time.perf_counter() - t0
    data = json.loads(times.read_text())
    data["process_seconds"] = wall
    return data


def main() -> int:
    tmp = Path(tempfile.mkdtemp(prefix="bench-durability-"))
    try:
        # a private copy of the pavé event, so that editing it touches nothing of the project
        events = tmp / "events"
        shutil.copytree(ROOT / "models" / "events", events)
        run_text = (
            (ROOT / "models" / "runs" / "default.toml")
            .read_text()
            .replace('events_dir = "models/events"', f'events_dir = "{events}"')
        )
        run_file = tmp / "run.toml"
        run_file.write_text(run_text)
        build = tmp / "build"
        load_before = os.getloadavg()
        cold = timed_run(build, run_file, "cold")
        warm = timed_run(build, run_file, "warm")
        pave = events / "pave.toml"
        pave.write_text(pave.read_text() + "\n")
        edit = timed_run(build, run_file, "edit")
        stages = list(dict.fromkeys(s["stage"] for s in cold["steps"]))
        load_after = os.getloadavg()
        print(
            f"cores: {len(os.sched_getaffinity(0))}; load average (1, 5, 15 min) before "
            + " ".join(f"{x:.2f}" for x in load_before)
            + ", after "
            + " ".join(f"{x:.2f}" for x in load_after)
        )
        print(f"{'stage':<10} {'cold s':>9} {'warm s':>9} {'pave edited s':>14}")
        for st in stages:
            row = [
                sum(s["seconds"] for s in d["steps"] if s["stage"] == st and s["ran"])
                for d in (cold, warm, edit)
            ]
            print(f"{st:<10} {row[0]:>9.2f} {row[1]:>9.2f} {row[2]:>14.2f}")
        print(
            f"{'whole run':<10} {cold['process_seconds']:>9.2f} {warm['process_seconds']:>9.2f}"
            f" {edit['process_seconds']:>14.2f}   (process wall time, imports included)"
        )
        ran_edit = [s["name"] for s in edit["steps"] if s["ran"]]
        print(
            f"steps rerun after the pave edit: {len(ran_edit)} of {len(edit['steps'])}: "
            + ", ".join(ran_edit)
        )
        print(f"ratio cold run / aim {AIM_S:.0f} s: {cold['process_seconds'] / AIM_S:.2f}")
        summed = sum(s["seconds"] for s in cold["steps"] if s["ran"])
        print(
            f"ratio steps' summed time / cold wall time: {summed / cold['process_seconds']:.2f}"
            f" ({summed:.1f} s of steps)"
        )
        print(f"ratio warm / cold: {warm['process_seconds'] / cold['process_seconds']:.3f}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

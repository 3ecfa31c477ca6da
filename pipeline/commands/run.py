"""``durability run``: the whole default chain (models/runs/default.toml), stale steps only.

Each step is the same sub-command a user (or Make) would type; ``--dry-run`` lists the command
lines of the stale steps, ``--make-rules FILE`` writes the plan as Make rules (what
``make durability`` includes) and runs nothing, ``--times FILE`` records each step's wall time.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from models.runtime.progress import say
from pipeline import runner
from pipeline.artifacts import write_bytes, write_json
from pipeline.checks import bounded_int
from pipeline.plan import Artifacts, add_run_arguments, default_plan, load_run

HELP = "the whole durability chain: mesh, reduce, simulate, stress, rainflow, fatigue, report"
ORDER = 90


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_run_arguments(p)
    p.add_argument("--force", action="store_true", help="run every step, stale or not")
    p.add_argument(
        "--dry-run",
        action="store_true",
        help="print the command lines of the steps that would run, run nothing",
    )
    p.add_argument(
        "--make-rules",
        type=Path,
        default=None,
        metavar="FILE",
        help="write the plan as GNU Make rules to FILE and run nothing",
    )
    p.add_argument(
        "--jobs",
        type=bounded_int(1, 256, "worker processes"),
        default=None,
        help="steps run at once, each in a worker process (default: one per core; 1: all "
        "in this process, in plan order)",
    )
    p.add_argument(
        "--times",
        type=Path,
        default=None,
        metavar="FILE",
        help="write each step's wall time (s) to FILE (JSON)",
    )


def run(args: argparse.Namespace) -> int:
    config = load_run(args.run)
    steps = default_plan(config, args.build)
    # each step's options file first (only the changed ones are rewritten), and the run file's
    # name in the build folder, so that Make rereads these rules after another run file's
    runner.write_options(steps, args.build, config.file)
    if args.make_rules is not None:
        mark = runner.run_mark(args.build)
        write_bytes(
            args.make_rules,
            runner.make_rules(
                steps, rules_file=args.make_rules, rules_inputs=(config.file, config.mission, mark)
            ).encode(),
        )
        say(f"run: wrote {len(steps)} rules to {args.make_rules}")
        return 0
    if args.dry_run:
        for s in runner.steps_to_run(steps, args.force):
            print(s.command_line())
        return 0
    t0 = time.perf_counter()
    jobs = args.jobs if args.jobs is not None else len(os.sched_getaffinity(0))
    results = runner.execute(steps, force=args.force, jobs=jobs)
    wall = time.perf_counter() - t0
    per_stage = runner.stage_seconds(results)
    if args.times is not None:
        write_json(
            args.times,
            {
                "wall_seconds": wall,
                "stages": dict(per_stage),
                "steps": [
                    {"name": r.step.name, "stage": r.step.stage, "ran": r.ran, "seconds": r.seconds}
                    for r in results
                ],
            },
        )
    ran = sum(r.ran for r in results)
    times = ", ".join(f"{k} {v:.1f} s" for k, v in per_stage.items())
    say(
        f"run: {ran} of {len(results)} steps ran in {wall:.1f} s"
        + (f" ({times})" if times else " (all up to date)")
        + f"; report {Artifacts(args.build, config).report}"
    )
    return 0

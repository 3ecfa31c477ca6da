"""``durability campaign``: a study of variants of one run, on Dask, resumable.

``durability campaign --study studies/smoke.toml [--scheduler tcp://HOST:PORT] [--workers N]
[--build DIR]`` writes ``DIR/campaigns/<study>/results.csv`` and ``index.html`` (machinery in
:mod:`pipeline.campaign`).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.campaign.driver import campaign_folder, run_campaign
from pipeline.campaign.study import load_study

HELP = "a study of variants of a run (studies/<name>.toml) on Dask: results.csv and index.html"
ORDER = 95


def add_cluster_arguments(p: argparse.ArgumentParser) -> None:
    """``--study``, ``--scheduler``, ``--workers``, ``--build`` (campaign and optimise)."""
    p.add_argument("--study", type=Path, required=True, help="study file (studies/<name>.toml)")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="a running dask scheduler (tcp://HOST:PORT) whose workers see the build "
        "folder at the same path; default: a LocalCluster on this machine",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="LocalCluster worker processes, one thread each (default: one per core; "
        "0: every step in this process, without Dask)",
    )
    p.add_argument(
        "--build",
        type=Path,
        default=Path("build"),
        help="build folder (default: build); the store of steps is DIR/store",
    )


def check_cluster_arguments(args: argparse.Namespace) -> None:
    if args.workers is not None and args.workers < 0:
        raise InputError(None, "--workers", "a number of workers >= 0", args.workers)
    if args.scheduler is not None and args.workers is not None:
        raise InputError(
            None,
            "--workers",
            "no --workers with --scheduler (the scheduler's workers run the steps)",
            args.workers,
        )


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_cluster_arguments(p)


def run(args: argparse.Namespace) -> int:
    check_cluster_arguments(args)
    study = load_study(args.study)
    build = Path(os.path.abspath(args.build))
    try:
        out = run_campaign(study, build, args.scheduler, args.workers)
    except KeyboardInterrupt:
        say(
            f"campaign {study.name}: interrupted; every finished step is kept, a rerun runs "
            "only the rest"
        )
        return 130
    m = out.meta
    say(
        f"campaign {study.name}: {m['cases']} cases, {m['steps_ran']} of {m['steps_total']} "
        f"steps ran ({m['steps_reused']} already done) in {m['wall_seconds']:.1f} s -> "
        f"{campaign_folder(build, study.name) / 'results.csv'}"
    )
    return 0

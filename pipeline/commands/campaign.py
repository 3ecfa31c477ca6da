"""``durability campaign``: a study of variants of one run, on Dask, resumable.

``durability campaign --study studies/smoke.toml [--scheduler tcp://HOST:PORT] [--workers N]
[--build DIR]`` writes ``DIR/campaigns/<study>/results.csv`` and ``index.html`` (machinery in
:mod:`pipeline.campaign`).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from models.runtime.progress import say
from pipeline.campaign.driver import run_campaign
from pipeline.campaign.study import load_study
from pipeline.options.cluster import add_cluster_arguments, check_cluster_arguments

HELP = "a study of variants of a run (studies/<name>.toml) on Dask: results.csv and index.html"
ORDER = 95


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
        f"{out.results}"
    )
    return 0

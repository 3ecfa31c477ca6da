"""``durability report``: the run's artifacts -> ``build/report/index.html`` (static page with its
PNG figures beside it) and ``build/damage/summary.json`` (contract: per model the mission's
``damage``, ``life_km``, ``critical_node``).

``durability report [--run models/runs/default.toml] [--build build]`` writes
``<build>/report/`` (the folder is the report's own: it is replaced whole).

The page's folder is written whole to a temporary folder and moved into place, so a failed
report leaves the previous one (or none), never half of one. A missing artifact is refused
before anything is written, naming every missing file and the command that makes it.
"""

from __future__ import annotations

import argparse
import os
import shutil
from pathlib import Path

from models.runtime.progress import say
from pipeline.artifacts import write_bytes, write_json
from pipeline.plan import Artifacts, add_run_arguments, load_run
from pipeline.stage_artifacts.report_inputs import gather
from stages.report.durability import damage_ratios, summary_json, write_report

HELP = "the durability report (HTML + figures) and build/damage/summary.json"
ORDER = 80


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_run_arguments(p)


def _fresh_dir(path: Path) -> Path:
    """An empty folder ``path`` with the umask's permissions (mkdtemp would make it 0700, and
    the report folder it becomes unreadable to anyone else)."""
    if path.exists():
        shutil.rmtree(path)
    path.mkdir()
    return path


def _swap_in(tmp: Path, final: Path) -> None:
    """Move the finished folder ``tmp`` onto ``final`` (the old one removed only after)."""
    old = None
    if final.exists():
        old = _fresh_dir(final.parent / f".{final.name}.old.{os.getpid()}")
        os.replace(final, old / final.name)
    os.replace(tmp, final)
    if old is not None:
        shutil.rmtree(old)


def run(args: argparse.Namespace) -> int:
    config = load_run(args.run)
    a = Artifacts(args.build, config)
    out = a.report
    data = gather(config, args.build)
    out.parent.parent.mkdir(parents=True, exist_ok=True)
    tmp = _fresh_dir(out.parent.parent / f".{out.parent.name}.tmp.{os.getpid()}")
    try:
        html = write_report(data, tmp)
        write_bytes(tmp / out.name, html.encode())
        write_json(a.summary, summary_json(data))
        _swap_in(tmp, out.parent)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    r = damage_ratios(data) if {"qvm", "fvm"} <= set(config.models) else {}
    say(
        f"report: {out} and {a.summary}"
        + (f"; damage QVM/FVM over the mission {r['mission']:.3g}" if r else "")
    )
    return 0

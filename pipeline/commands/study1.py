"""``durability study1``: the paper's study 1 from the four saloon runs: Figs 4a, 4b, 5a, 5b
(PNG) and the table of its findings in numbers (Markdown and JSON).

Reads ``<sim-dir>/saloon-{qvm,fvm}-{kerb,pothole,pothole-60mm}.npz`` (``durability simulate``,
or ``make simulate``) and writes ``<out-dir>/fig4a.png ... fig5b.png`` (and the 60 mm pothole's
``fig5a-60mm.png``, ``fig5b-60mm.png``), ``table.md``, ``table.json``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from models.config.params import Params
from models.road.events import Event
from models.runtime.progress import say
from pipeline.artifacts import (
    atomic_path,
    portable_path,
    portable_provenance,
    provenance,
    read_npz,
    write_bytes,
    write_json,
)
from pipeline.checks import build_folder
from stages import study1

HELP = "study 1 of the paper: QVM against FVM of the saloon, kerb and pothole (figures, table)"
ORDER = 70
MODELS = ("qvm", "fvm")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--sim-dir",
        type=Path,
        default=Path("build/sim"),
        help="folder of the saloon runs (default build/sim)",
    )
    p.add_argument(
        "--out-dir",
        type=build_folder,
        default=Path("build/study1"),
        help="folder for the figures and the table (default build/study1)",
    )


def run(args: argparse.Namespace) -> int:
    runs, inputs = {}, {}
    for model in MODELS:
        for event in study1.EVENTS:
            path = args.sim_dir / f"saloon-{model}-{event}.npz"
            runs[(model, event)] = read_npz(
                path, required=("time", "rr.road_z", "rr.wheel_z", "rr.body_z", "rr.tyre_force")
            )
            inputs[f"{model}-{event}"] = path
    measures, descriptions = {}, {}
    for event in study1.EVENTS:
        params = Params.load(Event.load(event).file)
        profile = params.section("profile")
        depth = profile.quantity("depth", "m") if profile.text("kind") == "pothole" else None
        measures[event] = study1.event_measures(runs[("qvm", event)], runs[("fvm", event)], depth)
        descriptions[event] = params.text("description")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    for stem, fig in study1.figures(runs, measures).items():
        with atomic_path(args.out_dir / f"{stem}.png") as tmp:
            fig.savefig(tmp, format="png", metadata={"Software": None})
        fig.clf()
    write_bytes(args.out_dir / "table.md", study1.markdown_table(measures, descriptions).encode())
    table = args.out_dir / "table.json"  # its provenance names folders as in any build folder
    result = provenance("study1", {"sim_dir": portable_path(args.sim_dir, table)}, inputs)
    result.update(measures=measures)
    write_json(table, portable_provenance(result, table))
    q, f = measures["kerb"]["qvm"], measures["kerb"]["fvm"]["rr"]
    say(
        f"study1: kerb sprung peak QVM {1e3 * q['sprung_peak_m']:.2f} mm, FVM rr "
        f"{1e3 * f['sprung_peak_m']:.2f} mm -> {args.out_dir}"
    )
    return 0

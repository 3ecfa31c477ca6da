"""``durability study1``: the paper's study 1 from the four saloon runs: Figs 4a, 4b, 5a, 5b
(PNG) and the table of its findings in numbers (Markdown and JSON).

Reads ``<sim-dir>/saloon-{qvm,fvm}-{kerb,pothole,pothole-60mm}.npz`` (``durability simulate``,
or ``make simulate``) and writes ``<out-dir>/fig4a.png ... fig5b.png`` (and the 60 mm pothole's
``fig5a-60mm.png``, ``fig5b-60mm.png``), ``table.md``, ``table.json``.
"""

from __future__ import annotations

import argparse

from models.config.params import Params
from models.road.events import Event
from models.runtime.progress import say
from pipeline.artifacts import read_npz
from pipeline.stage_artifacts.paper_study import add_out_dir, add_runs_folder, write_study
from stages import study1

HELP = "study 1 of the paper: QVM against FVM of the saloon, kerb and pothole (figures, table)"
ORDER = 70
MODELS = ("qvm", "fvm")


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_runs_folder(p, "--sim-dir", "build/sim", "the saloon runs")
    add_out_dir(p, "study1")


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
    write_study(
        args.out_dir,
        "study1",
        study1.figures(runs, measures),
        study1.markdown_table(measures, descriptions),
        {"sim_dir": args.sim_dir},
        inputs,
        measures,
    )
    q, f = measures["kerb"]["qvm"], measures["kerb"]["fvm"]["rr"]
    say(
        f"study1: kerb sprung peak QVM {1e3 * q['sprung_peak_m']:.2f} mm, FVM rr "
        f"{1e3 * f['sprung_peak_m']:.2f} mm -> {args.out_dir}"
    )
    return 0

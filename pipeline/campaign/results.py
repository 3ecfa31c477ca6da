"""A case's outputs, and the campaign's ``results.csv`` and ``index.html``.

A case with the fatigue chain gets its run's ``summary.json`` (the same function as the
report's, :func:`stages.report.durability.summary_json`, from the same fatigue artifacts); an
output key is a dotted path into it (a run of scope ``full`` adds ``strength_cases`` and
``arm_checks``, and ``strength_cases.<case>.utilisation``: its largest von Mises stress over its
allowable), ``arm.mass`` (kg, the flex artifact's), ``arm.damper_clearance`` (m, the generated
arm's packaging at the damper mount) or ``sim.<model>.<event>.<channel>.<max|min>`` (a
simulation channel's extreme, SI).
"""

from __future__ import annotations

import csv
import io
import math
import os
import shutil
import tempfile
from functools import partial
from pathlib import Path
from typing import Callable

import numpy as np

from models.runtime.errors import InputError
from pipeline.artifacts import read_npz, write_bytes, write_json
from pipeline.campaign.graph import CasePlan, Graph
from pipeline.campaign.study import Study
from pipeline.plan import Artifacts
from stages.report.summary_keys import summary_value

# what a campaign writes in its folder (the design loop's two last), each a file
OUTPUT_FILES = ("results.csv", "campaign.json", "index.html", "history.csv", "optimise.json")


def case_summary(plan: CasePlan) -> dict | None:
    """The case's ``summary.json`` (written into its folder), or None for a run without the
    fatigue chain."""
    from pipeline.stage_artifacts.fatigue import read_fatigue
    from pipeline.stage_artifacts.report_data import run_report_data
    from pipeline.stage_artifacts.report_inputs import (
        arm_checks,
        station_fatigue,
        strength_cases,
        yield_strength_of,
    )
    from stages.report.durability import summary_json

    run = plan.run
    if not getattr(run, "part", ""):
        return None
    a = Artifacts(plan.folder, run)
    fatigue = {m: read_fatigue(a, m, run.events) for m in run.models}
    stations = station_fatigue(run, a)  # fl beside fr when the run file asks
    beside_fr = [f for by in stations.values() for f in by.values()]
    for f in [*fatigue.values(), *beside_fr]:  # JSON's null is non-finite: a life of no damage
        for k in ("life_km", "life_missions"):
            if f.summary.get(k) is None:
                f.summary[k] = math.inf
    mission = dict(next(iter(fatigue.values())).summary.get("mission", {}))
    # a case whose plan has the arm's static checks (a run of scope "full": the design loop's
    # strength, stiffness and verdict constraints) gets them in its summary, as the report's
    checks = {}
    if a.arm_jounce.is_file():
        checks["arm_checks"] = arm_checks(a.arm_jounce, yield_strength_of(run))
    if not run.placement and run.scope == "full":
        checks["strength_cases"] = strength_cases(run, a)
    data = run_report_data(
        run,
        mission,
        fatigue,
        nodes=np.zeros((0, 3)),
        surface_triangles=np.zeros((0, 3), dtype=int),
        loads={},
        stations=stations,
        **checks,
    )
    summary = summary_json(data)
    write_json(plan.folder / "summary.json", summary)
    return summary


def case_outputs(plan: CasePlan, keys: list[str]) -> dict[str, float]:
    """Each output key's value for one finished case (NaN where the summary has null)."""
    run = plan.run
    a = Artifacts(plan.folder, run)
    summary = case_summary(plan)
    out: dict[str, float] = {}
    sims: dict[tuple[str, str], dict] = {}
    for k in keys:
        parts = k.split(".")
        if parts[0] == "sim":
            model, event, stat = parts[1], parts[2], parts[-1]
            channel = ".".join(parts[3:-1])
            if (model, event) not in sims:
                sims[(model, event)] = read_npz(a.sim(model, event))
            arr = sims[(model, event)]
            if channel not in arr:
                raise InputError(
                    a.sim(model, event),
                    channel,
                    "a channel of the simulation, one of " + ", ".join(sorted(arr)),
                )
            v = arr[channel]
            out[k] = float(np.max(v) if stat == "max" else np.min(v))
        elif k == "arm.mass":
            out[k] = float(read_npz(a.flex, required=("mass",))["mass"])
        elif k == "arm.damper_clearance":
            out[k] = _damper_clearance(run)
        else:
            out[k] = summary_value(summary, k, plan.folder / "summary.json")
    return out


def _damper_clearance(run) -> float:
    """The case's arm's packaging at the damper mount (m, :func:`meshes.arm_checks.
    damper_clearance`), from its geometry file and hardpoints."""
    from meshes.arm_checks import damper_clearance
    from models.config.params import Params

    vehicle = Params.load(run.arm_hardpoints or run.vehicle_file)
    return damper_clearance(vehicle, Params.load(run.arm_generator))


def _check_channels(study_file: Path, artifact: Path, keys: list[str]) -> None:
    names = read_npz(artifact)
    for k in keys:
        channel = ".".join(k.split(".")[3:-1])
        if channel not in names:
            raise InputError(
                study_file,
                "outputs.keys",
                f"a channel the simulation writes ({artifact.name}: "
                + ", ".join(sorted(n for n in names if n != "time"))
                + ")",
                k,
            )


def sim_channel_checks(study: Study, graph: Graph) -> dict[str, Callable[[], None]]:
    """For each simulation step whose channels an output names
    (``sim.<model>.<event>.<channel>.<max|min>``): a check to run as soon as the step is done,
    that each such channel is in its artifact; else an InputError naming the study's
    ``outputs.keys`` (exit 2) before the rest of the campaign runs (the channels a simulation
    writes are known once it has run)."""
    wanted: dict[str, tuple[Path, set[str]]] = {}
    sims = [k for k in study.outputs if k.startswith("sim.")]
    for plan in graph.cases:
        a = Artifacts(plan.folder, plan.run)
        made = {Path(o).resolve(): (key, Path(o).name) for s, key in plan.steps for o in s.outputs}
        for k in sims:
            _, model, event = k.split(".")[:3]
            key, name = made[a.sim(model, event).resolve()]
            wanted.setdefault(key, (graph.store_root / key / name, set()))[1].add(k)
    return {
        key: partial(_check_channels, study.file, path, sorted(keys))
        for key, (path, keys) in wanted.items()
    }


def column(axis_name: str, unit: str) -> str:
    return f"{axis_name} [{unit}]"


def results_csv(study: Study, rows: list[dict]) -> str:
    """One row per case: id, axis values (in the axes' units), outputs (SI), folder."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["case", *(column(a.name, a.unit) for a in study.axes), *study.outputs, "folder"])
    for r in rows:
        w.writerow(
            [
                r["case"],
                *(repr(r["values"][a.name]) for a in study.axes),
                *(repr(r["outputs"][k]) for k in study.outputs),
                r["folder"],
            ]
        )
    return buf.getvalue()


def read_results(path: Path) -> list[dict[str, str]]:
    """The rows of a results.csv (strings), for the report and the tests."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_results(
    study: Study, rows: list[dict], folder: Path, meta: dict, notes: tuple[str, ...] = ()
) -> Path:
    """``results.csv``, ``campaign.json`` (counts, times) and ``index.html`` with its figures,
    the page written whole to a temporary folder first; ``notes``: paragraphs added to the
    page's results (the design loop's answer)."""
    import matplotlib.pyplot as plt

    from stages.campaign import output_against_axis, pareto_figure, pareto_front
    from stages.report.page import Figure, Section, Table, render_page

    folder.mkdir(parents=True, exist_ok=True)
    write_bytes(folder / "results.csv", results_csv(study, rows).encode())
    write_json(folder / "campaign.json", meta)
    tmp = Path(tempfile.mkdtemp(prefix=".figures.", dir=folder))
    try:
        figures = []
        for a in study.axes:
            x = [r["values"][a.name] for r in rows]
            for k in study.outputs:
                name = f"{k}-vs-{a.name}.png".replace("/", "_")
                y = [r["outputs"][k] for r in rows]
                fig = output_against_axis(
                    x, y, column(a.name, a.unit), k, log=("life" in k or "damage" in k)
                )
                fig.savefig(tmp / name)
                plt.close(fig)
                figures.append(
                    Figure(f"figures/{name}", f"{k} against {a.name} ({a.file} {a.key})")
                )
        paras = [
            study.description,
            f"{len(rows)} cases ({study.design}) of the run "
            f"{study.run.file.name}; steps: {meta['steps_total']} distinct, "
            f"{meta['steps_ran']} ran in this invocation, {meta['steps_reused']} were "
            "already done.",
            *notes,
        ]
        sections = []
        if study.pareto:
            mk, xk = study.pareto["minimise"], study.pareto["maximise"]
            mv = [r["outputs"][mk] for r in rows]
            xv = [r["outputs"][xk] for r in rows]
            front = pareto_front(mv, xv)
            fig = pareto_figure(mv, xv, front, mk, xk)
            fig.savefig(tmp / "pareto.png")
            plt.close(fig)
            on = [r["case"] for r, f in zip(rows, front) if f]
            sections.append(
                Section(
                    "pareto",
                    "Pareto front",
                    paragraphs=[f"minimise {mk}, maximise {xk}: on the front: {', '.join(on)}"],
                    figures=[
                        Figure("figures/pareto.png", f"{xk} against {mk}, Pareto front in red")
                    ],
                )
            )
            for r, f in zip(rows, front):
                r["pareto"] = bool(f)
        header = ["case", *(column(a.name, a.unit) for a in study.axes), *study.outputs]
        table = Table(
            header,
            [
                [
                    r["case"],
                    *(f"{r['values'][a.name]:.6g}" for a in study.axes),
                    *(f"{r['outputs'][k]:.6g}" for k in study.outputs),
                ]
                for r in rows
            ],
            caption="results.csv (outputs in SI units)",
        )
        sections.insert(0, Section("results", "Results", paragraphs=paras, tables=[table]))
        sections.append(Section("plots", "Each output against each axis", figures=figures))
        html = render_page(f"Campaign {study.name}", study.description, sections)
        figs = folder / "figures"
        if figs.is_symlink() or figs.is_file():  # replaced, never followed
            figs.unlink()
        elif figs.exists():
            shutil.rmtree(figs)
        os.replace(tmp, figs)
        write_bytes(folder / "index.html", html.encode())
    finally:
        if tmp.exists():
            shutil.rmtree(tmp)
    return folder / "results.csv"

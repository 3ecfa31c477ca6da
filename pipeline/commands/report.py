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

from models.config.params import Params, file_sha256
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import portable_path, read_json, read_npz, write_bytes, write_json
from pipeline.fatigue_artifacts import read_fatigue
from pipeline.plan import Artifacts, RunConfig, add_run_arguments, default_plan, load_run
from stages import study1, study2
from stages.fatigue import load_material
from stages.report.durability import (
    ExtraFigure,
    LoadHistory,
    RatioRange,
    ReportData,
    damage_ratios,
    summary_json,
    write_report,
)

HELP = "the durability report (HTML + figures) and build/damage/summary.json"
ORDER = 80


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_run_arguments(p)


def _check_present(run: RunConfig, build: Path) -> None:
    """Every input of the report step exists, or one error naming the missing ones."""
    steps = default_plan(run, build)
    report = steps[-1]
    makers = {o: s for s in steps for o in s.outputs}
    missing = [p for p in report.inputs if not p.exists()]
    if missing:
        described = "; ".join(
            f"{p} (from: {makers[p].command_line()})" if p in makers else str(p)
            for p in missing[:3]
        )
        if len(missing) > 3:
            described += f"; and {len(missing) - 3} more"
        raise InputError(
            None,
            "artifacts",
            "the run's artifacts (run `durability run` or `make durability`)",
            f"missing {described}",
        )


def _loads(path: Path) -> LoadHistory:
    sim = read_npz(path, required=("time",))
    forces = {
        k[len("arm.") : -len(".force")]: v
        for k, v in sim.items()
        if k.startswith("arm.") and k.endswith(".force")
    }
    if not forces:
        raise InputError(
            path,
            "arm.<interface>.force",
            "the arm's interface forces (a run with the flexible arm)",
        )
    return LoadHistory(time=sim["time"], forces=dict(sorted(forces.items())))


def _provenance(paths: list[Path]) -> list[tuple[str, dict]]:
    out = []
    for p in paths:
        j = p.with_suffix(".json")
        if j.exists():
            # as the report (build/report/) sees it: the same in any build folder
            seen_from = p.parent.parent / "report" / "index.html"
            out.append((portable_path(p, seen_from), read_json(j)))
    return out


def _yield_strength(run: RunConfig) -> float:
    """Pa, of the material the fatigue stage used (the run file's fatigue option)."""
    name = run.options["fatigue"].get("material", "steel")
    return load_material(Params.load(run.materials), name).yield_strength


CONVERGENCE = Path(__file__).resolve().parents[2] / "meshes" / "convergence.json"


def _convergence(path: Path = CONVERGENCE) -> dict | None:
    """The hot-spot mesh convergence study's table (``columns``, ``rows``, optional ``caption``
    and ``description``), if the mesh generator has written it."""
    if not path.exists():
        return None
    c = read_json(path)
    if not (
        isinstance(c, dict)
        and isinstance(c.get("columns"), list)
        and isinstance(c.get("rows"), list)
        and all(isinstance(r, list) and len(r) == len(c["columns"]) for r in c["rows"])
    ):
        raise InputError(
            path, "columns, rows", "a table: a list of column names and rows of that many cells"
        )
    return c


def gather(run: RunConfig, build: Path) -> ReportData:
    """Load every artifact the report shows."""
    _check_present(run, build)
    a = Artifacts(build, run)
    flex = read_npz(a.flex, required=("nodes", "surface_triangles"))
    fatigue = {m: read_fatigue(a, m, run.events) for m in run.models}
    mission = dict(next(iter(fatigue.values())).summary.get("mission", {}))
    mission.setdefault("distance_km", float("nan"))
    mission.setdefault("description", "")
    loads = {e: {m: _loads(a.sim(m, e)) for m in run.models} for e in run.events}
    extra = [ExtraFigure("study1", path, study1.FIGURES[path.stem][2]) for path in a.study1_figures]
    for e in study2.EVENTS:
        for stem in study2.FIGURES[e]:
            kind = "unsprung" if stem.endswith("a") else "sprung"
            extra.append(
                ExtraFigure(
                    "study2",
                    a.study2_dir / f"{stem}.png",
                    f"Fig. {stem[3:]}: {e}, {kind} displacement, QVM against the FVM's corners",
                )
            )
    extra.append(
        ExtraFigure(
            "arm",
            a.flex_render,
            f"{run.part}: von Mises stress of the first "
            "fixed-interface mode (from durability reduce)",
        )
    )
    text = {
        "study1": [(a.study1_dir / "table.md").read_text()],
        "study2": [(a.study2_dir / "table.md").read_text()],
    }
    artifacts = [a.mesh, a.flex] + [
        f(m, e) for m in run.models for e in run.events for f in (a.sim, a.stress, a.cycles)
    ]
    artifacts += [a.damage(m) for m in run.models]
    inputs = [
        ("run file", run.file),
        ("mesh", run.mesh_file),
        ("vehicle", run.vehicle_file),
        ("mission", run.mission),
        ("materials", run.materials),
    ]
    inputs += [(f"event {e}", run.event_file(e)) for e in run.events]
    return ReportData(
        title="",
        description=run.description,
        vehicle=run.vehicle,
        part=run.part,
        events=list(run.events),
        models=list(run.models),
        mission=mission,
        nodes=flex["nodes"],
        surface_triangles=flex["surface_triangles"],
        fatigue=fatigue,
        loads=loads,
        extra_figures=extra,
        extra_markdown=text,
        yield_strength=_yield_strength(run),
        convergence=_convergence(),
        arm_checks=None if run.placement else arm_checks(a.arm_jounce, _yield_strength(run)),
        inputs=[
            (role, portable_path(p, build / "report" / "index.html"), file_sha256(p))
            for role, p in inputs
        ],
        provenance=_provenance(artifacts),
        options=run.options,
        ratio_range=_ratio_range(build),
    )


SENSITIVITY_STUDY = "studies/qvm-fvm-sensitivity.toml"


def _ratio_range(build: Path) -> RatioRange:
    """``ratio_qvm_fvm.mission`` of every case of the sensitivity campaign's results.csv in
    this build folder (``durability campaign --study studies/qvm-fvm-sensitivity.toml``), or
    an empty range saying it is absent."""
    import csv

    path = build / "campaigns" / Path(SENSITIVITY_STUDY).stem / "results.csv"
    if not path.is_file():
        return RatioRange(SENSITIVITY_STUDY, "")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and "ratio_qvm_fvm.mission" not in rows[0]:
        raise InputError(path, "ratio_qvm_fvm.mission", "this column of the campaign's results")
    return RatioRange(
        SENSITIVITY_STUDY, str(path), [float(r["ratio_qvm_fvm.mission"]) for r in rows]
    )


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


def arm_checks(path: Path, yield_strength: float) -> dict:
    """summary.json ``arm_checks``: the arm's largest von Mises stress under the 3 g jounce case
    (Pa, off the interfaces' rigid patches), the material's yield strength (Pa) and the ball
    joint's vertical stiffness with both eyes clamped (N/m), from ``durability static --jounce``."""
    art = read_npz(path, required=("jounce.max_von_mises", "ball_joint_stiffness"))
    return {
        "jounce_3g_max_von_mises": float(art["jounce.max_von_mises"]),
        "yield": float(yield_strength),
        "ball_joint_stiffness": float(art["ball_joint_stiffness"]),
    }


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
        summary = summary_json(data)
        if not config.placement:  # the plan checks the shipped arm only
            summary["arm_checks"] = arm_checks(a.arm_jounce, data.yield_strength)
        write_json(a.summary, summary)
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

"""What the durability report shows, gathered from a run's artifacts: every model's fatigue,
the arm's interface forces per event, the studies' figures and tables, the mesh convergence
table, the static checks, the sensitivity campaign's damage ratios, and the provenance of every
artifact and input file. A missing artifact is refused before anything is read, naming every
missing file and the command that makes it."""

from __future__ import annotations

import csv
from pathlib import Path

from models.config.params import Params, file_sha256
from models.runtime.errors import InputError
from models.runtime.paths import PROJECT_ROOT
from models.vehicle.corner_rates import TyreSpec
from models.vehicle.magic_formula import MagicFormula
from pipeline.artifacts import (
    portable_path,
    provenance_file,
    read_json,
    read_npz,
    read_provenance,
)
from pipeline.plan import Artifacts, RunConfig, default_plan
from pipeline.stage_artifacts.arm_design import design_summary, load_design_record
from pipeline.stage_artifacts.fatigue import read_fatigue
from pipeline.stage_artifacts.report_data import run_load_levels, run_report_data
from stages import study1, study2
from stages.fatigue import fatigue_material
from stages.report.durability import (
    ExtraFigure,
    LoadHistory,
    ModelFatigue,
    RatioRange,
    ReportData,
    summary_json,
)
from stages.report.load_levels import PUBLISHED as PUBLISHED_LEVELS
from stages.static.strength import load_cases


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
        if provenance_file(p).exists():
            # as the report (build/report/) sees it: the same in any build folder
            seen_from = p.parent.parent / "report" / "index.html"
            out.append((portable_path(p, seen_from), read_provenance(p)))
    return out


def yield_strength_of(run: RunConfig) -> float:
    """Pa, of the material the fatigue stage used (the run file's fatigue option, else the
    one the arm was reduced in: models.config.materials.reduced_material)."""
    name = run.options["fatigue"].get("material") or run.options["reduce"].get("material", "steel")
    return fatigue_material(Params.load(run.materials), name).yield_strength


CONVERGENCE = PROJECT_ROOT / "meshes" / "convergence.json"


def convergence_table(path: Path = CONVERGENCE) -> dict | None:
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
    """Every artifact the report shows of the run ``run`` in the build folder ``build``."""
    _check_present(run, build)
    design = None if run.arm_design is None else load_design_record(run.arm_design)
    a = Artifacts(build, run)
    flex = read_npz(a.flex, required=("nodes", "surface_triangles", "mass"))
    fatigue = {m: read_fatigue(a, m, run.events) for m in run.models}
    stations = station_fatigue(run, a)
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
    artifacts += [
        f(m, e, s)
        for m, by in stations.items()
        for e in run.events
        for s in by
        for f in (a.stress, a.cycles)
    ]
    artifacts += [a.damage(m, s) for m in run.models for s in run.stations(m)]
    if not run.placement:
        artifacts += [a.strength_case(name) for name in load_cases(run.load_cases)[0]]
    inputs = input_files(run)
    tyre_file = _tyre_file(run)
    yield_strength = yield_strength_of(run)
    data = run_report_data(
        run,
        mission,
        fatigue,
        nodes=flex["nodes"],
        surface_triangles=flex["surface_triangles"],
        loads=loads,
        extra_figures=extra,
        extra_markdown=text,
        yield_strength=yield_strength,
        convergence=convergence_table(),
        arm_checks=None if run.placement else arm_checks(a.arm_jounce, yield_strength),
        strength_cases=None if run.placement else strength_cases(run, a),
        inputs=[
            (role, portable_path(p, build / "report" / "index.html"), file_sha256(p))
            for role, p in inputs
        ],
        provenance=_provenance(artifacts),
        options=run.options,
        ratio_range=_ratio_range(build),
        tyre=None if tyre_file is None else MagicFormula.from_tir(tyre_file),
        load_levels=run_load_levels(run, a),
        stations=stations,
    )
    if design is not None:  # judged on the summary the report writes
        data.arm_design = design_summary(design, summary_json(data), float(flex["mass"]), a.summary)
    return data


def input_files(run: RunConfig) -> list[tuple[str, Path]]:
    """The run's input files the report lists with their SHA-256, as (role, path)."""
    # a run that generates its arm records the generator's geometry file (and the hardpoints'
    # file) in place of a mesh file: the generated mesh is an artifact of the run
    if run.arm_generator is None:
        arm_inputs = [("mesh", run.mesh_file)]
    else:
        arm_inputs = [("arm geometry", run.arm_generator)]
        if run.arm_hardpoints is not None:
            arm_inputs.append(("arm hardpoints", run.arm_hardpoints))
    inputs = [
        ("run file", run.file),
        *arm_inputs,
        ("vehicle", run.vehicle_file),
        ("mission", run.mission),
        ("materials", run.materials),
        ("published load levels", PUBLISHED_LEVELS),
    ]
    if run.arm_design is not None:
        inputs.append(("arm design record", run.arm_design))
    inputs += [(f"event {e}", run.event_file(e)) for e in run.events]
    tyre_file = _tyre_file(run)
    if tyre_file is not None:
        inputs.append(("tyre property file", tyre_file))
    return inputs


def station_fatigue(run: RunConfig, a: Artifacts) -> dict[str, dict[str, ModelFatigue]]:
    """Each model's fatigue at its assessed stations beside fr ({model: {station: ...}}, fl
    when the run file asks for the flexible arm there; models with fr alone left out): the
    report's and a campaign case's ``stations``."""
    beside_fr = {m: [s for s in run.stations(m) if s != "fr"] for m in run.models}
    return {
        m: {s: read_fatigue(a, m, run.events, s) for s in st} for m, st in beside_fr.items() if st
    }


def _tyre_file(run: RunConfig) -> Path | None:
    """The vehicle's slip-tyre property file (``[tyre] property_file``), if it has one."""
    vehicle = Params.load(run.vehicle_file)
    return (
        TyreSpec.from_params(vehicle).property_file if vehicle.has("tyre.property_file") else None
    )


SENSITIVITY_STUDY = "studies/qvm-fvm-sensitivity.toml"


def _ratio_range(build: Path) -> RatioRange:
    """``ratio_qvm_fvm.mission`` of every case of the sensitivity campaign's results.csv in
    this build folder (``durability campaign --study studies/qvm-fvm-sensitivity.toml``), or
    an empty range saying it is absent."""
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


def strength_cases(run: RunConfig, a: Artifacts) -> dict:
    """summary.json ``strength_cases``: per case of the run's load-case file (in the file's
    order) its class, largest von Mises stress off the interfaces (Pa) and its node, the
    allowable (Pa), the linear buckling factor (misuse cases) and passed, from its
    ``durability static --case`` artifact."""
    out = {}
    for name, case in load_cases(run.load_cases)[0].items():
        keys = ("max_von_mises", "max_von_mises_node", "allowable", "passed")
        art = read_npz(a.strength_case(name), required=tuple(f"case.{k}" for k in keys))
        out[name] = {
            "class": case.klass,
            "max_von_mises": float(art["case.max_von_mises"]),
            "node": int(art["case.max_von_mises_node"]),
            "allowable": float(art["case.allowable"]),
            "passed": bool(art["case.passed"]),
        }
        if "case.buckling_factor" in art:
            out[name]["buckling_factor"] = float(art["case.buckling_factor"])
    return out

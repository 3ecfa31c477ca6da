"""The default durability run as a plan of steps (``models/runs/default.toml``).

study 1 (the saloon's QVM and FVM, the paper's figures); then
mesh -> reduce -> simulate {models} x {the mission's events} for the vehicle with the flexible
arm -> stress -> rainflow (per simulation) -> fatigue over the mission (per model) -> report.
The run file names the vehicle, the models, the part's mesh, the mission (whose events are the
events of the run) and each stage's options. Artifact names follow the data flow of docs/design.md:
``build/mesh/<part>.npz``, ``build/flex/<part>.npz``, ``build/sim/<vehicle>-<model>-<event>.npz``,
``build/stress/...``, ``build/cycles/...``, ``build/damage/<vehicle>-<model>.npz`` (with its
``.vtu`` and ``.summary.json``), ``build/damage/summary.json`` and ``build/report/index.html``.
"""

from __future__ import annotations

import argparse
import tomllib
from dataclasses import dataclass
from pathlib import Path

from models.config.params import PACKAGE_DATA, Params
from models.config.schemas import RUN
from models.road.event_files import event_data_files
from models.runtime.errors import InputError
from models.runtime.paths import PROJECT_ROOT
from models.vehicle.corner_layout import RIGID_PARTS, property_files
from pipeline.checks import build_folder
from pipeline.options.run_file import check_run_options
from pipeline.runner import Step, display_path, with_code, with_options
from stages import study1, study2
from stages.report.load_levels import PUBLISHED as PUBLISHED_LEVELS
from stages.static.strength import load_cases

DEFAULT_RUN = PACKAGE_DATA / "runs" / "default.toml"
PARTS_FILE = PROJECT_ROOT / "meshes" / "parts.toml"  # densities, interface selectors
LOAD_CASES = PACKAGE_DATA / "load_cases.toml"  # the arm's strength cases (durability static)


def add_run_arguments(p: argparse.ArgumentParser) -> None:
    """``--run`` and ``--build``, the options of every command that works on the whole run."""
    p.add_argument(
        "--run", type=Path, default=DEFAULT_RUN, help="run file (default: models/runs/default.toml)"
    )
    p.add_argument(
        "--build",
        type=build_folder,
        default=Path("build"),
        help="folder of the artifacts (default: build)",
    )


@dataclass(frozen=True)
class RunConfig:
    file: Path
    description: str
    vehicle: str
    vehicle_file: Path
    models: tuple[str, ...]
    part: str
    mesh_file: Path
    mission: Path
    events_dir: Path
    events: tuple[str, ...]
    options: dict[str, dict[str, str]]
    # optional run-file keys (a campaign's case sets them to its own overlay files):
    materials: Path = PACKAGE_DATA / "materials.toml"  # of reduce and fatigue
    load_cases: Path = LOAD_CASES  # the arm's strength cases (one static step each)
    arm_generator: Path | None = None  # geometry file: the arm's mesh is generated from it
    arm_hardpoints: Path | None = None  # vehicle file of the generator's hardpoints
    arm_design: Path | None = None  # the arm's design record (the report's "The arm's design")
    scope: str = "full"  # "chain": mesh to fatigue only (no studies, no report)
    parts_file: Path = PARTS_FILE  # the arm's parts file (density, selectors, order)
    # a user's arm: corner interface -> mesh set, transform, tolerance (m), overlay (stages/place)
    placement: dict | None = None

    def event_file(self, event: str) -> Path:
        return self.events_dir / f"{event}.toml"

    def stations(self, model: str) -> tuple[str, ...]:
        """The front stations whose lower arm the run assesses under ``model``: ``fr``, and
        ``fl`` too in the full vehicle (``fvm``) when ``[simulate.options] flexible_at`` asks
        for it (its value checked by the simulate command's parser in :func:`load_run`); the
        QVM and the rig model the ``fr`` corner alone."""
        asked = self.options["simulate"].get("flexible_at", "fr")
        if model == "fvm" and "fl" in {s.strip() for s in asked.split(",")}:
            return ("fr", "fl")
        return ("fr",)


def _path(p: Params, field: str, root: Path) -> Path:
    path = root / p.text(field)
    if not path.exists():
        raise InputError(
            p.file, field, "an existing file or folder (relative to the project root)", str(path)
        )
    return path


def load_run(path: str | Path = DEFAULT_RUN, root: Path = PROJECT_ROOT) -> RunConfig:
    """Read a run file; its events are the mission's (``[events.<name>]`` tables)."""
    p = Params.load(path, RUN)
    raw = tomllib.loads(Path(path).read_text())  # lists and option tables (Params checked it)
    models = raw.get("models")
    if not isinstance(models, list) or not models or not all(isinstance(m, str) for m in models):
        raise InputError(p.file, "models", 'a list of model names, e.g. ["qvm", "fvm"]', models)
    mission = _path(p, "mission", root)
    mp = Params.load(mission)
    events = tuple(name for name, _ in mp.section("events").sections())
    if not events:
        raise InputError(mission, "events", "at least one event")
    events_dir = _path(p, "events_dir", root)
    for e in events:
        if not (events_dir / f"{e}.toml").exists():
            raise InputError(mission, f"events.{e}", f"an event file in {events_dir}")
    options: dict[str, dict[str, str]] = {}
    for stage in ("mesh", "reduce", "simulate", "stress", "rainflow", "fatigue"):
        table = raw.get(stage, {}).get("options", {}) if isinstance(raw.get(stage), dict) else {}
        if not isinstance(table, dict):
            raise InputError(p.file, f"{stage}.options", "a table of command options")
        check_run_options(p.file, {stage: table})  # every option, before the first step
        options[stage] = {k: str(v) for k, v in table.items()}
    # the arm's material is reduce's: its flex artifact carries it to static and fatigue
    m_reduce, m_fatigue = options["reduce"].get("material"), options["fatigue"].get("material")
    if m_reduce and m_fatigue and m_reduce != m_fatigue:
        raise InputError(
            p.file, "fatigue.options.material", f"{m_reduce} (reduce's) or no material", m_fatigue
        )
    vehicle = p.text("vehicle")
    vehicle_file = PACKAGE_DATA / f"{vehicle}.toml"
    if p.has("vehicle_file"):
        vehicle_file = _path(p, "vehicle_file", root)
    if not vehicle_file.exists():
        raise InputError(p.file, "vehicle", f"a vehicle with a file in {PACKAGE_DATA}", vehicle)
    _check_flexible_at(p.file, options["simulate"], models, vehicle_file)
    # a vehicle without a flexible part (the saloon) has only its simulations; a part's mesh is
    # a file or generated from the arm generator's geometry file
    optional = {
        k: _path(p, k, root)
        for k in ("materials", "load_cases", "arm_generator", "arm_hardpoints", "arm_design")
        if p.has(k)
    }
    part = p.text("part") if p.has("part") else ""
    if part and not p.has("mesh_file") and "arm_generator" not in optional:
        raise InputError(p.file, "mesh_file", "the part's mesh file (or arm_generator)")
    mesh_file = _path(p, "mesh_file", root) if p.has("mesh_file") else None
    if p.has("parts_file"):
        optional["parts_file"] = _path(p, "parts_file", root)
    if p.has("arm_placement"):
        q = p.section("arm_placement")
        optional["placement"] = {
            "interfaces": {k: str(v) for k, v in raw["arm_placement"]["interfaces"].items()},
            "transform": q.text("transform") if q.has("transform") else "none",
            "tolerance": q.quantity("tolerance", "m", positive=True),
            "overlay": bool(raw["arm_placement"].get("overlay", False)),
        }
    return RunConfig(
        file=Path(path),
        description=p.text("description"),
        vehicle=vehicle,
        vehicle_file=vehicle_file,
        models=tuple(models),
        part=part,
        mesh_file=mesh_file,
        mission=mission,
        events_dir=events_dir,
        events=events,
        options=options,
        scope=p.text("scope") if p.has("scope") else "full",
        **optional,
    )


def _check_flexible_at(file: Path, simulate: dict[str, str], models, vehicle_file: Path) -> None:
    """``flexible_at`` asking for ``fl`` is refused unless the run has the full vehicle (``fvm``
    on a vehicle file with a ``[rear_axle]``), the one model with a flexible arm at fl: the
    request would otherwise be silently ignored."""
    asked = simulate.get("flexible_at", "fr")
    if "fl" not in {s.strip() for s in asked.split(",")}:
        return
    if "fvm" not in models or not Params.load(vehicle_file).has("rear_axle"):
        raise InputError(
            file,
            "simulate.options.flexible_at",
            'fr unless the run\'s models include "fvm" on a full vehicle (a vehicle file '
            "with [rear_axle]): fl's arm is the full vehicle's",
            f"{asked} with models {list(models)} on {vehicle_file.name}",
        )


def _flags(options: dict[str, str]) -> list[str]:
    out: list[str] = []
    for k, v in options.items():
        out += [f"--{k.replace('_', '-')}", v]
    return out


def model_at(model: str, station: str) -> str:
    """``model`` at fr (the run case's own station: the names as they were), ``<model>-<station>``
    at another (``fvm-fl``): the name of a model's arm at a station in artifact names."""
    return model if station == "fr" else f"{model}-{station}"


@dataclass(frozen=True)
class Artifacts:
    """Where the run's artifacts live under one build folder."""

    build: Path
    run: RunConfig

    def part_file(self, folder: str, suffix: str) -> Path:
        """``<build>/<folder>/<part><suffix>``: a file of the run's part."""
        return self.build / folder / f"{self.run.part}{suffix}"

    def case_file(self, folder: str, model: str, event: str) -> Path:
        """``<build>/<folder>/<vehicle>-<model>-<event>.npz``: an artifact of one run case."""
        return self.build / folder / f"{self.case(model, event)}.npz"

    @property
    def mesh(self) -> Path:
        return self.part_file("mesh", ".npz")

    @property
    def generated_mesh(self) -> Path:
        """The part's mesh when the run generates it (``arm_generator``)."""
        return self.part_file("mesh", ".msh")

    @property
    def file_mesh(self) -> Path:
        """A user's arm as imported, before ``durability place`` puts it in the corner."""
        return self.part_file("mesh", ".file.npz")

    @property
    def vehicle_overlay(self) -> Path:
        """The vehicle with the placed arm's hardpoints (``arm_placement.overlay``)."""
        return self.build / "vehicle" / f"{self.run.vehicle}-{self.run.part}.toml"

    @property
    def flex(self) -> Path:
        return self.part_file("flex", ".npz")

    @property
    def flex_render(self) -> Path:
        """The picture of the arm's first fixed-interface mode (durability reduce)."""
        return self.part_file("flex", ".png")

    @property
    def arm_jounce(self) -> Path:
        """The arm's 3 g jounce check (durability static --jounce)."""
        return self.part_file("static", "-jounce-3g.npz")

    def strength_case(self, name: str) -> Path:
        """The arm's strength load case ``name`` of ``models/load_cases.toml`` on its bushings'
        springs (durability static --case)."""
        return self.part_file("static", f"-case-{name}.npz")

    def case(self, model: str, event: str) -> str:
        return f"{self.run.vehicle}-{model}-{event}"

    def sim(self, model: str, event: str) -> Path:
        return self.case_file("sim", model, event)

    def assessed(self, model: str, event: str, station: str = "fr") -> str:
        """The name of one arm's assessment of one run case: ``<vehicle>-<model>-<event>`` at
        fr (the run case's own), ``<vehicle>-<model>-<station>-<event>`` at another station
        (fl: the full vehicle's left arm, from the same simulation)."""
        return f"{self.run.vehicle}-{model_at(model, station)}-{event}"

    def stress(self, model: str, event: str, station: str = "fr") -> Path:
        return self.build / "stress" / f"{self.assessed(model, event, station)}.npz"

    def cycles(self, model: str, event: str, station: str = "fr") -> Path:
        return self.build / "cycles" / f"{self.assessed(model, event, station)}.npz"

    def damage(self, model: str, station: str = "fr") -> Path:
        """``build/damage/<vehicle>-<model>.npz`` (fr), ``<vehicle>-<model>-<station>.npz``."""
        return self.build / "damage" / f"{self.run.vehicle}-{model_at(model, station)}.npz"

    def damage_summary(self, model: str, station: str = "fr") -> Path:
        return self.damage(model, station).with_suffix(".summary.json")

    def damage_vtu(self, model: str, station: str = "fr") -> Path:
        return self.damage(model, station).with_suffix(".vtu")

    def study1_sim(self, model: str, event: str) -> Path:
        return self.build / "sim" / f"saloon-{model}-{event}.npz"

    @property
    def study1_dir(self) -> Path:
        return self.build / "study1"

    @property
    def study1_figures(self) -> list[Path]:
        return [self.study1_dir / f"{stem}.png" for stem in study1.FIGURES]

    def part_mesh(self, part: str) -> Path:
        return self.build / "mesh" / f"{part}.npz"

    @property
    def study2_dir(self) -> Path:
        return self.build / "study2"

    @property
    def study2_figures(self) -> list[Path]:
        return [
            self.study2_dir / f"{stem}.png" for e in study2.EVENTS for stem in study2.FIGURES[e]
        ]

    @property
    def summary(self) -> Path:
        return self.build / "damage" / "summary.json"

    @property
    def report(self) -> Path:
        return self.build / "report" / "index.html"


def study1_steps(a: Artifacts) -> list[Step]:
    """The paper's study 1 (saloon, QVM and FVM, its events at the rear-right wheel)."""
    saloon = PACKAGE_DATA / "saloon.toml"
    steps = []
    for m in ("qvm", "fvm"):
        for e in study1.EVENTS:
            event = PACKAGE_DATA / "events" / f"{e}.toml"
            steps.append(
                Step(
                    f"simulate saloon-{m}-{e}",
                    "simulate",
                    (
                        "--vehicle",
                        "saloon",
                        "--model",
                        m,
                        "--event",
                        e,
                        "--out",
                        display_path(a.study1_sim(m, e)),
                    ),
                    (saloon, event),
                    (a.study1_sim(m, e),),
                    "study1",
                )
            )
    sims = tuple(a.study1_sim(m, e) for m in ("qvm", "fvm") for e in study1.EVENTS)
    d = a.study1_dir
    steps.append(
        Step(
            "study1",
            "study1",
            ("--sim-dir", display_path(a.build / "sim"), "--out-dir", display_path(d)),
            sims + tuple(PACKAGE_DATA / "events" / f"{e}.toml" for e in study1.EVENTS),
            (d / "table.json", d / "table.md", *a.study1_figures),
            "study1",
        )
    )
    return steps


def study2_steps(
    run: RunConfig, a: Artifacts, corner: tuple[Path, ...], corner_args: tuple[str, ...]
) -> list[Step]:
    """The paper's study 2, a calibrated reproduction: the paper's corner as printed
    (``models/mpv-paper.toml``, with its calibrated bump-stop gap), not the realistic corner of
    the durability runs, over its events with the flexible and the rigid arm; ``corner[1]``
    is the arm of Table 2's mass (:func:`paper_arm_steps`), which the study checks and tables."""
    paper = PACKAGE_DATA / "mpv-paper.toml"
    folders = {"flexible": a.build / "sim-paper", "rigid": a.build / "sim-paper-rigid"}
    steps, sims = [], []
    for arm, folder in folders.items():
        for m in study2.MODELS:
            for e in study2.EVENTS:
                event = PACKAGE_DATA / "events" / f"{e}.toml"
                out = folder / f"mpv-{m}-{e}.npz"
                sims.append(out)
                steps.append(
                    Step(
                        f"simulate mpv-paper-{m}-{e} ({arm} arm)",
                        "simulate",
                        (
                            "--vehicle",
                            "mpv-paper",
                            "--model",
                            m,
                            "--event",
                            display_path(event),
                            "--arm",
                            arm,
                            *corner_args,
                            "--out",
                            display_path(out),
                        ),
                        (event, paper, *corner[1:]),
                        (out,),
                        "study2",
                    )
                )
    d = a.study2_dir
    steps.append(
        Step(
            "study2",
            "study2",
            (
                "--sim-dir",
                display_path(folders["flexible"]),
                "--rigid-dir",
                display_path(folders["rigid"]),
                "--flex",
                display_path(corner[1]),
                "--out-dir",
                display_path(d),
            ),
            (*sims, corner[1], *(PACKAGE_DATA / "events" / f"{e}.toml" for e in study2.EVENTS)),
            (d / "table.json", d / "table.md", *a.study2_figures),
            "study2",
        )
    )
    return steps


def paper_arm_steps(
    a: Artifacts, corner: tuple[Path, ...], corner_args: tuple[str, ...]
) -> tuple[list[Step], tuple[Path, ...], tuple[str, ...]]:
    """Generate, mesh and reduce the arm of the paper's mass (``models/mpv-paper.toml [arm]``:
    its generator file, on the paper corner's hardpoints) for study 2, which reproduces the
    paper with an arm of Table 2's mass whatever arm the run puts in the corner; returns the
    steps and study 2's corner inputs and arguments."""
    paper = PACKAGE_DATA / "mpv-paper.toml"
    arm = Params.load(paper).section("arm")
    geometry = PROJECT_ROOT / arm.text("generator")
    msh = a.build / "mesh" / f"{geometry.stem}.msh"
    mesh, flex = msh.with_suffix(".npz"), a.build / "flex" / f"{geometry.stem}.npz"
    steps = [
        Step(
            "generate lower_arm (study 2)",
            "generate",
            (
                "--config",
                display_path(geometry),
                "--hardpoints",
                display_path(paper),
                "--out",
                display_path(msh),
            ),
            (geometry, paper),
            (msh,),
            "study2",
        ),
        Step(
            "mesh lower_arm (study 2)",
            "mesh",
            (
                "--input",
                display_path(msh),
                "--units",
                "m",
                "--part",
                "lower_arm",
                "--parts",
                display_path(PARTS_FILE),
                "--out",
                display_path(mesh),
            ),
            (msh, PARTS_FILE),
            (mesh,),
            "study2",
        ),
        Step(
            "reduce lower_arm (study 2)",
            "reduce",
            (
                "--mesh",
                display_path(mesh),
                "--material",
                arm.text("material"),
                "--modes",
                str(int(arm.quantity("modes", "1", positive=True))),
                "--out",
                display_path(flex),
            ),
            (mesh, paper, PACKAGE_DATA / "materials.toml"),
            (flex,),
            "study2",
        ),
    ]
    return (steps, (corner[0], flex, *corner[2:]), ("--flex", display_path(flex), *corner_args[2:]))


def _vehicle_arg(run: RunConfig, a: Artifacts) -> str:
    """The vehicle by name when its file is the shipped one, else the file's path (the placed
    arm's overlay when the run writes one)."""
    if run.placement and run.placement["overlay"]:
        return display_path(a.vehicle_overlay)
    if run.vehicle_file == PACKAGE_DATA / f"{run.vehicle}.toml":
        return run.vehicle
    return display_path(run.vehicle_file)


def _materials_args(run: RunConfig) -> tuple[str, ...]:
    if run.materials == PACKAGE_DATA / "materials.toml":
        return ()
    return ("--materials", display_path(run.materials))


def placement_step(run: RunConfig, a: Artifacts) -> Step:
    """``durability place``: the imported arm into the corner (stages/place.py)."""
    pl = run.placement
    args = ["--mesh", display_path(a.file_mesh), "--vehicle", display_path(run.vehicle_file)]
    for arm, name in pl["interfaces"].items():
        args += ["--interface", f"{arm}={name}"]
    args += ["--transform", pl["transform"], "--tolerance", repr(pl["tolerance"] * 1e3)]
    outputs = [a.mesh, a.mesh.with_suffix(".placement.json")]
    if pl["overlay"]:
        args += ["--overlay", display_path(a.vehicle_overlay)]
        outputs.append(a.vehicle_overlay)
    return Step(
        "place",
        "place",
        (*args, "--out", display_path(a.mesh)),
        (a.file_mesh, run.vehicle_file),
        tuple(outputs),
        "mesh",
    )


def simulation_steps(
    run: RunConfig,
    a: Artifacts,
    corner_args: tuple[str, ...] = (),
    corner_inputs: tuple[Path, ...] | None = None,
) -> list[Step]:
    """The run's models over the mission's events. A vehicle without a flexible part (the
    saloon) reads its vehicle file; the detailed corner also gets ``corner_args`` (its flex and
    rigid-part artifacts on the command line) and reads ``corner_inputs`` (vehicle file and
    those artifacts) instead."""
    inputs = (run.vehicle_file,) if corner_inputs is None else corner_inputs
    return [
        Step(
            f"simulate {a.case(m, e)}",
            "simulate",
            (
                "--vehicle",
                _vehicle_arg(run, a),
                "--model",
                m,
                "--event",
                display_path(run.event_file(e)),
                *_flags(run.options["simulate"]),
                *corner_args,
                "--out",
                display_path(a.sim(m, e)),
            ),
            (run.event_file(e), *event_data_files(run.event_file(e)), *inputs),
            (a.sim(m, e),),
            "simulate",
        )
        for m in run.models
        for e in run.events
    ]


def default_plan(run: RunConfig, build: Path) -> list[Step]:
    """Every step of the run, in an order that respects their dependencies."""
    a = Artifacts(build, run)
    o = run.options
    if not run.part:
        return with_options(with_code(simulation_steps(run, a)), build)
    from stages.mesh_import.registry import included_files  # a deck's INCLUDEs (its scipy: lazy)

    parts_file = PARTS_FILE
    full = run.scope == "full"  # "chain": no paper studies, no report (a campaign's case)
    steps = study1_steps(a) if full else []
    mesh_input = run.mesh_file
    if run.arm_generator is not None:
        mesh_input = a.generated_mesh
        hardpoints = run.arm_hardpoints or run.vehicle_file
        steps.append(
            Step(
                f"generate {run.part}",
                "generate",
                (
                    "--config",
                    display_path(run.arm_generator),
                    "--hardpoints",
                    display_path(hardpoints),
                    "--out",
                    display_path(mesh_input),
                ),
                (run.arm_generator, hardpoints),
                (mesh_input,),
                "mesh",
            )
        )
    steps += [
        Step(
            "mesh",
            "mesh",
            (
                "--input",
                display_path(mesh_input),
                *_flags(o["mesh"]),
                "--part",
                run.part,
                "--parts",
                display_path(run.parts_file),
                "--out",
                display_path(a.file_mesh if run.placement else a.mesh),
            ),
            (mesh_input, run.parts_file, *included_files(mesh_input)),
            (a.file_mesh if run.placement else a.mesh,),
            "mesh",
        ),
        *([placement_step(run, a)] if run.placement else []),
        Step(
            "reduce",
            "reduce",
            (
                "--mesh",
                display_path(a.mesh),
                *_flags(o["reduce"]),
                *_materials_args(run),
                "--out",
                display_path(a.flex),
            ),
            (a.mesh, run.materials),
            (a.flex,),
            "reduce",
        ),
        # the flex artifact's picture is the report's, so a report edit never reruns reduce
        Step(
            "render flex",
            "render",
            ("--flex", display_path(a.flex), "--out", display_path(a.flex_render)),
            (a.flex,),
            (a.flex_render,),
            "report",
        ),
    ]
    if full and not run.placement:  # the shipped arm's strength and stiffness checks
        # (summary.json arm_checks; a user's arm has its own interfaces and load case)
        steps.append(
            Step(
                "static jounce-3g",
                "static",
                (
                    "--flex",
                    display_path(a.flex),
                    "--fix",
                    "front_bushing",
                    "--fix",
                    "rear_bushing",
                    "--jounce",
                    "3",
                    "--vehicle",
                    display_path(run.vehicle_file),
                    "--out",
                    display_path(a.arm_jounce),
                ),
                (a.flex, run.vehicle_file),
                (a.arm_jounce,),
                "static",
            )
        )
        steps += strength_case_steps(run, a)
    for part in RIGID_PARTS:
        stl = PROJECT_ROOT / "meshes" / f"{part}.stl"
        steps.append(
            Step(
                f"mesh {part}",
                "mesh",
                (
                    "--input",
                    display_path(stl),
                    "--part",
                    part,
                    "--parts",
                    display_path(parts_file),
                    "--out",
                    display_path(a.part_mesh(part)),
                ),
                (stl, parts_file),
                (a.part_mesh(part),),
                "mesh",
            )
        )
    # every artifact the detailed corner reads is named on its command line (none built inside)
    vehicle_input = (
        a.vehicle_overlay if run.placement and run.placement["overlay"] else run.vehicle_file
    )
    corner = (
        vehicle_input,
        a.flex,
        *(a.part_mesh(p) for p in RIGID_PARTS),
        *property_files(run.vehicle_file),  # the slip tyre's .tir
    )
    corner_args = (
        "--flex",
        display_path(a.flex),
        *(x for p in RIGID_PARTS for x in ("--rigid", f"{p}={display_path(a.part_mesh(p))}")),
    )
    steps += simulation_steps(run, a, corner_args, corner)
    if full:
        arm_steps, corner2, args2 = paper_arm_steps(a, corner, corner_args)
        steps += arm_steps + study2_steps(run, a, corner2, args2)
    for m in run.models:
        for e in run.events:
            for s in run.stations(m):  # fl (if asked) from the same simulation as fr
                at = () if s == "fr" else ("--station", s)
                steps.append(
                    Step(
                        f"stress {a.assessed(m, e, s)}",
                        "stress",
                        (
                            "--sim",
                            display_path(a.sim(m, e)),
                            "--flex",
                            display_path(a.flex),
                            *_flags(o["stress"]),
                            *at,
                            "--out",
                            display_path(a.stress(m, e, s)),
                        ),
                        (a.sim(m, e), a.flex),
                        (a.stress(m, e, s),),
                        "stress",
                    )
                )
                steps.append(
                    Step(
                        f"rainflow {a.assessed(m, e, s)}",
                        "rainflow",
                        (
                            "--stress",
                            display_path(a.stress(m, e, s)),
                            *_flags(o["rainflow"]),
                            "--out",
                            display_path(a.cycles(m, e, s)),
                        ),
                        (a.stress(m, e, s),),
                        (a.cycles(m, e, s),),
                        "rainflow",
                    )
                )
    steps += [fatigue_step(run, a, m, s) for m in run.models for s in run.stations(m)]
    if full:
        steps.append(
            Step(
                "report",
                "report",
                ("--run", display_path(run.file), "--build", display_path(build)),
                report_inputs(run, a),
                (a.report, a.summary),
                "report",
            )
        )
    return with_options(with_code(steps), build)


def fatigue_step(run: RunConfig, a: Artifacts, m: str, station: str = "fr") -> Step:
    """``durability fatigue`` of model ``m``'s arm at ``station`` over the mission: its
    cycles and stress artifacts of every event, and the simulations (their peak states: the
    stress gradients; the fatigue stage reads the station's modal coordinates, that of its
    stress artifacts)."""
    cycles = [a.cycles(m, e, station) for e in run.events]
    stresses = [a.stress(m, e, station) for e in run.events]
    sims = [a.sim(m, e) for e in run.events]
    o = run.options
    return Step(
        f"fatigue {run.vehicle}-{model_at(m, station)}",
        "fatigue",
        (
            "--cycles",
            *map(display_path, cycles),
            "--stress",
            *map(display_path, stresses),
            "--sim",
            *map(display_path, sims),
            "--flex",
            display_path(a.flex),
            "--mission",
            display_path(run.mission),
            "--events-dir",
            display_path(run.events_dir),
            *_flags(o["fatigue"]),
            *_materials_args(run),
            "--out",
            display_path(a.damage(m, station)),
        ),
        (
            *cycles,
            *stresses,
            *sims,
            a.flex,
            run.mission,
            run.materials,
            PACKAGE_DATA / "survival.toml",  # the verdict's scatter
            *(run.event_file(e) for e in run.events),
        ),
        (a.damage(m, station), a.damage_summary(m, station), a.damage_vtu(m, station)),
        "fatigue",
    )


def strength_case_steps(run: RunConfig, a: Artifacts) -> list[Step]:
    """The ``durability static --case`` step of every case of the run's load-case file (default
    ``models/load_cases.toml``): one step, each case its own artifact, all solved over one
    factorisation of the arm's stiffness on its bushings' springs (an edit of the file reruns
    this step only)."""
    names = list(load_cases(run.load_cases)[0])
    cases_args = () if run.load_cases == LOAD_CASES else ("--cases", display_path(run.load_cases))
    return [
        Step(
            "static strength-cases",
            "static",
            (
                "--flex",
                display_path(a.flex),
                *(
                    x
                    for n in names
                    for x in ("--case", n, "--out", display_path(a.strength_case(n)))
                ),
                "--vehicle",
                display_path(run.vehicle_file),
                *cases_args,
                *_materials_args(run),
            ),
            (a.flex, run.vehicle_file, run.load_cases, run.materials),
            tuple(a.strength_case(n) for n in names),
            "static",
        )
    ]


def report_inputs(run: RunConfig, a: Artifacts) -> tuple[Path, ...]:
    """The files the report reads, the ends of the longest chains first: Make (``--jobs``)
    starts a goal's prerequisites in the order listed, so the damage chains (mesh, reduce,
    simulate, stress, rainflow, fatigue) start before the paper studies and the pictures, which
    then fill the second core instead of leaving the chains' last steps alone at the end."""
    files: list[Path] = [run.file, run.mission, PUBLISHED_LEVELS]
    if run.arm_design is not None:  # its text, and its geometry for the damper's clearance
        files.append(run.arm_design)
    for m in run.models:
        files += [x for s in run.stations(m) for x in (a.damage(m, s), a.damage_summary(m, s))]
        files += [a.sim(m, e) for e in run.events]
    files += [
        a.flex,
        a.flex_render,
        a.study2_dir / "table.md",
        *a.study2_figures,
        a.study1_dir / "table.md",
        *a.study1_figures,
    ]
    if not run.placement:
        files.append(a.arm_jounce)
        files += [a.strength_case(name) for name in load_cases(run.load_cases)[0]]
    return tuple(files)

"""The durability report: QVM against FVM in damage terms, with the studies and provenance.

:func:`write_report` takes everything as arrays and plain dicts (:class:`ReportData`), writes
the figures into a folder and returns the page's HTML. It answers the paper's question (does the
vehicle model change the component's durability?) by the ratio of the Miner damage the two
models give at the arm's critical location, per event and over the mission.
"""

from __future__ import annotations

import json
import math
import shutil
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from models.runtime.progress import bar
from models.vehicle.magic_formula import MagicFormula
from stages.report.arm_design import arm_design_section
from stages.report.figures import (
    damage_per_event_figure,
    interface_forces_figure,
    rainflow_matrix_figure,
)
from stages.report.isolation import isolation_summary, isolation_table, isolation_text
from stages.report.load_histories import load_history_section, pseudo_damage_summary, run_residue
from stages.report.load_levels import load_levels_section
from stages.report.page import Figure, Section, Table, ratio, render_page, sci
from stages.report.render import render_surface_field
from stages.report.stations import stations_section, stations_summary
from stages.report.tyre_curves import tyre_curves_section
from stages.report.verdict import model_verdict, verdict_section, verdict_summary


@dataclass
class ModelFatigue:
    """One vehicle model's fatigue result (the fatigue stage's artifact and summary)."""

    summary: dict  # damage, life_missions, life_km, critical_node, ...
    surface_nodes: np.ndarray  # (ns,) node indices of the assessed channels
    damage: np.ndarray  # (ns,) damage per mission
    damage_per_pass: dict[str, np.ndarray]  # event -> (ns,)
    passes: dict[str, float]  # event -> passes per mission
    histogram: np.ndarray  # critical node's rainflow matrix per mission
    range_edges: np.ndarray  # Pa
    mean_edges: np.ndarray  # Pa


@dataclass
class LoadHistory:
    """Interface forces of the arm in one simulation: time (n,) s, {interface: (n, 3) N}."""

    time: np.ndarray
    forces: dict[str, np.ndarray]


@dataclass
class ExtraFigure:
    """A figure another stage made (study 1, study 2, the arm's mode), copied into the report."""

    section: str  # "study1", "study2" or "arm"
    path: Path
    caption: str


@dataclass
class RatioRange:
    """The headline ratio over the cases of a campaign (studies/qvm-fvm-sensitivity.toml)."""

    study: str  # the study file
    results: str  # its results.csv ("" when the campaign has not been run)
    values: list[float] = field(default_factory=list)  # ratio_qvm_fvm.mission per case


@dataclass
class ReportData:
    title: str
    description: str
    vehicle: str
    part: str
    events: list[str]
    models: list[str]
    mission: dict  # name, description, distance_km
    nodes: np.ndarray  # (n, 3) m
    surface_triangles: np.ndarray  # (nt, 3|6)
    fatigue: dict[str, ModelFatigue]
    loads: dict[str, dict[str, LoadHistory]]  # event -> model -> history
    extra_figures: list[ExtraFigure] = field(default_factory=list)
    extra_markdown: dict[str, list[str]] = field(default_factory=dict)  # section -> Markdown
    yield_strength: float | None = None  # Pa, of the arm's material
    inputs: list[tuple[str, str, str]] = field(default_factory=list)  # (role, path, sha256)
    provenance: list[tuple[str, dict]] = field(default_factory=list)  # (artifact, prov JSON)
    options: dict = field(default_factory=dict)  # the run's options
    convergence: dict | None = None  # hot-spot convergence study (columns, rows, caption)
    arm_checks: dict | None = None  # summary.json arm_checks (Pa, Pa, N/m)
    strength_cases: dict | None = None  # summary.json strength_cases (stages/report/verdict.py)
    ratio_range: RatioRange | None = None  # the headline ratio over the sensitivity campaign
    tyre: MagicFormula | None = None  # the vehicle's slip tyre (its property file), if it has one
    load_levels: dict | None = None  # summary.json load_levels (stages/report/load_levels.py)
    # model -> {station: its fatigue}: the arm assessed beside fr (the full vehicle's fl when
    # the run asks, stages/report/stations.py); every other field is fr's
    stations: dict[str, dict[str, ModelFatigue]] = field(default_factory=dict)
    # summary.json arm_design: the shipped arm's design record judged on this run (the run file's
    # arm_design, pipeline/stage_artifacts/arm_design.py; None without one)
    arm_design: dict | None = None

    @cached_property
    def pseudo_damage(self) -> dict | None:
        """``summary.json``'s ``pseudo_damage`` of the interface loads (None without loads),
        counted once for the page and the summary."""
        if not self.loads:
            return None
        return pseudo_damage_summary(self.loads, _passes(self), run_residue(self.options))


def _count(x: float | None) -> str:
    """Passes, km, MPa: whole numbers with thousands separators from 100 up, else 3 digits."""
    if x is None or not math.isfinite(x):
        return sci(x)
    return f"{x:,.0f}" if abs(x) >= 100 else f"{x:.3g}"


_DECADES = 1e-10  # the damage map's colour scale starts this far below its maximum


def _mm(position_m) -> str:
    return "(" + ", ".join(f"{1e3 * c:.1f}" for c in position_m) + ")"


def damage_ratios(data: ReportData, num: str = "qvm", den: str = "fvm") -> dict[str, float]:
    """Ratio of the damage at each model's own critical node: per pass of each event (the
    largest damage over the surface nodes) and per mission (the critical node's)."""
    fn, fd = data.fatigue[num], data.fatigue[den]
    out = {
        e: ratio(float(fn.damage_per_pass[e].max()), float(fd.damage_per_pass[e].max()))
        for e in data.events
    }
    out["mission"] = ratio(float(fn.summary["damage"]), float(fd.summary["damage"]))
    return out


def _pair(data: ReportData) -> tuple[str, str] | None:
    return ("qvm", "fvm") if {"qvm", "fvm"} <= set(data.models) else None


def _damage_table(data: ReportData) -> Table:
    models = data.models
    pair = _pair(data)
    header = ["event", "passes per mission"]
    header += [f"{m.upper()} damage per pass (max over nodes)" for m in models]
    if pair:
        header.append("QVM / FVM per pass")
    header += [f"{m.upper()} damage per mission at its critical node" for m in models]
    if pair:
        header.append("QVM / FVM per mission")
    rows = []
    for e in data.events:
        f0 = data.fatigue[models[0]]
        row = [e, _count(f0.passes[e])]
        per_pass = [float(data.fatigue[m].damage_per_pass[e].max()) for m in models]
        row += [sci(v) for v in per_pass]
        if pair:
            row.append(sci(ratio(per_pass[models.index("qvm")], per_pass[models.index("fvm")])))
        share = [
            float(data.fatigue[m].summary["events"][e]["damage_per_mission_at_critical_node"])
            for m in models
        ]
        row += [sci(v) for v in share]
        if pair:
            row.append(sci(ratio(share[models.index("qvm")], share[models.index("fvm")])))
        rows.append(row)
    total = [f"mission ({data.mission['distance_km']:g} km)", ""]
    total += [""] * len(models) + ([""] if pair else [])
    mission_d = [float(data.fatigue[m].summary["damage"]) for m in models]
    total += [sci(v) for v in mission_d]
    if pair:
        total.append(sci(ratio(mission_d[models.index("qvm")], mission_d[models.index("fvm")])))
    rows.append(total)
    return Table(
        header,
        rows,
        total_rows=1,
        caption="Miner damage; a pass is one simulated traverse of the event",
    )


def _life_table(data: ReportData) -> Table:
    header = [
        "model",
        "critical node",
        "position (mm)",
        "max equivalent stress (MPa)",
        "damage per mission",
        "life (missions)",
        "life (km)",
    ]
    rows = []
    for m in data.models:
        s = data.fatigue[m].summary
        rows.append(
            [
                m.upper(),
                str(s["critical_node"]),
                _mm(s.get("critical_position_m", [])),
                _count(s.get("critical_max_equivalent_stress_Pa", math.nan) / 1e6),
                sci(s["damage"]),
                sci(s["life_missions"]),
                _count(s["life_km"]),
            ]
        )
    return Table(header, rows, caption="life = 1 / damage per mission (Palmgren-Miner)")


def _answer(data: ReportData) -> str:
    pair = _pair(data)
    if not pair:
        return ""
    r = damage_ratios(data)
    q, f = data.fatigue["qvm"].summary, data.fatigue["fvm"].summary
    per_event = "; ".join(f"{e} {sci(r[e])}" for e in data.events)
    return (
        f"Over the mission ({data.mission['distance_km']:g} km) the quarter-vehicle model "
        f"gives {sci(r['mission'])} times the damage of the full-vehicle model at the "
        f"arm's critical location: life {_count(q['life_km'])} km (QVM) against "
        f"{_count(f['life_km'])} km (FVM). Ratio QVM / FVM of the damage per pass: "
        f"{per_event}. These loads come from the run's vehicle file (for the shipped MPV, "
        "the realistic corner of models/mpv.toml: asymmetric damper at about 0.3 of "
        "critical on the QVM body, rebound stop, polyurethane bump stop from about 28 mm of "
        "wheel travel, rubber lower-arm bushings, a radial-spring tyre with fore-aft force, "
        "no value calibrated to the paper) and the mission's events at road speed. Study 2 "
        "below is the paper's corner as printed, a calibrated reproduction; these lives do "
        "not rest on it." + isolation_text(data.events, _summaries(data)) + _ratio_range_text(data)
    )


def _ratio_range_text(data: ReportData) -> str:
    """The ratio's range over the sensitivity campaign, or that it has not been run."""
    rr = data.ratio_range
    if rr is None:
        return ""
    if not rr.results:
        return (
            f" (The ratio's sensitivity to the pothole's speed, the damper and the bump "
            f"stop's gap is not shown: run `durability campaign --study {rr.study}`.)"
        )
    finite = [v for v in rr.values if math.isfinite(v)]
    if not finite:
        return f" (The sensitivity campaign {rr.results} has no finite ratio.)"
    return (
        f" Over the {len(rr.values)} cases of the sensitivity campaign ({rr.study}: pothole "
        f"speed, damper level, bump-stop gap about this corner) the mission ratio ranges "
        f"from {sci(min(finite))} to {sci(max(finite))} ({rr.results})."
    )


def _validity(data: ReportData) -> str:
    """A warning when the linear-elastic stress at a critical node exceeds the yield strength:
    the S-N (stress-life) model and Miner's rule are then outside their range."""
    if data.yield_strength is None:
        return ""
    over = [
        (m, float(data.fatigue[m].summary.get("critical_max_equivalent_stress_Pa", 0.0)))
        for m in data.models
    ]
    over = [(m, v) for m, v in over if v > data.yield_strength]
    if not over:
        return ""
    peaks = ", ".join(f"{m.upper()} {v / 1e6:.0f} MPa" for m, v in over)
    method = _method_of(data)
    if method == "strain-life":
        return (
            f"The largest linear-elastic equivalent stress at the critical node ({peaks}) "
            f"exceeds the material's yield strength ({data.yield_strength / 1e6:.0f} MPa): "
            "the notch yields there, which the strain-life route takes into account (notch "
            "rule, cyclic stress-strain curve, Masing hystereses); the stress-life lives "
            "beside it are outside the S-N curve's range."
        )
    return (
        f"Caution: the largest linear-elastic equivalent stress at the critical node ({peaks}) "
        f"exceeds the material's yield strength ({data.yield_strength / 1e6:.0f} MPa). The arm "
        "would yield there; stress-life damage and Miner's rule are outside their range, so "
        "read the lives as an indication of the loads' severity, and the QVM/FVM ratio as "
        "the comparison it is."
    )


def _method_of(data: ReportData) -> str:
    first = data.fatigue[data.models[0]].summary.get("method") or {}
    return first.get("name", "stress-life") if isinstance(first, dict) else "stress-life"


def _method_text(data: ReportData) -> str:
    """What the damage was computed with (from the fatigue summaries)."""
    m = data.fatigue[data.models[0]].summary.get("method")
    if not isinstance(m, dict):
        return ""
    dm = m.get("allowable_damage_sum")
    if m.get("name") == "strain-life":
        return (
            f"Method: strain-life (local elastic-plastic): {m.get('notch_rule')} notch rule"
            + (f" with K_p = {m.get('k_p'):g}" if m.get("k_p") else "")
            + f", HCM counting with Masing memory over the mission's sequence of passes, "
            f"damage parameter {m.get('parameter')}; cyclic data: {m.get('cyclic_data')}; "
            f"allowable damage sum D_M = {dm:g}; support factor from each node's related "
            "stress gradient. Damage = Miner sum / D_M, life = 1 / damage."
        )
    return (
        f"Method: stress-life (S-N curve in amplitude, mean stress {m.get('mean_stress')}, "
        f"Miner {m.get('miner')}), allowable damage sum D_M = {dm:g}, support factor from "
        "each node's related stress gradient. Damage = Miner sum / D_M, life = 1 / damage."
    )


def _routes_table(data: ReportData) -> Table | None:
    """Stress-life and strain-life lives side by side at the critical nodes of both routes."""
    rows = []
    for m in data.models:
        s = data.fatigue[m].summary
        alt = s.get("alternative")
        if not isinstance(alt, dict) or not isinstance(s.get("method"), dict):
            continue
        this, other = s["method"]["name"], (alt.get("method") or {}).get("name", "other")
        km = lambda v: _count(v) if v is not None else "infinite"  # noqa: E731
        rows.append(
            [
                m.upper(),
                str(s["critical_node"]),
                f"{this} (its critical node)",
                km(s.get("life_km")),
                km(alt["at_critical_node"]["life_km"]),
            ]
        )
        rows.append(
            [
                m.upper(),
                str(alt["critical_node"]),
                f"{other} (its critical node)",
                km(alt["this_method_at_its_critical_node"]["life_km"]),
                km(alt["at_its_critical_node"]["life_km"]),
            ]
        )
    if not rows:
        return None
    this = _method_of(data)
    other = "stress-life" if this == "strain-life" else "strain-life"
    return Table(
        ["model", "node", "critical node of", f"life {this} (km)", f"life {other} (km)"],
        rows,
        caption="both routes at the critical node of each: the method used for the "
        f"answer is {this}",
    )


def _static_table(data: ReportData) -> Table | None:
    rows = []
    for m in data.models:
        s = data.fatigue[m].summary
        if "min_static_safety" not in s:
            continue
        chk = s.get("static_check", {})
        v = s["min_static_safety"]
        rows.append(
            [
                m.upper(),
                sci(v) if v is not None else "-",
                str(chk.get("failing_nodes", "-")),
                ", ".join(map(str, chk.get("worst_nodes", [])[:5])) or "none",
            ]
        )
    if not rows:
        return None
    return Table(
        ["model", "min static safety R_e / max |sigma_eq|", "nodes below 1", "worst nodes"],
        rows,
        caption="static strength check at every surface node (local elastic stress, "
        "no plastic support): it fails where the safety is below 1",
    )


def _arm_checks_section(c: dict) -> Section:
    """The arm's strength under the 3 g jounce and its ball joint's stiffness (durability static)."""
    vm, re, k = c["jounce_3g_max_von_mises"], c["yield"], c["ball_joint_stiffness"]
    rows = [
        [
            "largest von Mises, 3 g jounce (MPa)",
            f"{vm / 1e6:.0f}",
            f"below the yield strength {re / 1e6:.0f} MPa",
            "yes" if vm < re else "NO",
        ],
        [
            "ball joint vertical stiffness, both eyes clamped (kN/mm)",
            f"{k / 1e6:.2f}",
            "at least 3 kN/mm",
            "yes" if k >= 3e6 else "NO",
        ],
    ]
    return Section(
        "arm-checks",
        "The arm's static checks",
        paragraphs=[
            "durability static --jounce 3 on the flex body's full FE model: the tyre at three times "
            "its static load, the wheel risen until the bump stop's pad and the wound-up torsion bar "
            "hold it together, both bushing eyes clamped (largest von Mises off the interfaces' rigid "
            "patches)."
        ],
        tables=[Table(["check", "value", "requirement", "met"], rows)],
    )


def _convergence_section(data: ReportData) -> Section:
    c = data.convergence
    if not c:
        return Section(
            "convergence",
            "Hot-spot mesh convergence",
            paragraphs=[
                "The hot-spot convergence study's data (meshes/convergence.json) is not present "
                "in this build: the peak stress has not been shown to be mesh-converged."
            ],
        )
    return Section(
        "convergence",
        "Hot-spot mesh convergence",
        paragraphs=[str(c.get("description", ""))] if c.get("description") else [],
        tables=[
            Table(
                [str(h) for h in c["columns"]],
                [[str(x) for x in r] for r in c["rows"]],
                caption=str(c.get("caption", "")),
            )
        ],
    )


def view_towards(nodes: np.ndarray, triangles: np.ndarray, node: int) -> tuple[float, float]:
    """Elevation and azimuth (deg, matplotlib's 3-D view) of a camera looking at ``node`` from
    outside: along the mean outward normal of its surface triangles, tilted to at least 20 deg
    so the part's shape still reads."""
    tri = np.asarray(triangles)
    touching = tri[np.any(tri == node, axis=1)][:, :3]  # a mid-edge node counts too
    if touching.size == 0:
        return 35.0, -60.0
    p = nodes[touching]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]).sum(axis=0)
    n = n / max(np.linalg.norm(n), 1e-300)
    elev = math.degrees(math.asin(np.clip(n[2], -1.0, 1.0)))
    elev = math.copysign(max(abs(elev), 20.0), elev if elev != 0 else 1.0)
    return elev, math.degrees(math.atan2(n[1], n[0]))


def _copy(src: Path, out_dir: Path, name: str) -> str:
    shutil.copyfile(src, out_dir / name)
    return name


def write_report(data: ReportData, out_dir: Path) -> str:
    """Write the figures into ``out_dir`` and return the HTML of ``index.html``."""
    out_dir = Path(out_dir)
    sections: list[Section] = []
    n_figures = 1 + 2 * len(data.models) + len(data.events)
    progress = bar(total=n_figures, desc="report figures", unit="fig")
    # the first section: target, life at P_S, margin, the strength cases
    verdict = verdict_section(data.fatigue, data.strength_cases, data.stations)
    if verdict is not None:
        sections.append(verdict)
    if data.arm_design is not None:  # what the design loop found, and what binds
        sections.append(arm_design_section(data.arm_design))

    # -- the answer: damage and life, QVM against FVM -----------------------------------------
    damage_png = "damage-per-event.png"
    damage_per_event_figure(
        data.events,
        {
            m: [float(data.fatigue[m].damage_per_pass[e].max()) for e in data.events]
            for m in data.models
        },
        out_dir / damage_png,
        "largest damage per pass over the arm's surface",
    )
    progress.update()
    maps = []
    top = max(float(np.max(data.fatigue[m].damage)) for m in data.models)
    for m in data.models:
        fat = data.fatigue[m]
        field_all = np.zeros(data.nodes.shape[0])  # interior nodes are not drawn
        field_all[fat.surface_nodes] = fat.damage
        png = f"damage-map-{m}.png"
        crit = fat.summary["critical_node"]
        elev, azim = view_towards(data.nodes, data.surface_triangles, crit)
        render_surface_field(
            data.nodes,
            data.surface_triangles,
            field_all,
            out_dir / png,
            f"{data.part}: damage per mission, {m.upper()} (critical node {crit})",
            "damage per mission (log scale)",
            log=True,
            vmin=top * _DECADES if top > 0 else None,
            vmax=top if top > 0 else None,
            elev=elev,
            azim=azim,
        )
        progress.update()
        maps.append(
            Figure(
                png,
                f"{m.upper()}: Miner damage per mission on the arm's surface, "
                f"common log colour scale (ten decades below the larger "
                f"maximum; Miner sums of an S-N slope of 5 to 9 span tens of "
                f"decades), seen from outside the critical node {crit} at "
                f"{_mm(fat.summary.get('critical_position_m', []))} mm.",
                width=560,
            )
        )
    sections.append(
        Section(
            "damage",
            "Damage and life: QVM against FVM",
            answer=_answer(data),
            paragraphs=[
                p
                for p in (
                    f"Mission: {data.mission['description']} (one mission = "
                    f"{data.mission['distance_km']:g} km).",
                    _method_text(data),
                    _validity(data),
                )
                if p
            ],
            tables=[
                t
                for t in (
                    _damage_table(data),
                    isolation_table(data.events, _summaries(data)),
                    _life_table(data),
                    _routes_table(data),
                    _static_table(data),
                )
                if t is not None
            ],
            figures=[
                Figure(
                    damage_png,
                    "Largest damage per pass of each event over the arm's "
                    "surface nodes, QVM and FVM (log scale).",
                )
            ]
            + maps,
        )
    )

    if (both := stations_section(data.fatigue, data.stations, data.events)) is not None:
        sections.append(both)  # the arm at fl beside fr
    if data.arm_checks:
        sections.append(_arm_checks_section(data.arm_checks))
    sections.append(_convergence_section(data))

    # -- rainflow matrix of the critical node ------------------------------------------------
    rf = []
    for m in data.models:
        fat = data.fatigue[m]
        png = f"rainflow-{m}.png"
        rainflow_matrix_figure(
            fat.histogram,
            fat.range_edges,
            fat.mean_edges,
            out_dir / png,
            f"{m.upper()}: rainflow matrix of the critical node "
            f"{fat.summary['critical_node']} over the mission "
            f"({fat.summary.get('equivalent', '')})",
        )
        progress.update()
        rf.append(
            Figure(
                png,
                f"{m.upper()}: cycles per mission of the critical node's "
                "equivalent stress (all events, weighted by their passes), by "
                "range and mean.",
                width=480,
            )
        )
    sections.append(Section("rainflow", "Rainflow matrix of the critical node", figures=rf))

    # -- load histories ----------------------------------------------------------------------
    lf = []
    for e in data.events:
        png = f"loads-{e}.png"
        interface_forces_figure(
            {m: (h.time, h.forces) for m, h in data.loads[e].items()},
            out_dir / png,
            f"{data.vehicle}, {e}: forces on the arm at its interfaces (arm frame)",
        )
        progress.update()
        lf.append(
            Figure(
                png,
                f"{e}: joint reaction forces at the arm's interfaces, "
                "QVM (dashed) and FVM (solid).",
                width=900,
            )
        )
    sections.append(Section("loads", "Load histories at the arm's interfaces", figures=lf))
    if data.loads:  # pseudo-damage and spectra of the interface loads
        sections.append(
            load_history_section(data.pseudo_damage, data.loads, _passes(data), out_dir)
        )

    if data.load_levels is not None:  # peak tyre forces against published ranges
        sections.append(load_levels_section(data.load_levels, data.events))

    if data.tyre is not None:  # the vehicle's tyre: its Magic Formula's curves
        sections.append(tyre_curves_section(data.tyre, out_dir))

    # -- the studies and the arm -------------------------------------------------------------
    for key, title, text in (
        (
            "study1",
            "Study 1: saloon, QVM against FVM (paper Figs 4-5)",
            "The paper's first study reproduced in Exudyn: 12 mm kerb and 50 mm pothole at the "
            "rear-right wheel.",
        ),
        (
            "study2",
            "Study 2, a calibrated reproduction: the paper's MPV corner as printed "
            "(models/mpv-paper.toml, its 2.5 mm bump-stop gap calibrated to the "
            "paper's impact counts), flexible and rigid arm (paper Figs 7-8)",
            "The detailed double-wishbone corner, QVM against the four corners of the FVM, "
            "12 mm and 3 mm steps at the front-right wheel.",
        ),
        ("arm", "The lower arm", "The flexible body's first fixed-interface mode."),
    ):
        figs = [
            Figure(_copy(f.path, out_dir, f"{key}-{f.path.name}"), f.caption, width=560)
            for f in data.extra_figures
            if f.section == key
        ]
        blocks = data.extra_markdown.get(key, [])
        if figs or blocks:
            sections.append(Section(key, title, paragraphs=[text], markdown=blocks, figures=figs))

    progress.close()
    # -- provenance --------------------------------------------------------------------------
    sections.append(_provenance(data))
    return render_page(
        f"Durability report: {data.part} on the {data.vehicle}", data.description, sections
    )


def _provenance(data: ReportData) -> Section:
    versions: dict[str, set[str]] = {}
    for _, prov in data.provenance:
        for lib, v in prov.get("versions", {}).items():
            versions.setdefault(lib, set()).add(str(v))
    vt = Table(
        ["package", "version"],
        [[k, ", ".join(sorted(v))] for k, v in sorted(versions.items())],
        caption="versions recorded in the artifacts (several = artifacts disagree)",
    )
    it = Table(
        ["input", "file", "SHA-256"],
        [[r, p, h] for r, p, h in data.inputs],
        mono_columns=(1, 2),
        caption="the run's inputs",
    )
    rows = []
    for path, prov in data.provenance:
        opts = json.dumps(prov.get("options", {}), sort_keys=True)
        ins = "; ".join(
            f"{k} {v.get('sha256', '')[:12]}" for k, v in sorted(prov.get("inputs", {}).items())
        )
        rows.append([path, prov.get("stage", ""), opts, ins])
    at = Table(
        ["artifact", "stage", "options", "inputs (SHA-256, first 12)"],
        rows,
        mono_columns=(0, 2, 3),
        caption="every artifact the report read, as recorded beside it",
    )
    ot = Table(
        ["stage", "options"],
        [[k, json.dumps(v, sort_keys=True)] for k, v in data.options.items()],
        mono_columns=(1,),
        caption="the run file's options per stage",
    )
    return Section("provenance", "Provenance", tables=[it, ot, vt, at])


def summary_json(data: ReportData) -> dict:
    """``build/damage/summary.json`` (contract): per model the mission's ``damage``,
    ``life_km`` and ``critical_node``; plus life in missions, the ratios and the arm's static
    checks."""
    out: dict = {}
    for m in data.models:
        s = data.fatigue[m].summary
        out[m] = {
            "damage": float(s["damage"]),
            "life_km": s["life_km"],
            "critical_node": int(s["critical_node"]),
            "life_missions": s["life_missions"],
            "min_static_safety": s.get("min_static_safety"),
            "method": (s.get("method") or {}).get("name")
            if isinstance(s.get("method"), dict)
            else None,
            "damage_per_pass": {
                e: float(data.fatigue[m].damage_per_pass[e].max()) for e in data.events
            },
            **model_verdict(s),  # life_km_at_ps, load_factor (a campaign's --subject-to keys)
        }
    for m, keys in stations_summary(data.fatigue, data.stations, data.events).items():
        out[m] |= keys  # stations (fr, fl) and governing_station, after fr's keys
    if _pair(data):
        out["ratio_qvm_fvm"] = damage_ratios(data)
    out["mission"] = data.mission
    out.update(isolation_summary(_summaries(data)))  # damage_isolated, cross_event_share
    if data.load_levels is not None:  # the front stations' peak tyre forces (a run's, not a case's)
        out["load_levels"] = data.load_levels
    if data.loads:  # the interface loads' pseudo-damage (a campaign case's summary has no loads)
        out["pseudo_damage"] = data.pseudo_damage
    if (verdict := verdict_summary(data.fatigue, data.strength_cases, data.stations)) is not None:
        out["verdict"] = verdict
    if data.strength_cases is not None:  # the shipped arm's strength cases
        out["strength_cases"] = data.strength_cases
    if data.arm_checks is not None:  # the shipped arm's static checks (none for a user's arm)
        out["arm_checks"] = data.arm_checks
    if data.arm_design is not None:  # the shipped arm's design constraints on this run
        out["arm_design"] = data.arm_design
    return _finite(out)


def _summaries(data: ReportData) -> dict[str, dict]:
    """The fatigue summary of each model."""
    return {m: data.fatigue[m].summary for m in data.models}


def _passes(data: ReportData) -> dict[str, dict[str, float]]:
    """Passes per mission of each event, per model (the fatigue stage's)."""
    return {m: data.fatigue[m].passes for m in data.models}


def _finite(obj):
    """JSON has no inf or nan: write them as null (a life of no damage, a ratio of 0 / 0)."""
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj

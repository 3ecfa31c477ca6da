"""``durability fatigue``: damage per surface node for each event and over a mission profile,
life in missions and km, the critical node, by the strain-life route (default) or the
stress-life route; writes ``<out>.npz`` (+ provenance ``.json``), ``<out>.summary.json`` and
``<out>.vtu`` (point data damage, life, max_equivalent_stress, static_safety, support_factor).

The other route is computed too (the stress-life one always; the strain-life one when the
stress artifacts are given) and kept beside, for the report's side-by-side lives."""

from __future__ import annotations

import argparse
from pathlib import Path

import meshio
import numpy as np

from models.config.materials import load_fatigue, load_strain_life
from models.config.params import PACKAGE_DATA, Params, file_sha256
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import atomic_path, provenance, read_json, read_npz, write_json, write_npz
from pipeline.checks import bounded_int
from pipeline.commands.damage import (
    add_material_arguments,
    add_strain_life_arguments,
    check_strain_life_arguments,
)
from pipeline.runner import PROJECT_ROOT
from stages.fatigue import EventCycles, load_material, load_mission
from stages.fatigue.assessment import both_routes
from stages.fatigue.results import critical_cycles, damage_arrays, summary
from stages.fatigue.strain_life import strain_life_model
from stages.fatigue.support import peak_state_gradient
from stages.rainflow import histogram_edges, range_mean_histogram

HELP = "damage and life of every surface node over a mission profile (npz, JSON, VTU)"
ORDER = 60

CYCLES_KEYS = (
    "range",
    "mean",
    "count",
    "offsets",
    "channel_node",
    "channel_plane",
    "max_abs_equivalent",
    "event",
    "duration",
    "equivalent",
    "residue",
)
VTK_CELLS = {4: "tetra", 10: "tetra10"}
METHODS = ("strain-life", "stress-life")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--cycles",
        type=Path,
        nargs="+",
        required=True,
        help="cycles artifacts, one per event of the mission (build/cycles/*.npz)",
    )
    p.add_argument(
        "--stress",
        type=Path,
        nargs="*",
        default=[],
        help="stress artifacts of the same events (their turning points: needed by "
        "the strain-life route; the critical node's are kept)",
    )
    p.add_argument(
        "--sim",
        type=Path,
        nargs="*",
        default=[],
        help="simulation artifacts of the same events: their peak load states give "
        "each node's related stress gradient and support factor (without them "
        "the support factor is 1)",
    )
    p.add_argument("--flex", type=Path, required=True, help="flex artifact (mesh for the VTU)")
    p.add_argument(
        "--mission",
        type=Path,
        default=PACKAGE_DATA / "missions" / "default.toml",
        help="mission profile (default models/missions/default.toml)",
    )
    p.add_argument(
        "--events-dir",
        type=Path,
        default=PACKAGE_DATA / "events",
        help="event files, for the road length of distance-based mission entries",
    )
    p.add_argument("--out", type=Path, required=True, help="damage artifact build/damage/<...>.npz")
    p.add_argument(
        "--method",
        choices=METHODS,
        default="strain-life",
        help="strain-life (default: notch rule, HCM over the mission's sequence of "
        "passes, damage parameter) or stress-life (S-N curve, Miner)",
    )
    add_material_arguments(p)
    add_strain_life_arguments(p)
    p.add_argument(
        "--bins",
        type=bounded_int(1, 1000, "bins per axis"),
        default=32,
        help="bins of the critical node's rainflow matrix per axis (default 32)",
    )


def pass_distance(events_dir: Path, event: str, duration: float) -> float:
    """Road length (m) of the event's profile that one simulated pass covers.

    The tyre starts at x = 0 and moves at the traverse speed for ``duration`` s; the event's
    road runs from its profile's ``position`` to its ``length``.
    """
    p = Params.load(events_dir / f"{event}.toml")
    length = p.quantity("profile.length", "m", positive=True)
    start = p.quantity("profile.position", "m", nonnegative=True)
    speed = p.quantity("traverse.speed", "m/s", positive=True)
    return max(0.0, min(length, speed * duration) - start)


def _load_cycles(paths: list[Path]) -> tuple[dict[str, EventCycles], dict[str, dict]]:
    events, meta = {}, {}
    for path in paths:
        a = read_npz(path, required=CYCLES_KEYS)
        name = str(a["event"])
        if name in events:
            raise InputError(path, "event", "one cycles artifact per event", name)
        events[name] = EventCycles(
            a["range"],
            a["mean"],
            a["count"],
            a["offsets"],
            a["channel_node"],
            a["channel_plane"],
            a["max_abs_equivalent"],
        )
        meta[name] = {
            "path": path,
            "duration": float(a["duration"]),
            "equivalent": str(a["equivalent"]),
            "residue": str(a["residue"]),
        }
    kinds = {(m["equivalent"], m["residue"]) for m in meta.values()}
    if len(kinds) > 1:
        raise InputError(
            paths[0],
            "equivalent",
            "the same equivalent stress and residue policy for every event",
            sorted(kinds),
        )
    return events, meta


def _recorded(path: Path, role: str) -> str | None:
    """The SHA-256 that ``path``'s provenance records for its input ``role`` (None: unknown)."""
    j = Path(path).with_suffix(".json")
    if not j.exists():
        return None
    return read_json(j).get("inputs", {}).get(role, {}).get("sha256")


def _resolve(recorded: str, artifact: Path) -> Path:
    """An input path as a provenance records it (:func:`pipeline.artifacts.portable_path`):
    relative to the artifact's folder, else to the project's root, else absolute."""
    p = Path(recorded)
    for candidate in (Path(artifact).parent / p, PROJECT_ROOT / p, p):
        if candidate.exists():
            return candidate
    return p


def _check_provenance(meta: dict, stresses: dict[str, Path], flex: Path) -> None:
    """Refuse cycles of another stress artifact, stress of another flex body, and events of
    different vehicle models (by the provenance recorded beside each artifact)."""
    flex_sha = file_sha256(flex)
    models = {}
    for e, path in stresses.items():
        rec = _recorded(meta[e]["path"], "stress")
        if rec is not None and rec != file_sha256(path):
            raise InputError(
                meta[e]["path"],
                "inputs.stress",
                f"cycles counted from {path}",
                "cycles of another stress artifact",
            )
        rec = _recorded(path, "flex")
        if rec is not None and rec != flex_sha:
            raise InputError(
                path,
                "inputs.flex",
                f"stress recovered on {flex}",
                "stress of another flex artifact",
            )
        sim = (
            read_json(path.with_suffix(".json")).get("inputs", {}).get("sim", {})
            if path.with_suffix(".json").exists()
            else {}
        )
        sim_json = _resolve(sim.get("path", ""), path).with_suffix(".json")
        if sim and sim_json.is_file():
            models[e] = read_json(sim_json).get("options", {}).get("model")
    if len(set(models.values())) > 1:
        raise InputError(
            next(iter(stresses.values())),
            "inputs.sim",
            "simulations of one vehicle model for every event",
            dict(sorted(models.items())),
        )


def _by_event(
    paths: list[Path], events: dict, required: tuple[str, ...], what: str, key: str = "event"
) -> dict[str, tuple[Path, dict]]:
    out = {}
    for path in paths:
        a = read_npz(path, required=required)
        e = str(a[key]) if key in a else None
        if e is None:
            prov = (
                read_json(path.with_suffix(".json")) if path.with_suffix(".json").exists() else {}
            )
            e = Path(str(prov.get("options", {}).get("event", ""))).stem
        if e not in events:
            raise InputError(path, key, f"{what} of one of the events {sorted(events)}", e)
        out[e] = (path, a)
    return out


def run(args: argparse.Namespace) -> int:
    materials = Params.load(args.materials)
    material = load_material(materials, args.material)
    mission = load_mission(Params.load(args.mission), args.mission.stem)
    events, meta = _load_cycles(args.cycles)
    missing = sorted(set(mission.events) - set(events))
    extra = sorted(set(events) - set(mission.events))
    if missing or extra:
        raise InputError(
            args.mission,
            "events",
            f"cycles for exactly the mission's events ({', '.join(mission.events)})",
            f"missing {missing}, not in the mission {extra}",
        )
    events = {e: events[e] for e in mission.events}  # the mission file's order
    passes = {}
    for e, spec in mission.events.items():
        dist = (
            None
            if spec.count is not None
            else pass_distance(args.events_dir, e, meta[e]["duration"])
        )
        passes[e] = spec.passes(dist)
    flex = read_npz(args.flex, required=("nodes", "elements", "surface_triangles"))
    stress = _by_event(args.stress, events, ("turning_points", "offsets", "event"), "stress")
    _check_provenance(meta, {e: p for e, (p, _) in stress.items()}, args.flex)
    strain = args.method == "strain-life"
    if strain and set(stress) != set(events):
        raise InputError(
            None,
            "--stress",
            "a stress artifact of every event for the strain-life route",
            f"events without: {sorted(set(events) - set(stress))}",
        )
    nodes_any = next(iter(events.values())).channel_node
    if nodes_any.size and nodes_any.max() >= flex["nodes"].shape[0]:
        raise InputError(args.flex, "nodes", "the mesh the stress was recovered on")
    tps = {e: (a["turning_points"], a["offsets"]) for e, (_, a) in stress.items()}
    for e, (_, off) in tps.items():
        if off.size != events[e].offsets.size:
            raise InputError(
                stress[e][0],
                "offsets",
                "the channels of its cycles artifact",
                f"{off.size - 1} channels against {events[e].offsets.size - 1}",
            )

    # related stress gradient and support factors (1 without simulations)
    n_planes = int(next(iter(events.values())).channel_plane.max()) + 1
    surface = nodes_any[::n_planes]
    G = np.zeros(surface.size)
    sims = (
        _by_event(args.sim, events, ("arm.modal_q",), "simulation", key="__none__")
        if args.sim
        else {}
    )
    if sims:
        modes = read_npz(args.flex, required=("stress_modes",))["stress_modes"]
        hot = [int(events[e].channel_node[np.argmax(events[e].max_abs_equivalent)]) for e in sims]
        G = peak_state_gradient(
            flex["nodes"],
            flex["elements"],
            flex["surface_triangles"],
            modes,
            [a["arm.modal_q"] for _, a in sims.values()],
            hot,
            surface,
        )
    model = None
    if stress:
        check_strain_life_arguments(args)
        model = strain_life_model(
            load_strain_life(materials, args.material),
            load_fatigue(materials, args.material),
            args.parameter,
            args.notch_rule,
            args.k_p,
        )
    res, alt, this_method, other_method = both_routes(
        events,
        tps,
        passes,
        material,
        model,
        G,
        method=args.method,
        miner=args.miner,
        mean_stress=args.mean_stress,
    )
    crit_channel = res.critical * n_planes + int(res.plane[res.critical])
    crit_tp = {
        e: a["turning_points"][a["offsets"][crit_channel] : a["offsets"][crit_channel + 1]]
        for e, (_, a) in stress.items()
    }
    arrays = damage_arrays(res, events, passes, mission.distance, n_planes, G, crit_tp, alt)
    r_all, m_all, w_all = critical_cycles(res, events, passes, n_planes)
    r_edges, m_edges = histogram_edges(r_all, m_all, args.bins)
    arrays["critical.histogram"] = range_mean_histogram(r_all, m_all, w_all, r_edges, m_edges)
    arrays["critical.histogram.range_edges"] = r_edges
    arrays["critical.histogram.mean_edges"] = m_edges
    inputs = {f"cycles.{e}": meta[e]["path"] for e in events}
    inputs |= {f"stress.{e}": p for e, (p, _) in stress.items()}
    inputs |= {f"sim.{e}": p for e, (p, _) in sims.items()}
    inputs.update(flex=args.flex, mission=args.mission, materials=args.materials)
    options = {
        "material": args.material,
        "method": args.method,
        "mean_stress": args.mean_stress,
        "miner": args.miner,
        "parameter": args.parameter,
        "notch_rule": args.notch_rule,
        "k_p": args.k_p,
        "bins": args.bins,
    }
    km = mission.distance / 1000.0
    crit_node = int(res.nodes[res.critical])
    doc = summary(
        res,
        method=this_method,
        options={
            "material": args.material,
            "equivalent": next(iter(meta.values()))["equivalent"],
            "residue": next(iter(meta.values()))["residue"],
            "mean_stress": args.mean_stress,
            "miner": args.miner,
        },
        mission={"name": mission.name, "description": mission.description, "distance_km": km},
        passes=passes,
        position=flex["nodes"][crit_node].tolist(),
        alternative=alt,
        alternative_method=other_method,
    )
    out = args.out
    write_vtu(
        out.with_suffix(".vtu"),
        flex,
        res.nodes,
        {
            "damage": res.damage,
            "life": res.life_missions,
            "max_equivalent_stress": res.max_equivalent_stress,
            "static_safety": res.static_safety,
            "support_factor": res.support,
        },
    )
    write_json(out.with_suffix(".summary.json"), doc)
    write_npz(out, arrays, provenance("fatigue", options, inputs))
    life = doc["life_km"]
    say(
        f"fatigue ({args.method}): mission D = {doc['damage']:.4g} at node {crit_node}, life "
        + (f"{life:.4g} km" if life is not None else "infinite")
        + f"; min static safety {doc['min_static_safety']} -> {out}"
    )
    return 0


def write_vtu(
    path: Path, flex: dict, surface_nodes: np.ndarray, fields: dict[str, np.ndarray]
) -> None:
    """The arm's volume mesh with point data; nodes that were not assessed (interior) are NaN."""
    elements = flex["elements"]
    cell = VTK_CELLS.get(elements.shape[1])
    if cell is None:
        raise InputError(None, "elements", "Tet4 or Tet10 elements", elements.shape[1])
    point_data = {}
    for name, values in fields.items():
        full = np.full(flex["nodes"].shape[0], np.nan)
        full[surface_nodes] = values
        point_data[name] = full
    mesh = meshio.Mesh(flex["nodes"], [(cell, elements)], point_data=point_data)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu")

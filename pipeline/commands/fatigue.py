"""``durability fatigue``: damage per surface node for each event and over a mission profile,
life in missions and km, the critical node; writes ``<out>.npz`` (+ provenance ``.json``),
``<out>.summary.json`` and ``<out>.vtu`` (point data damage, life, max_equivalent_stress)."""
from __future__ import annotations

import argparse
from pathlib import Path

import meshio
import numpy as np

from models.errors import InputError
from models.params import PACKAGE_DATA, Params
from models.progress import say
from pipeline.checks import bounded_int
from pipeline.artifacts import atomic_path, provenance, read_npz, write_json, write_npz
from pipeline.commands.damage import add_material_arguments
from stages.fatigue import EventCycles, assess, load_material, load_mission
from stages.rainflow import histogram_edges, range_mean_histogram

HELP = "damage and life of every surface node over a mission profile (npz, JSON, VTU)"
ORDER = 60

CYCLES_KEYS = ("range", "mean", "count", "offsets", "channel_node", "channel_plane",
               "max_abs_equivalent", "event", "duration", "equivalent", "residue")
VTK_CELLS = {4: "tetra", 10: "tetra10"}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--cycles", type=Path, nargs="+", required=True,
                   help="cycles artifacts, one per event of the mission (build/cycles/*.npz)")
    p.add_argument("--stress", type=Path, nargs="*", default=[],
                   help="stress artifacts of the same events: the critical node's turning points "
                        "are kept (optional)")
    p.add_argument("--flex", type=Path, required=True, help="flex artifact (mesh for the VTU)")
    p.add_argument("--mission", type=Path, default=PACKAGE_DATA / "missions" / "default.toml",
                   help="mission profile (default models/missions/default.toml)")
    p.add_argument("--events-dir", type=Path, default=PACKAGE_DATA / "events",
                   help="event files, for the road length of distance-based mission entries")
    p.add_argument("--out", type=Path, required=True, help="damage artifact build/damage/<...>.npz")
    add_material_arguments(p)
    p.add_argument("--bins", type=bounded_int(1, 1000, "bins per axis"), default=32,
                   help="bins of the critical node's rainflow "
                   "matrix per axis (default 32)")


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
        events[name] = EventCycles(a["range"], a["mean"], a["count"], a["offsets"],
                                   a["channel_node"], a["channel_plane"], a["max_abs_equivalent"])
        meta[name] = {"path": path, "duration": float(a["duration"]),
                      "equivalent": str(a["equivalent"]), "residue": str(a["residue"])}
    kinds = {(m["equivalent"], m["residue"]) for m in meta.values()}
    if len(kinds) > 1:
        raise InputError(paths[0], "equivalent", "the same equivalent stress and residue policy "
                         "for every event", sorted(kinds))
    return events, meta


def run(args: argparse.Namespace) -> int:
    material = load_material(Params.load(args.materials), args.material)
    mission = load_mission(Params.load(args.mission), args.mission.stem)
    events, meta = _load_cycles(args.cycles)
    missing = sorted(set(mission.events) - set(events))
    extra = sorted(set(events) - set(mission.events))
    if missing or extra:
        raise InputError(args.mission, "events", f"cycles for exactly the mission's events "
                         f"({', '.join(mission.events)})",
                         f"missing {missing}, not in the mission {extra}")
    passes = {}
    for e, spec in mission.events.items():
        dist = None if spec.count is not None else pass_distance(args.events_dir, e,
                                                                 meta[e]["duration"])
        passes[e] = spec.passes(dist)
    flex = read_npz(args.flex, required=("nodes", "elements"))
    try:
        res = assess(events, passes, material, miner=args.miner, mean_stress=args.mean_stress)
    except ValueError as exc:
        raise InputError(args.cycles[0], "channels", "cycles of the same channels per event",
                         str(exc)) from None
    if res.nodes.size and res.nodes.max() >= flex["nodes"].shape[0]:
        raise InputError(args.flex, "nodes", "the mesh the stress was recovered on")
    km = mission.distance / 1000.0
    crit = res.critical
    crit_node = int(res.nodes[crit])
    n_planes = int(next(iter(events.values())).channel_plane.max()) + 1
    crit_channel = crit * n_planes + int(res.plane[crit])

    arrays: dict[str, np.ndarray] = {
        "surface_nodes": res.nodes, "plane": res.plane, "damage": res.damage,
        "life_missions": res.life_missions, "life_km": res.life_missions * km,
        "max_equivalent_stress": res.max_equivalent_stress,
        "critical_node": np.array(crit_node, dtype=np.int64),
        "critical.surface_index": np.array(crit, dtype=np.int64),
        "mission_distance": np.array(mission.distance),
    }
    crit_r, crit_m, crit_w = [], [], []
    for e, ev in events.items():
        arrays[f"damage.{e}"] = res.damage_per_pass[e]
        arrays[f"passes.{e}"] = np.array(passes[e])
        sl = slice(ev.offsets[crit_channel], ev.offsets[crit_channel + 1])
        for key, val in (("range", ev.range[sl]), ("mean", ev.mean[sl]), ("count", ev.count[sl])):
            arrays[f"critical.{key}.{e}"] = val
        crit_r.append(ev.range[sl])
        crit_m.append(ev.mean[sl])
        crit_w.append(ev.count[sl] * passes[e])
    r_all, m_all, w_all = map(np.concatenate, (crit_r, crit_m, crit_w))
    r_edges, m_edges = histogram_edges(r_all, m_all, args.bins)
    arrays["critical.histogram"] = range_mean_histogram(r_all, m_all, w_all, r_edges, m_edges)
    arrays["critical.histogram.range_edges"] = r_edges
    arrays["critical.histogram.mean_edges"] = m_edges
    inputs = {f"cycles.{e}": meta[e]["path"] for e in events}
    for path in args.stress:
        s = read_npz(path, required=("turning_points", "offsets", "event"))
        e = str(s["event"])
        if e in events:
            tp = s["turning_points"][s["offsets"][crit_channel]:s["offsets"][crit_channel + 1]]
            arrays[f"critical.turning_points.{e}"] = tp
            inputs[f"stress.{e}"] = path
    inputs.update(flex=args.flex, mission=args.mission, materials=args.materials)

    options = {"material": args.material, "mean_stress": args.mean_stress, "miner": args.miner,
               "bins": args.bins}
    equivalent = next(iter(meta.values()))["equivalent"]
    summary = {
        "material": args.material, "mean_stress": args.mean_stress, "miner": args.miner,
        "equivalent": equivalent, "residue": next(iter(meta.values()))["residue"],
        "mission": {"name": mission.name, "description": mission.description,
                    "distance_km": km},
        "damage": float(res.damage[crit]), "life_missions": float(res.life_missions[crit]),
        "life_km": float(res.life_missions[crit] * km), "critical_node": crit_node,
        "critical_position_m": flex["nodes"][crit_node].tolist(),
        "critical_max_equivalent_stress_Pa": float(res.max_equivalent_stress[crit]),
        "events": {e: {"passes_per_mission": passes[e],
                       "damage_per_pass_at_critical_node": float(res.damage_per_pass[e][crit]),
                       "damage_per_mission_at_critical_node":
                           float(passes[e] * res.damage_per_pass[e][crit]),
                       "max_damage_per_pass": float(res.damage_per_pass[e].max()),
                       "node_of_max_damage_per_pass":
                           int(res.nodes[np.argmax(res.damage_per_pass[e])])}
                   for e in events},
    }
    out = args.out
    write_vtu(out.with_suffix(".vtu"), flex, res.nodes,
              {"damage": res.damage, "life": res.life_missions,
               "max_equivalent_stress": res.max_equivalent_stress})
    write_json(out.with_suffix(".summary.json"), summary)
    write_npz(out, arrays, provenance("fatigue", options, inputs))
    say(f"fatigue: mission D = {summary['damage']:.4g} at node {crit_node}, life "
        f"{summary['life_missions']:.4g} missions = {summary['life_km']:.4g} km -> {out}")
    return 0


def write_vtu(path: Path, flex: dict, surface_nodes: np.ndarray,
              fields: dict[str, np.ndarray]) -> None:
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

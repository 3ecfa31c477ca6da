"""Mesh convergence of the shipped arm's hot spots: ``python -m tools.mesh_convergence``.

(A tool above the floors, run from the checkout like ``python -m meshes.generate``, since the
mesh generator is no installed package: it drives the mesh generator, the mesh stage's import,
the reduce stage's assembly and the static stage, which the layers keep apart inside the
package.)

Three meshes of the same geometry (``meshes/lower_arm.toml``) that differ only in the element
size on the hot spots' fillets (``refinement.size_ratio`` of the global size, times 2, 1 and
2/3), each through the mesh stage's import and the static stage's full FE solve under the arm's
3 g jounce case with both bushing eyes clamped (:mod:`stages.static.jounce`). Per hot spot
(``refinement.spots``) it records the peak von Mises stress on the surface within the spot's
radius and the traction residual |sigma n| / max |sigma_i| at the spot's highest-stressed
surface nodes (0 on an exact free surface), and writes ``meshes/convergence.json`` (docs/validation.md
and the report show it). The middle mesh is the shipped ``meshes/lower_arm.msh`` itself (the
generator is deterministic). About 15 minutes on 2 cores.

The same three meshes also carry the default run's own load at its fatigue-critical node (the
"peak state", :func:`peak_state`): the critical node of the default run's ``summary.json``
(``--build``, the run's build folder), the simulation (model, event) and the time at which that
node's von Mises stress (recovered from the modes, as the stress stage does) is largest, and the
forces on the arm at that time at its ball joint, damper mount and bump-stop pad (the
simulation's ``arm.<interface>.force``, arm axes). Each mesh solves them quasi-statically with
the arm on its two bushings as springs (``[bushings]`` of the vehicle file, as the strength
cases: :func:`stages.static.strength.bushing_springs`); the table gives the peak near each spot
and the value and traction residual at the surface node nearest the critical node's position.
The arm's inertia and weight are left out (the balance of the five interface forces, recorded,
says how much that is).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from meshes.generate import ARM_PARAMS, VEHICLE, arm_material, generate_arm
from models.config import schemas
from models.config.params import Params
from models.fe.stress_tensor import traction_residual
from models.fe.tet10 import vertex_normals
from models.runtime.paths import PROJECT_ROOT

HERE = PROJECT_ROOT / "meshes"
OUT = HERE / "convergence.json"
LEVELS = (("coarse", 2.0), ("shipped", 1.0), ("fine", 0.7))  # x refinement.size_ratio
TOP_NODES = 5  # surface nodes per hot spot at which the traction residual is reported
PEAK_LOADS = ("ball_joint", "damper_mount", "bumpstop_pad")  # the arm's loads besides its eyes


def flex_body(msh: Path, material) -> dict:
    """The arrays ``durability static`` needs (nodes, elements, K, RBE2 interfaces) of a mesh,
    through the mesh stage's import (as ``durability mesh``) and the reduce stage's assembly."""
    from models.fe.assembly import NodePattern, stiffness_matrix, straighten_inverted
    from models.fe.rbe2 import make_interface
    from models.vehicle.flexible_body import csr_to_arrays
    from stages.mesh_import import prepare, read_volume

    part = Params.load(HERE / "parts.toml").section("lower_arm")
    mesh, _ = prepare(read_volume(msh), msh, None, None)
    order = [n.strip() for n in part.text("interfaces").split(",")]
    nodes = np.asarray(mesh["nodes"], float)
    elements = np.asarray(mesh["elements"], np.int64)
    nodes, _, _ = straighten_inverted(nodes, elements, "tet10")
    K = stiffness_matrix(nodes, elements, "tet10", material, NodePattern(elements, len(nodes)))
    flex = {
        "nodes": nodes,
        "elements": elements,
        "element_type": np.array("tet10"),
        "surface_triangles": mesh["surface_triangles"],
        "surface_nodes": mesh["surface_nodes"],
        "interface_names": np.array(order),
        "material.E": np.array(material.E),
        "material.nu": np.array(material.nu),
        "material.rho": np.array(material.rho),
        "volume": mesh["volume"],
    }
    for name in order:
        i = make_interface(name, nodes, mesh["surface_triangles"], mesh[f"interface.{name}"])
        flex[f"interface.{name}"] = i.nodes
        flex[f"interface_weight.{name}"] = i.weights
        flex[f"interface_centre.{name}"] = i.centre
    flex.update(csr_to_arrays(K, "stiffness_matrix"))
    return flex


def hot_spot_table(
    flex: dict, von_mises: np.ndarray, stress: np.ndarray, spots: np.ndarray, radius: float
) -> list[dict]:
    """Per spot: peak von Mises (Pa) on the surface within ``radius``, its node, and the traction
    residual at that node and the largest over the spot's TOP_NODES highest nodes."""
    surf = np.asarray(flex["surface_nodes"])
    x = flex["nodes"][surf]
    normals = vertex_normals(flex["nodes"], flex["surface_triangles"])
    rows = []
    for c in spots:
        near = surf[np.linalg.norm(x - c, axis=1) <= radius]
        top = near[np.argsort(von_mises[near])[::-1][:TOP_NODES]]
        res = traction_residual(stress[top], normals[top])
        rows.append(
            {
                "spot_mm": np.round(c * 1e3, 1).tolist(),
                "node": int(top[0]),
                "peak_von_mises": float(von_mises[top[0]]),
                "traction_residual": float(res[0]),
                "traction_residual_top": float(res.max()),
            }
        )
    return rows


def peak_state(build: Path) -> dict:
    """The default run's load at its fatigue-critical node (module doc) from the run's build
    folder ``build``: the critical node of ``damage/summary.json`` (the governing model's, the
    one with the larger mission damage), and over every ``sim/<vehicle>-<model>-<event>.npz``
    of the run's models the sample at which that node's von Mises stress (Pa) from the flex
    artifact's stress modes is largest; returns the node, its position (mm), the model, event,
    time (s), that stress, and the forces (N, arm axes) on the arm at every interface then."""
    from models.fe.stress_tensor import von_mises

    summary = json.loads((build / "damage" / "summary.json").read_text())
    models = [m for m in ("qvm", "fvm") if m in summary]
    governing = max(models, key=lambda m: summary[m]["damage"])
    node = int(summary[governing]["critical_node"])
    with np.load(build / "flex" / "lower_arm.npz", allow_pickle=False) as flex:
        modes = flex["stress_modes"][node]  # (6, n_modes) Pa per unit modal coordinate
        position = flex["nodes"][node]
    best = None
    for model in models:
        for sim in sorted((build / "sim").glob(f"mpv-{model}-*.npz")):
            with np.load(sim, allow_pickle=False) as s:
                vm = von_mises(s["arm.modal_q"] @ modes.T)
                k = int(np.argmax(vm))
                if best is None or vm[k] > best["von_mises_sim"]:
                    names = [
                        n[4:-6] for n in s.files if n.startswith("arm.") and n.endswith(".force")
                    ]
                    best = {
                        "model": model,
                        "event": sim.stem.split("-", 2)[2],
                        "time_s": float(s["time"][k]),
                        "von_mises_sim": float(vm[k]),
                        "forces_N": {n: s[f"arm.{n}.force"][k].tolist() for n in sorted(names)},
                    }
    if best is None:
        raise RuntimeError(f"no simulation of {models} in {build / 'sim'}")
    return {"node": node, "node_mm": np.round(position * 1e3, 2).tolist()} | best


def critical_point(flex: dict, von_mises: np.ndarray, stress: np.ndarray, x: np.ndarray) -> dict:
    """The surface node nearest the point ``x`` (m): its distance (mm), von Mises (Pa) and
    traction residual (1)."""
    surf = np.asarray(flex["surface_nodes"])
    d = np.linalg.norm(flex["nodes"][surf] - x, axis=1)
    node = int(surf[np.argmin(d)])
    normal = vertex_normals(flex["nodes"], flex["surface_triangles"])[[node]]
    return {
        "node": node,
        "distance_mm": float(d.min() * 1e3),
        "von_mises": float(von_mises[node]),
        "traction_residual": float(traction_residual(stress[[node]], normal)[0]),
    }


def study(out: Path = OUT, build: Path = PROJECT_ROOT / "build") -> dict:
    from models.fe.assembly import Material
    from stages.static import interface_stiffness, solve_static
    from stages.static.jounce import jounce_case
    from stages.static.strength import bushing_springs

    arm = Params.load(ARM_PARAMS, schemas.LOWER_ARM_GEOMETRY)
    vehicle = Params.load(VEHICLE, schemas.VEHICLE)
    spots = np.atleast_2d(arm.quantity("refinement.spots", "m"))
    radius = arm.quantity("refinement.radius", "m")
    ratio = arm.number("refinement.size_ratio")
    h = arm.quantity("mesh.size", "m")
    # the arm's own material (its geometry file's, as meshes/parts.toml says): the jounce case's
    # stresses do not depend on E with both eyes clamped, but the ball joint's stiffness and the
    # peak state on the bushings' springs do
    elastic = Params.load(HERE.parent / "models" / "materials.toml").section(arm_material(arm))
    material = Material(
        E=elastic.quantity("E", "Pa"),
        nu=elastic.number("nu"),
        rho=elastic.quantity("rho", "kg/m^3"),
    )
    case = jounce_case(vehicle)
    fixed = ["front_bushing", "rear_bushing"]
    state = peak_state(build)
    peak_loads = {n: np.asarray(state["forces_N"][n]) for n in PEAK_LOADS}
    critical = np.asarray(state["node_mm"]) / 1e3
    meshes = []
    with tempfile.TemporaryDirectory() as tmp:
        # the other levels' meshes are generated in parallel processes (gmsh is single-threaded
        # here for determinism); the middle level is the shipped mesh itself
        jobs = {}
        for label, factor in LEVELS:
            if factor == 1.0:
                continue
            text = ARM_PARAMS.read_text().replace(
                f"size_ratio = {{ value = {ratio!r}", f"size_ratio = {{ value = {ratio * factor!r}"
            )
            if text == ARM_PARAMS.read_text():
                raise RuntimeError("refinement.size_ratio not found in the arm's file")
            toml = Path(tmp) / f"{label}.toml"
            toml.write_text(text)
            jobs[label] = (Path(tmp) / f"{label}.msh", toml)
        with ProcessPoolExecutor(max_workers=2) as pool:
            for fut in [pool.submit(generate_arm, m, None, arm_file=t) for m, t in jobs.values()]:
                fut.result()
        for label, factor in LEVELS:
            t0 = time.time()
            msh = jobs[label][0] if label in jobs else HERE / "lower_arm.msh"
            flex = flex_body(msh, material)
            res = solve_static(flex, fixed, [case.loads()])
            k = interface_stiffness(flex, fixed, "ball_joint", np.array([0.0, 0.0, 1.0]))
            springs = bushing_springs(vehicle, flex)
            peak = solve_static(flex, [], [peak_loads], springs=springs)
            vm, sig = peak.von_mises[0], peak.stress[0]
            meshes.append(
                {
                    "mesh": label,
                    "hot_spot_size_mm": h * ratio * factor * 1e3,
                    "nodes": int(len(flex["nodes"])),
                    "elements": int(len(flex["elements"])),
                    "max_von_mises": float(res.von_mises[0][flex["surface_nodes"]].max()),
                    "ball_joint_stiffness": k,
                    "hot_spots": hot_spot_table(
                        flex, res.von_mises[0], res.stress[0], spots, radius
                    ),
                    "peak_state": {
                        "max_von_mises": float(vm[flex["surface_nodes"]].max()),
                        "critical_point": critical_point(flex, vm, sig, critical),
                        "hot_spots": hot_spot_table(flex, vm, sig, spots, radius),
                    },
                    "seconds": round(time.time() - t0, 1),
                }
            )
            print(
                f"{label}: {meshes[-1]['nodes']} nodes, max von Mises "
                f"{meshes[-1]['max_von_mises'] / 1e6:.1f} MPa, k {k / 1e6:.3f} kN/mm",
                flush=True,
            )
    last, prev = meshes[-1], meshes[-2]
    change = [
        abs(a["peak_von_mises"] / b["peak_von_mises"] - 1.0)
        for a, b in zip(last["hot_spots"], prev["hot_spots"])
    ]
    peak_change = [
        abs(a["peak_von_mises"] / b["peak_von_mises"] - 1.0)
        for a, b in zip(last["peak_state"]["hot_spots"], prev["peak_state"]["hot_spots"])
    ]
    point = [m["peak_state"]["critical_point"]["von_mises"] for m in meshes]
    forces = np.array([state["forces_N"][n] for n in state["forces_N"]])
    state["force_balance"] = float(
        np.linalg.norm(forces.sum(axis=0)) / np.linalg.norm(forces, axis=1).max()
    )
    result = {
        "description": "peak von Mises stress at the arm's hot spots under the 3 g jounce case "
        "(stages/static/jounce.py), both bushing eyes clamped, and under the default run's own "
        "load at its fatigue-critical node (peak_state; the eyes on the bushings' springs), on "
        "three meshes that differ only in the hot spots' element size; written by "
        "python -m tools.mesh_convergence",
        "load_case": {
            "ball_joint_N": case.ball_joint.tolist(),
            "bumpstop_pad_N": case.bumpstop_pad.tolist(),
            "fixed": fixed,
        },
        "spot_radius_mm": radius * 1e3,
        "global_size_mm": h * 1e3,
        "meshes": meshes,
        "change_last_two": change,
        "max_change_last_two": max(change),
        "peak_state": state,
        "peak_state_change_last_two": peak_change,
        "peak_state_critical_point_change_last_two": abs(point[-1] / point[-2] - 1.0),
    }
    # the table the report shows (columns, rows, caption)
    result["columns"] = ["mesh", "hot-spot size (mm)", "nodes", "ball joint (kN/mm)"] + [
        f"spot {k + 1} peak (MPa) / residual (%)" for k in range(len(spots))
    ]
    result["rows"] = [
        [
            m["mesh"],
            round(m["hot_spot_size_mm"], 2),
            m["nodes"],
            round(m["ball_joint_stiffness"] / 1e6, 3),
        ]
        + [
            f"{s['peak_von_mises'] / 1e6:.0f} / {100 * s['traction_residual_top']:.1f}"
            for s in m["hot_spots"]
        ]
        for m in meshes
    ] + [
        [
            f"{m['mesh']}, peak state",
            round(m["hot_spot_size_mm"], 2),
            m["nodes"],
            f"critical node {m['peak_state']['critical_point']['von_mises'] / 1e6:.0f} MPa / "
            f"{100 * m['peak_state']['critical_point']['traction_residual']:.1f} %",
        ]
        + [
            f"{s['peak_von_mises'] / 1e6:.0f} / {100 * s['traction_residual_top']:.1f}"
            for s in m["peak_state"]["hot_spots"]
        ]
        for m in meshes
    ]
    result["caption"] = (
        "von Mises peak within {:.0f} mm of each hot spot under the 3 g jounce "
        "case, and the largest traction residual |sigma n| / max |sigma_i| at "
        "its {} highest nodes; change of the peaks between the last two meshes "
        "at most {:.1f} %. Spots (mm): ".format(radius * 1e3, TOP_NODES, 100 * max(change))
        + "; ".join(
            f"{k + 1} {np.round(c * 1e3).astype(int).tolist()}" for k, c in enumerate(spots)
        )
        + ". Peak-state rows: the default run's load at its fatigue-critical node {} ({} {} at "
        "{:.3f} s: {:.0f} MPa from the modes), the eyes on the bushings' springs; the ball-joint "
        "column there gives the critical node's von Mises and traction residual; change of the "
        "peaks between the last two meshes at most {:.1f} %, at the critical node {:.1f} %".format(
            state["node"],
            state["model"].upper(),
            state["event"],
            state["time_s"],
            state["von_mises_sim"] / 1e6,
            100 * max(peak_change),
            100 * result["peak_state_critical_point_change_last_two"],
        )
    )
    out.write_text(json.dumps(result, indent=1) + "\n")
    return result


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m tools.mesh_convergence", description=__doc__.splitlines()[0]
    )
    p.add_argument(
        "--out", type=Path, default=OUT, help="JSON to write (default meshes/convergence.json)"
    )
    p.add_argument(
        "--build",
        type=Path,
        default=PROJECT_ROOT / "build",
        help="the default run's build folder (its damage/summary.json, flex and sim artifacts "
        "give the peak state; default build)",
    )
    args = p.parse_args(argv)
    r = study(args.out, args.build)
    print(
        f"largest change of a hot spot's peak between the last two meshes: "
        f"{100 * r['max_change_last_two']:.1f} %"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

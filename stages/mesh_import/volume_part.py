"""A volume mesh -> the mesh artifact's arrays: validated, normalised, in SI units.

Checks (each refusal is an InputError naming the file and the field): units, no degenerate
element, positive orientation (inside-out elements are flipped, which is lossless), Tet10
mid-edge nodes in contract order and a positive Jacobian at every integration point of a curved
Tet10 (at a node only: a warning), one
connected body, a closed conforming surface, and every interface set non-empty.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

import stages.mesh_import.quality as quality
import stages.mesh_import.selectors as selectors
import stages.mesh_import.topology as topology
from models.config.params import Params
from models.runtime.errors import InputError
from stages.mesh_import.file_material import material_si
from stages.mesh_import.raw import VolumeMesh
from stages.mesh_import.units import length_scale

# relative size below which an element counts as flat: |V| < DEGENERATE * (longest edge)^3
DEGENERATE = 1e-8
NAME = re.compile(r"^[A-Za-z0-9_.-]+$")


def prepare(
    raw: VolumeMesh, path: str | Path, units: str | None = None, part: Params | None = None
) -> tuple[dict[str, np.ndarray], dict]:
    """The artifact arrays of a volume part, and a summary (counts, flips, scale) for the log."""
    path = Path(path)
    scale = length_scale(raw.points, units, path)
    elements = np.asarray(raw.elements, dtype=np.int64)
    n_file = len(raw.points)
    if elements.min() < 0 or elements.max() >= n_file:
        raise InputError(
            path,
            "elements",
            "node indices of existing nodes",
            f"index {int(elements.max())} with {n_file} nodes",
        )
    # drop nodes that no element uses (e.g. an RBE2's independent grid), renumber
    used = np.unique(elements)
    renumber = np.full(n_file, -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))
    nodes = np.asarray(raw.points, dtype=np.float64)[used] * scale
    elements = renumber[elements]
    kind = {4: "tet4", 10: "tet10"}[elements.shape[1]]

    tet10 = kind == "tet10"
    if tet10:  # the file's mid-node order first: a wrong order spoils every check after it
        ok = quality.midnode_order_ok(nodes, elements)
        if np.count_nonzero(~ok) > quality.MIDNODE_FAIL_FRACTION * len(elements):
            i = int(np.flatnonzero(~ok)[0])
            raise InputError(
                path,
                f"elements[{i}]",
                "Tet10 mid-edge nodes in the order 01, 12, "
                "20, 03, 13, 23 (each at its edge's midpoint)",
                f"{int((~ok).sum())} of {len(elements)} elements with mid-edge "
                "nodes on other edges",
            )
    # orientation from the element's own volume: a curved Tet10 can be valid while its corner
    # tetrahedron is inside out (a sliver on a fillet, after gmsh's optimiser)
    vol = (quality.tet10_volumes if tet10 else quality.corner_volumes)(nodes, elements)
    x = nodes[elements[:, :4]]
    longest = np.max(
        np.linalg.norm(x[:, quality.EDGES[:, 0]] - x[:, quality.EDGES[:, 1]], axis=2), axis=1
    )
    flat = np.abs(vol) <= DEGENERATE * longest**3
    if flat.any():
        i = int(np.flatnonzero(flat)[0])
        raise InputError(
            path,
            f"elements[{i}]",
            "tetrahedra with a volume (not flat)",
            f"{int(flat.sum())} degenerate element(s), volume {vol[i]:.3g} m^3",
        )
    flipped = vol < 0
    if flipped.any():  # node order inside out: swapping two corners (and mids) is lossless
        elements[flipped] = elements[flipped][:, quality.FLIP[elements.shape[1]]]
    warnings = list(raw.warnings)
    if tet10:
        # judged as FE codes judge an element: det J at its integration points (fatal there);
        # det J <= 0 only at a node is a warning (the reduce stage straightens such elements)
        det = quality.tet10_jacobians_at_integration_points(nodes, elements)
        bad = np.any(det <= 0, axis=1)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise InputError(
                path,
                f"elements[{i}]",
                "curved Tet10 elements with a positive "
                "Jacobian at every integration point (not inverted)",
                f"{int(bad.sum())} inverted element(s), det J down to {det[bad].min():.3g}",
            )
        at_nodes = np.any(quality.tet10_jacobians_at_nodes(nodes, elements) <= 0, axis=1)
        if at_nodes.any():
            warnings.append(
                f"{int(at_nodes.sum())} curved Tet10 elements with det J <= 0 at a "
                "node (valid at their integration points; reduce straightens them)"
            )
    volume = float(np.abs(vol).sum())

    n_bodies = topology.bodies(len(nodes), elements)
    if n_bodies != 1:
        raise InputError(path, "elements", "one connected body", f"{n_bodies} separate bodies")
    triangles, max_use, folded = topology.boundary_faces(elements)
    if max_use > 2:
        raise InputError(
            path,
            "elements",
            "a conforming mesh (each face shared by at most two elements)",
            f"a face shared by {max_use} elements",
        )
    if folded:
        raise InputError(
            path,
            "elements",
            "no inverted (tangled) elements: neighbours on opposite sides of their shared face",
            f"{folded} folded face(s)",
        )
    n_open = topology.open_edges(triangles)
    if n_open:
        raise InputError(
            path,
            "surface",
            "a closed (watertight) manifold surface",
            f"{n_open} surface edges not shared by exactly two triangles",
        )
    surface_nodes = np.unique(triangles)

    interfaces = _interfaces(raw, renumber, nodes, surface_nodes, path, part)
    arrays: dict[str, np.ndarray] = {
        "nodes": nodes,
        "elements": elements,
        "element_type": np.array(kind),
        "surface_triangles": triangles.astype(np.int64),
        "surface_nodes": surface_nodes,
        "volume": np.array(volume),
        "interface_names": np.array(list(interfaces), dtype=str),
    }
    arrays.update({f"interface.{k}": v for k, v in interfaces.items()})
    arrays.update(
        {
            f"interface_point.{k}": np.asarray(p, float) * scale
            for k, p in raw.interface_points.items()
            if k in interfaces
        }
    )
    if raw.material is not None:
        arrays.update(
            {
                f"material.{k}": np.array(v)
                for k, v in material_si(raw.material, scale, path).items()
            }
        )
    summary = {
        "nodes": len(nodes),
        "elements": len(elements),
        "element_type": kind,
        "flipped": int(flipped.sum()),
        "length_scale": scale,
        "dropped_nodes": n_file - len(used),
        "surface_triangles": len(triangles),
        "warnings": warnings,
    }
    return arrays, summary


def _interfaces(
    raw: VolumeMesh,
    renumber: np.ndarray,
    nodes: np.ndarray,
    surface_nodes: np.ndarray,
    path: Path,
    part: Params | None,
) -> dict[str, np.ndarray]:
    """Named node sets of the file, then the part's selectors; ordered as the part file says."""
    found: dict[str, tuple[np.ndarray, str]] = {}
    for name, idx in raw.node_sets.items():
        idx = renumber[idx]
        found[name] = (np.unique(idx[idx >= 0]), f"{path}: set {name}")
    for name, sel in selectors.selectors(part):
        found[name] = (selectors.select(sel, nodes, surface_nodes), f"{sel.file}: {sel.prefix}")
    order = list(found)
    if part is not None and part.has("interfaces"):
        order = [n.strip() for n in part.text("interfaces").split(",") if n.strip()]
        for name in order:
            if name not in found:
                raise InputError(
                    part.file,
                    f"{part.prefix}.interfaces",
                    f"names of node sets in the mesh or selectors ({', '.join(found) or 'none'})",
                    name,
                )
    out = {}
    for name in order:
        idx, where = found[name]
        if not NAME.match(name):
            raise InputError(path, f"interface {name!r}", "a name of letters, digits, _ . -")
        if len(idx) == 0:
            raise InputError(
                path, f"interface.{name}", f"at least one node in the set ({where})", "no nodes"
            )
        out[name] = idx.astype(np.int64)
    return out

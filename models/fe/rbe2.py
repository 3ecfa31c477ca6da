"""Rigid (RBE2) interfaces of an FE body: node sets moving as one rigid patch.

An interface b moves rigidly: u_b = T_b r_b with T_b = [I, skew(x_node - c_b)] per node,
c_b = sum_i w_i x_i its weighted centre, r_b = (translation, rotation-like) 6 coordinates:
Exudyn's RBE2 columns (Exudyn theory manual, "Component mode synthesis";
``FEMinterface.ComputeHurtyCraigBamptonModes(computationMode=RBE2)``). The Craig-Bampton
reduction (stages.reduce) and the full static FE solve (stages.static) both build on them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models.fe.rigid_motion import skew
from models.fe.tet10 import linear_subtriangles


@dataclass(frozen=True)
class Interface:
    """A rigid interface: its node indices, their weights (sum 1) and the weighted centre (m)."""

    name: str
    nodes: np.ndarray
    weights: np.ndarray
    centre: np.ndarray


def _triangle_area_weights(nodes: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area shares per node: each (linear) triangle gives a third of its area to each vertex."""
    x = nodes[triangles]
    area = 0.5 * np.linalg.norm(np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), axis=1)
    return np.bincount(triangles.ravel(), weights=np.repeat(area / 3.0, 3), minlength=len(nodes))


def interface_weights(
    nodes: np.ndarray, surface_triangles: np.ndarray, node_set: np.ndarray
) -> np.ndarray:
    """Weights (sum 1) of an interface's nodes, proportional to their share of its surface area.

    The surface triangles whose nodes all lie in the set form the interface's surface. A 6-node
    triangle is split into its four linear sub-triangles, so corner AND mid-edge nodes get area:
    Exudyn's ``GetNodeWeightsFromSurfaceAreas`` uses the corner triangle only and leaves Tet10
    mid-edge nodes with weight 0, which moves the weighted centre (docs/meshing-notes.md). A set that
    covers no whole triangle (a line or a point cloud) gets equal weights.
    """
    node_set = np.asarray(node_set)
    inside = np.zeros(len(nodes), bool)
    inside[node_set] = True
    tris = surface_triangles[inside[surface_triangles].all(axis=1)]
    if len(tris) == 0:
        return np.full(len(node_set), 1.0 / len(node_set))
    share = _triangle_area_weights(nodes, linear_subtriangles(tris))[node_set]
    return share / share.sum()


def make_interface(
    name: str, nodes: np.ndarray, surface_triangles: np.ndarray, node_set: np.ndarray
) -> Interface:
    w = interface_weights(nodes, surface_triangles, node_set)
    return Interface(name, np.asarray(node_set, dtype=np.int64), w, w @ nodes[node_set])


def rigid_mapping(nodes: np.ndarray, iface: Interface) -> np.ndarray:
    """T (3k, 6): node displacements of a rigid interface motion, Exudyn's RBE2 columns."""
    k = len(iface.nodes)
    T = np.zeros((k, 3, 6))
    T[:, :, :3] = np.eye(3)
    T[:, :, 3:] = skew(nodes[iface.nodes] - iface.centre)
    return T.reshape(3 * k, 6)

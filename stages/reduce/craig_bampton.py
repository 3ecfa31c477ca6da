"""Hurty/Craig-Bampton reduction with rigid (RBE2) interfaces, as Exudyn defines it.

The basis is Exudyn's ``FEMinterface.ComputeHurtyCraigBamptonModes(computationMode=RBE2,
excludeRigidBodyMotion=True)`` (Exudyn theory manual, "Component mode synthesis"):
* each interface b moves rigidly: u_b = T_b r_b with T_b = [I, skew(x_node - c_b)] per node,
  c_b = sum_i w_i x_i its weighted centre, r_b = (translation, rotation-like) 6 coordinates;
* static constraint modes: unit r_b, the interior follows u_i = -K_ii^-1 K_ib T r;
* fixed-interface normal modes: K_ii phi = omega^2 M_ii phi, every interface node held;
* the first interface's six columns are dropped: it is the floating frame of the FFRF body.
Columns: 6 per interface after the first, then the n fixed-interface modes (mass-normalised,
ascending frequency).

:func:`hcb_modes` computes the same basis with ONE factorisation of K_ii (PARDISO Cholesky where
installed, else SuperLU) reused for the shift-invert eigen solution and the static modes, and
with a fixed ARPACK start vector and a sign convention (largest entry of each normal mode
positive) so that reruns give identical artifacts. :func:`hcb_modes_exudyn` calls Exudyn itself;
tests and the benchmark compare the two.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from models.rigid_motion import skew
from models.tet10 import linear_subtriangles
from stages.reduce.factor import SPDFactor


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


def _dofs(node_ids: np.ndarray) -> np.ndarray:
    return (3 * np.asarray(node_ids)[:, None] + np.arange(3)).ravel()


def _check_disjoint(interfaces: list[Interface]) -> None:
    allnodes = np.concatenate([i.nodes for i in interfaces])
    if len(np.unique(allnodes)) != len(allnodes):
        raise ValueError("interface node sets overlap; Craig-Bampton needs disjoint sets")


def normalise_signs(vectors: np.ndarray) -> np.ndarray:
    """Flip each column (a full-length mode) to a positive projection on a fixed pseudo-random
    vector.

    (A "largest entry positive" rule is ambiguous on symmetric bodies, whose largest entries
    come in +/- pairs; a generic fixed vector is orthogonal to a mode only by accident.)
    """
    probe = np.random.default_rng(12345).standard_normal(vectors.shape[0])
    sign = np.sign(probe @ vectors)
    return vectors * np.where(sign == 0, 1.0, sign)


@dataclass
class HCBResult:
    basis: np.ndarray  # (3n, 6 (n_interfaces - 1) + n_modes)
    eigenvalues: np.ndarray  # (n_modes,) omega^2 (rad^2/s^2), ascending
    n_static: int
    solver: str

    @property
    def frequencies_hz(self) -> np.ndarray:
        return np.sqrt(np.abs(self.eigenvalues)) / (2.0 * np.pi)


def hcb_modes(
    K: sp.csr_matrix,
    M: sp.csr_matrix,
    nodes: np.ndarray,
    interfaces: list[Interface],
    n_modes: int,
    solver: str = "auto",
) -> HCBResult:
    """Exudyn's RBE2 Craig-Bampton basis with one factorisation of K_ii (see module doc)."""
    _check_disjoint(interfaces)
    n = K.shape[0]
    dof_b = np.concatenate([_dofs(i.nodes) for i in interfaces])
    interior = np.ones(n, bool)
    interior[dof_b] = False
    dof_i = np.flatnonzero(interior)
    K_i = K[dof_i]
    Kii = K_i[:, dof_i].tocsr()
    Kib = K_i[:, dof_b].tocsr()
    Mii = M[dof_i][:, dof_i].tocsr()

    T_all = sp.block_diag([rigid_mapping(nodes, i) for i in interfaces], format="csr")[:, 6:]
    n_static = T_all.shape[1]

    factor = SPDFactor(Kii, solver)
    rhs = -np.asarray((Kib @ T_all).todense())
    # one interface (a clamped cantilever): no static modes, and PARDISO refuses a solve with
    # zero right-hand sides (error -1), so none is made
    static_interior = factor.solve(rhs) if n_static else np.zeros((len(dof_i), 0))

    # ARPACK shift-invert at sigma = 0 through the same factor (Exudyn: eigsh(Kii, M=Mii,
    # sigma=0), which factorises Kii itself); seeded start vector: reproducible
    v0 = np.random.default_rng(0).standard_normal(len(dof_i))
    vals, vecs = sla.eigsh(
        Kii, k=n_modes, M=Mii, sigma=0.0, which="LM", mode="normal", OPinv=factor.operator(), v0=v0
    )
    factor.release()
    order = np.argsort(vals)
    vals, vecs = vals[order], vecs[:, order]

    basis = np.zeros((n, n_static + n_modes))
    basis[dof_b, :n_static] = T_all.toarray()
    basis[dof_i, :n_static] = static_interior
    basis[dof_i, n_static:] = vecs
    basis[:, n_static:] = normalise_signs(basis[:, n_static:])
    return HCBResult(basis, np.abs(vals), n_static, factor.solver)


def hcb_modes_exudyn(fem, interfaces: list[Interface], n_modes: int) -> HCBResult:
    """The same basis from Exudyn's own ``ComputeHurtyCraigBamptonModes`` (reference path).

    ``fem`` is an ``exudyn.FEM.FEMinterface`` with nodes, mass and stiffness set. Exudyn's
    eigenvalue order and eigenvector signs are left as ARPACK returns them, except that the
    normal modes are sorted ascending and sign-normalised like :func:`hcb_modes`.
    """
    from exudyn.FEM import HCBstaticModeSelection

    _check_disjoint(interfaces)
    fem.ComputeHurtyCraigBamptonModes(
        boundaryNodesList=[i.nodes for i in interfaces],
        nEigenModes=n_modes,
        useSparseSolver=True,
        computationMode=HCBstaticModeSelection.RBE2,
        boundaryNodesWeights=[i.weights for i in interfaces],
        excludeRigidBodyMotion=True,
        timerTreshold=10**12,
    )
    basis = np.array(fem.modeBasis["matrix"])
    vals = np.asarray(fem.eigenValues, float)
    n_static = basis.shape[1] - n_modes
    order = np.argsort(vals)
    basis[:, n_static:] = normalise_signs(basis[:, n_static:][:, order])
    return HCBResult(basis, vals[order], n_static, "exudyn")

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

from models.fe.rbe2 import Interface, rigid_mapping
from models.fe.spd_factor import SPDFactor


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

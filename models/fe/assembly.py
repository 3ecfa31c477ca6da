"""Linear-elastic stiffness and consistent mass of Tet4 / Tet10 meshes, vectorised over elements.

Matrices are scipy CSR, 3n x 3n, node-interleaved (x0, y0, z0, x1, ...), the layout Exudyn's
FEMinterface wants. Elements are processed in chunks (einsum over all elements of a chunk, no
Python loop per element) so that memory stays bounded on large meshes.

Isotropic material: sigma = lambda tr(eps) I + 2 mu eps, with the Lame constants
lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)).
The element stiffness in index form (Hughes, The Finite Element Method, eq. 2.7.33 ff.):
  K[a i, b j] = int( lambda dN_a/dx_i dN_b/dx_j + mu dN_a/dx_j dN_b/dx_i
                     + mu delta_ij grad N_a . grad N_b ) dV,
and the consistent mass M[a i, b j] = delta_ij int(rho N_a N_b) dV.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp

import models.fe.tet10 as el
from models.runtime.errors import InputError
from models.runtime.progress import bar

_CHUNK_ENTRIES = 8_000_000  # element-matrix entries per chunk (a few 100 MB of work arrays)


@dataclass(frozen=True)
class Material:
    """Linear-elastic isotropic material: E (Pa), nu (1), rho (kg/m^3)."""

    E: float
    nu: float
    rho: float

    @property
    def lame(self) -> tuple[float, float]:
        lam = self.E * self.nu / ((1.0 + self.nu) * (1.0 - 2.0 * self.nu))
        mu = self.E / (2.0 * (1.0 + self.nu))
        return lam, mu


def _shape(element_type: str) -> Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]:
    if element_type == "tet10":
        return el.shape_tet10
    if element_type == "tet4":
        return el.shape_tet4
    raise InputError(None, "element_type", "tet4 or tet10", element_type)


def physical_gradients(
    nodes: np.ndarray, elements: np.ndarray, element_type: str, points: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shape values N (q, k), global gradients G (ne, q, k, 3) and det J (ne, q) at points."""
    N, dN = _shape(element_type)(points)
    X = nodes[elements]  # (ne, k, 3)
    J = np.matmul(X.transpose(0, 2, 1)[:, None], dN[None])  # J[e, q, i, j] = dx_i / dxi_j
    # inverse by cofactors (adj(J)^T / det), several times faster than batched LAPACK on 3x3
    cof = np.cross(J[..., [1, 2, 0], :], J[..., [2, 0, 1], :])  # rows: J_1 x J_2, J_2 x J_0, ..
    det = np.einsum("...j,...j->...", J[..., 0, :], cof[..., 0, :])
    if np.any(det <= 0.0):
        bad = np.flatnonzero((det <= 0.0).any(axis=1))
        raise InputError(
            None,
            "elements",
            "valid elements (det J > 0 at every integration point and node)",
            f"{len(bad)} inverted elements, the first "
            f"(chunk index {bad[0]}) with det J = {det[bad[0]].min():.3g}",
        )
    inv = cof.swapaxes(-1, -2) / det[..., None, None]  # J^-1
    G = np.matmul(dN[None], inv)  # dN_a/dx_k = dN_a/dxi_j J^-1_jk
    return N, G, det


def jacobian_determinants(
    nodes: np.ndarray, elements: np.ndarray, element_type: str, points: np.ndarray
) -> np.ndarray:
    """det J (ne, q) of each element at reference points (q, 3)."""
    _shape(element_type)  # an unknown element type is bad input here
    return el.jacobian_determinants(nodes, elements, points, element_type)


def straighten_inverted(
    nodes: np.ndarray, elements: np.ndarray, element_type: str
) -> tuple[np.ndarray, int, float]:
    """Curved Tet10 inverted at an integration point or a node made valid by moving their
    mid-edge nodes onto the chords (:func:`models.fe.tet10.straighten_folded`, at most 5 rounds).
    Returns (nodes, number of elements straightened, largest node move in m); a Tet4 mesh is
    returned as it is. Corner-inverted elements stay inverted and the assembly refuses them.
    """
    if element_type != "tet10":
        return nodes, 0, 0.0
    fixed, done = el.straighten_folded(nodes, elements, max_rounds=5)
    moved = float(np.linalg.norm(fixed - nodes, axis=1).max()) if done.any() else 0.0
    return fixed, int(done.sum()), moved


def _chunks(n_elements: int, per_element: int) -> list[slice]:
    size = max(1, _CHUNK_ENTRIES // per_element)
    return [slice(s, min(s + size, n_elements)) for s in range(0, n_elements, size)]


class NodePattern:
    """The node-pair sparsity of a mesh, and where each element's (a, b) pair lands in it.

    Both matrices share it: K is assembled as 3x3 blocks per node pair (block sparse), M as a
    scalar per node pair times I3. One sort of the ne k^2 pair keys replaces a COO -> CSR
    conversion (sort and sum of duplicates) per matrix and per chunk.
    """

    def __init__(self, elements: np.ndarray, n_nodes: int):
        k = elements.shape[1]
        rows = np.repeat(elements, k, axis=1).ravel()
        cols = np.tile(elements, (1, k)).ravel()
        keys, self.slot = np.unique(rows * np.int64(n_nodes) + cols, return_inverse=True)
        self.slot = self.slot.reshape(len(elements), k * k)
        idx = np.int32 if 3 * n_nodes < 2**31 - 1 else np.int64
        self.indices = (keys % n_nodes).astype(idx)
        self.indptr = np.searchsorted(keys // n_nodes, np.arange(n_nodes + 1)).astype(idx)
        self.n_nodes = n_nodes
        self.n_pairs = len(keys)

    def sum_into(self, values: np.ndarray, s: slice, out: np.ndarray) -> None:
        """Add element pair values (ne_chunk, k k, c) of the elements in ``s`` to out (pairs, c)."""
        slot = self.slot[s].ravel()
        flat = values.reshape(len(slot), -1)
        for c in range(flat.shape[1]):
            out[:, c] += np.bincount(slot, weights=flat[:, c], minlength=self.n_pairs)

    def block_matrix(self, blocks: np.ndarray) -> sp.csr_matrix:
        """CSR (3n x 3n, node-interleaved) from one 3x3 block per node pair (pairs, 9)."""
        n = self.n_nodes
        bsr = sp.bsr_matrix(
            (blocks.reshape(-1, 3, 3), self.indices, self.indptr), shape=(3 * n, 3 * n)
        )
        return bsr.tocsr()

    def scalar_matrix(self, values: np.ndarray) -> sp.csr_matrix:
        """CSR (3n x 3n) of a scalar per node pair times I3 (node-interleaved)."""
        n = self.n_nodes
        scalar = sp.csr_matrix((values.ravel(), self.indices, self.indptr), shape=(n, n))
        return sp.kron(scalar, sp.identity(3, format="csr"), format="csr")


def _pattern(elements: np.ndarray, n_nodes: int, pattern: NodePattern | None) -> NodePattern:
    return pattern if pattern is not None else NodePattern(elements, n_nodes)


def stiffness_matrix(
    nodes: np.ndarray,
    elements: np.ndarray,
    element_type: str,
    material: Material,
    pattern: NodePattern | None = None,
) -> sp.csr_matrix:
    """Global stiffness K (N/m), CSR 3n x 3n, node-interleaved.

    With g_q the node-interleaved gradient row (dN_a/dx_i) at quadrature point q and
    T = sum_q w_q det J_q g_q g_q^T: K_e[a i, b j] = lambda T[a i, b j] + mu T[a j, b i]
    + mu delta_ij sum_q w_q det J_q grad N_a . grad N_b.
    """
    lam, mu = material.lame
    points, weights = (
        el.rule_degree2()
        if element_type == "tet10"
        else (np.array([[0.25, 0.25, 0.25]]), np.array([1.0 / 6.0]))
    )
    k = elements.shape[1]
    pattern = _pattern(elements, len(nodes), pattern)
    blocks = np.zeros((pattern.n_pairs, 9))
    for s in bar(_chunks(len(elements), (3 * k) ** 2), desc="stiffness", unit="chunk"):
        _, G, det = physical_gradients(nodes, elements[s], element_type, points)
        ne = len(G)
        g = G.reshape(ne, len(points), 3 * k)  # (ne, q, (a, i))
        wg = g * (weights[None, :] * det)[:, :, None]
        T = np.matmul(wg.transpose(0, 2, 1), g).reshape(ne, k, 3, k, 3)
        T = T.transpose(0, 1, 3, 2, 4)  # (ne, a, b, i, j)
        S = np.einsum("eabii->eab", T)  # grad N_a . grad N_b
        Kb = lam * T + mu * T.swapaxes(3, 4)
        Kb[..., [0, 1, 2], [0, 1, 2]] += mu * S[..., None]
        pattern.sum_into(Kb.reshape(ne, k * k, 9), s, blocks)
    return pattern.block_matrix(blocks)


def mass_matrix(
    nodes: np.ndarray,
    elements: np.ndarray,
    element_type: str,
    material: Material,
    pattern: NodePattern | None = None,
) -> sp.csr_matrix:
    """Global consistent mass M (kg), CSR 3n x 3n, node-interleaved (zero off-direction
    entries are not stored)."""
    points, weights = el.rule_degree5() if element_type == "tet10" else el.rule_degree2()
    k = elements.shape[1]
    pattern = _pattern(elements, len(nodes), pattern)
    scalar = np.zeros((pattern.n_pairs, 1))
    for s in bar(_chunks(len(elements), (3 * k) ** 2), desc="mass", unit="chunk"):
        N, _, det = physical_gradients(nodes, elements[s], element_type, points)
        Me = material.rho * np.matmul(
            (N[None] * (det * weights[None, :])[:, :, None]).transpose(0, 2, 1), N[None]
        )  # (ne, a, b)
        pattern.sum_into(Me.reshape(len(Me), k * k, 1), s, scalar)
    return pattern.scalar_matrix(scalar)


def element_volumes(nodes: np.ndarray, elements: np.ndarray, element_type: str) -> np.ndarray:
    """Volume of each element (m^3), integrated with the element's own geometry."""
    points, weights = el.rule_degree2()
    _, _, det = physical_gradients(nodes, elements, element_type, points)
    return det @ weights

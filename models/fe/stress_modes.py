"""Stress modes: the nodal stress of each mode shape, so that sigma(node) = sum_j S[node, :, j] q_j.

Recovery: the stress of each element is evaluated at the element's own nodes from its own
displacement field, then averaged over the elements that share the node (unweighted, as Exudyn's
``ComputePostProcessingModes`` does for Tet4).
* Tet4: the strain is constant per element, so this is exactly Exudyn's Tet4 recovery.
* Tet10: the displacement is quadratic, the strain linear, so evaluating it at the element's
  corner and mid-edge nodes keeps the linear variation up to the surface, where fatigue starts;
  a value at a Gauss point extrapolated or averaged would lose it (Zienkiewicz-Taylor vol. 1,
  ch. 14). Element-wise discontinuities are averaged out at shared nodes.

Order of the six components (Exudyn's): xx, yy, zz, yz, xz, xy. Units: Pa per unit modal
coordinate (the modes' own scaling).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

import models.fe.tet10 as el
from models.fe.assembly import Material, physical_gradients
from models.runtime.progress import bar

_CHUNK_VALUES = 20_000_000  # floats of gradient data per element chunk (about 160 MB)


def _evaluation_points(element_type: str) -> np.ndarray:
    if element_type == "tet10":
        return el.tet10_node_points()
    return np.array([[0.25, 0.25, 0.25]])  # Tet4: one constant value for its four nodes


def hooke_gradient_map(material: Material) -> np.ndarray:
    """C (6, 3, 3): sigma_c = sum_{k,i} C[c, k, i] du_i/dx_k (Hooke, isotropic; Voigt order
    xx, yy, zz, yz, xz, xy): sigma = lambda tr(eps) I + 2 mu eps, eps = sym(grad u)."""
    lam, mu = material.lame
    C = np.zeros((6, 3, 3))
    for c in range(3):
        C[c, [0, 1, 2], [0, 1, 2]] = lam
        C[c, c, c] += 2.0 * mu
    for c, (a, b) in zip((3, 4, 5), ((1, 2), (0, 2), (0, 1))):
        C[c, a, b] = C[c, b, a] = mu
    return C


def stress_modes(
    nodes: np.ndarray,
    elements: np.ndarray,
    element_type: str,
    material: Material,
    basis: np.ndarray,
) -> np.ndarray:
    """Nodal stress modes (n_nodes, 6, n_modes) of the mode basis (3 n_nodes, n_modes)."""
    n_nodes, k = len(nodes), elements.shape[1]
    m = basis.shape[1]
    U_all = (
        basis.reshape(n_nodes, 3 * m)
        if basis.flags.c_contiguous
        else np.ascontiguousarray(basis).reshape(n_nodes, 3 * m)
    )
    points = _evaluation_points(element_type)
    q = len(points)
    C = hooke_gradient_map(material)
    out = np.zeros((n_nodes, 6 * m))
    count = np.bincount(elements.ravel(), minlength=n_nodes).astype(float)
    size = max(1, _CHUNK_VALUES // (q * 6 * k * 3 + k * 3 * m + 2 * q * 6 * m))
    for s0 in bar(range(0, len(elements), size), desc="stress modes", unit="chunk"):
        e = elements[s0 : s0 + size]
        ne = len(e)
        _, G, _ = physical_gradients(nodes, e, element_type, points)  # (ne, q, k, 3)
        # B[e, (q, c), (a, i)] = sum_k C[c, k, i] dN_a/dx_k: stress at point q from u_(a, i)
        B = np.tensordot(G, C, axes=([3], [1])).transpose(0, 1, 3, 2, 4).reshape(ne, q * 6, k * 3)
        U = U_all[e].reshape(ne, k * 3, m)  # rows (a, i)
        S = np.matmul(B, U).reshape(ne * q, 6 * m)  # rows (e, q)
        # each evaluation point's value goes to its node (Tet4: the one value to all four)
        rows = e.ravel()
        cols = np.arange(ne * k) if q == k else np.repeat(np.arange(ne), k)
        scatter = sp.csr_matrix((np.ones(ne * k), (rows, cols)), shape=(n_nodes, ne * q))
        out += scatter @ S
    out /= np.maximum(count, 1.0)[:, None]
    return out.reshape(n_nodes, 6, m)  # column c m + j: component c of mode j

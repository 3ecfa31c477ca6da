"""Rigid-body motion of a set of nodes: skew (cross-product) matrices and the mass properties of
an FE body from its consistent mass matrix. One copy for the reduce stage (RBE2 interfaces, the
flex artifact's mass), the FFRF body (its inertia invariants) and the corner's rigid arm.
"""

from __future__ import annotations

import numpy as np


def skew(p: np.ndarray) -> np.ndarray:
    """(..., 3) vectors -> (..., 3, 3) skew matrices with skew(p) v = p x v (Exudyn's ``Skew``)."""
    p = np.asarray(p, float)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    o = np.zeros_like(x)
    return np.stack(
        [np.stack([o, -z, y], -1), np.stack([z, o, -x], -1), np.stack([-y, x, o], -1)], axis=-2
    )


def skew_columns(v: np.ndarray) -> np.ndarray:
    """Exudyn's ``ComputeSkewMatrix`` vectorised: (3n,) -> (3n, 3); (3n, m) -> (3n, 3m), the
    3x3 block of node i and column j being skew(v[3i:3i+3, j])."""
    vec = v.ndim == 1
    w = v.reshape(-1, 3, 1) if vec else v.reshape(-1, 3, v.shape[1])  # (n, 3, m)
    S = skew(w.transpose(0, 2, 1))  # (n, m, 3 rows, 3 cols)
    return S.transpose(0, 2, 1, 3).reshape(3 * len(w), 3 * w.shape[2])


def rigid_body_modes(nodes: np.ndarray) -> np.ndarray:
    """(3n, 6): node displacements (x0, y0, z0, x1, ...) of the six rigid motions about the
    origin, v = t + w x x (translations x, y, z, then rotations about x, y, z)."""
    n = len(nodes)
    phi = np.zeros((3 * n, 6))
    for i in range(3):
        phi[i::3, i] = 1.0
    x, y, z = nodes[:, 0], nodes[:, 1], nodes[:, 2]
    # w = e_x: v = (0, -z, y); w = e_y: v = (z, 0, -x); w = e_z: v = (-y, x, 0)
    phi[1::3, 3], phi[2::3, 3] = -z, y
    phi[0::3, 4], phi[2::3, 4] = z, -x
    phi[0::3, 5], phi[1::3, 5] = -y, x
    return phi


def rigid_properties(mass_matrix, nodes: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass (kg), centre of mass (3,) m and inertia about it (3, 3) kg m^2 of an FE body from its
    consistent mass matrix (3n x 3n, node-interleaved): M projected on the rigid motions."""
    phi = rigid_body_modes(np.asarray(nodes, float))
    Mr = phi.T @ (mass_matrix @ phi)
    m = Mr[0, 0]
    # Mr[0:3, 3:6] = m [c]x^T: the coupling of translation and rotation gives the centre of mass
    S = Mr[3:6, 0:3] / m  # = [c]x
    c = np.array([S[2, 1], S[0, 2], S[1, 0]])
    J0 = Mr[3:6, 3:6]
    Jc = J0 - m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    return float(m), c, 0.5 * (Jc + Jc.T)

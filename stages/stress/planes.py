"""Planes through surface nodes for the critical-plane equivalent stress.

At a free surface the stress state is plane (the traction on the surface is zero), so cracks
start on planes that contain the surface normal. The planes of a node are those through its
outward normal, their own normals at angles theta_p = p pi / n_planes (p = 0..n_planes-1) in
the tangent plane; the normal stress on each is n.sigma.n.
"""

from __future__ import annotations

import numpy as np


def vertex_normals(nodes: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted unit normals (n_nodes, 3) of the surface triangles at every node they use
    (corner nodes first, so 6-node triangles give their mid nodes the face normal too); zero
    for nodes on no triangle."""
    tri = np.asarray(triangles)
    x = nodes[tri[:, :3]]
    face = np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0])  # twice the area, outward
    acc = np.zeros_like(nodes, dtype=float)
    for col in range(tri.shape[1]):
        np.add.at(acc, tri[:, col], face)
    norm = np.linalg.norm(acc, axis=1, keepdims=True)
    return np.divide(acc, norm, out=np.zeros_like(acc), where=norm > 0)


def tangent_basis(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents (n, 3) orthogonal to each normal (any basis where the normal is 0)."""
    n = np.asarray(normals, dtype=float)
    # a helper axis far from the normal: the coordinate axis of its smallest component
    helper = np.zeros_like(n)
    helper[np.arange(n.shape[0]), np.argmin(np.abs(n), axis=1)] = 1.0
    t1 = np.cross(n, helper)
    t1_norm = np.linalg.norm(t1, axis=1, keepdims=True)
    t1 = np.where(t1_norm > 0, t1 / np.where(t1_norm > 0, t1_norm, 1.0), [1.0, 0.0, 0.0])
    t2 = np.cross(n, t1)
    t2_norm = np.linalg.norm(t2, axis=1, keepdims=True)
    t2 = np.where(t2_norm > 0, t2 / np.where(t2_norm > 0, t2_norm, 1.0), [0.0, 1.0, 0.0])
    return t1, t2


def plane_normals(normals: np.ndarray, n_planes: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals (n_nodes, n_planes, 3) of the planes through each surface normal, and the
    angles theta_p (rad) from the first tangent."""
    theta = np.arange(n_planes) * np.pi / n_planes
    t1, t2 = tangent_basis(normals)
    dirs = (
        np.cos(theta)[None, :, None] * t1[:, None, :]
        + np.sin(theta)[None, :, None] * t2[:, None, :]
    )
    return dirs, theta

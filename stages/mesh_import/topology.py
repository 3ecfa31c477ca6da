"""Mesh topology, vectorised: boundary faces (used once), closed-surface check, connected bodies."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

# Faces of a positively oriented tetrahedron with outward normals (corner slots), and for Tet10
# the mid-edge slots of each face's edges in the same winding (01, 12, 20 of the triangle).
FACES = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
FACE_MIDS = np.array([[6, 5, 4], [4, 8, 7], [5, 9, 8], [7, 9, 6]])


def boundary_faces(elements: np.ndarray) -> tuple[np.ndarray, int, int]:
    """Outward surface triangles ((nt, 3), or (nt, 6) for Tet10) and two conformity counts.

    A face used once is on the surface. Returns (triangles, max_use, folded): ``max_use`` > 2
    flags a non-conforming mesh (three elements on one face); ``folded`` counts inner faces
    whose two elements wind them the same way, i.e. lie on the same side of it: a tangled
    (inverted) element that flipping its node order cannot mend.
    """
    ne = len(elements)
    corners = elements[:, FACES].reshape(-1, 3)  # (4 ne, 3)
    key = np.sort(corners, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    once = counts[inverse] == 1
    # winding parity of each face: inversions of its corner triple (an odd count = reversed)
    a, b, c = corners.T
    parity = ((a > b).astype(np.int64) + (a > c) + (b > c)) % 2
    twice = np.flatnonzero(counts[inverse] == 2)
    parity_sum = np.bincount(inverse[twice], weights=parity[twice], minlength=len(counts))
    folded = int(np.count_nonzero((counts == 2) & (parity_sum != 1)))
    if elements.shape[1] == 10:
        tri = np.concatenate([corners, elements[:, FACE_MIDS].reshape(-1, 3)], axis=1)
    else:
        tri = corners
    return tri[once], (int(counts.max()) if ne else 0), folded


def open_edges(triangles: np.ndarray) -> int:
    """Number of surface edges not shared by exactly two surface triangles (0: closed manifold)."""
    t = triangles[:, :3]
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return int(np.count_nonzero(counts != 2))


def bodies(n_nodes: int, elements: np.ndarray) -> int:
    """Number of connected pieces of the mesh (elements sharing a corner are connected)."""
    c = elements[:, :4]
    rows = np.repeat(c[:, 0], 3)
    cols = c[:, 1:].ravel()
    graph = coo_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(n_nodes, n_nodes))
    used = np.zeros(n_nodes, dtype=bool)
    used[c.ravel()] = True
    n, labels = connected_components(graph, directed=False)
    return len(np.unique(labels[used]))

"""Deterministic structured tetrahedral meshes in numpy for unit tests (no gmsh, milliseconds).

A box ``[0, lx] x [0, ly] x [0, lz]`` is split into ``nx x ny x nz`` hexahedra and each
hexahedron into six tetrahedra around its main diagonal (Kuhn's subdivision, conforming across
neighbours). Tet10 adds one node per unique edge at its midpoint. Element node order follows the
contract (corners 0-3, then mid-edge 01, 12, 20, 03, 13, 23 = VTK = Exudyn), every element is
positively oriented, and the outward surface triangles are listed like the mesh artifact.

``rigid_interface_basis`` maps the unknowns of an unreduced FE solve with rigid interfaces to
nodal displacements: the full-FE references that reduced models are checked against.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from models.fe.tet10 import EDGES  # mid-edge nodes 01, 12, 20, 03, 13, 23

# Kuhn's six tetrahedra of the unit cube; cube corner k is at (k & 1, k >> 1 & 1, k >> 2 & 1).
_KUHN = np.array(
    [[0, 1, 3, 7], [0, 3, 2, 7], [0, 2, 6, 7], [0, 6, 4, 7], [0, 4, 5, 7], [0, 5, 1, 7]]
)
# Faces of a tetrahedron, outward for a positive element (corners, then Tet10 mid-node slots).
_TET_FACES = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
_TET10_FACE_MIDS = np.array([[6, 5, 4], [4, 8, 7], [5, 9, 8], [7, 9, 6]])


def box_tet4(
    lx: float, ly: float, lz: float, nx: int, ny: int, nz: int
) -> tuple[np.ndarray, np.ndarray]:
    """Nodes (n, 3) and positively oriented Tet4 elements (6 nx ny nz, 4) of a box."""
    gx, gy, gz = (np.linspace(0.0, ln, k + 1) for ln, k in ((lx, nx), (ly, ny), (lz, nz)))
    X, Y, Z = np.meshgrid(gx, gy, gz, indexing="ij")
    nodes = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])

    def nid(i, j, k):
        return (i * (ny + 1) + j) * (nz + 1) + k

    i, j, k = (
        a.ravel() for a in np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    )
    corners = np.stack(
        [nid(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1)) for c in range(8)], axis=1
    )
    elements = corners[:, _KUHN].reshape(-1, 4)
    return nodes, _orient(nodes, elements)


def _orient(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    x = nodes[elements]
    vol = np.einsum("ei,ei->e", np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), x[:, 3] - x[:, 0])
    out = elements.copy()
    out[vol < 0, 1], out[vol < 0, 2] = elements[vol < 0, 2], elements[vol < 0, 1]
    return out


def tet4_to_tet10(nodes: np.ndarray, elements: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Add the mid-edge nodes (shared between elements) to a Tet4 mesh."""
    edges = np.sort(elements[:, EDGES], axis=2).reshape(-1, 2)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    mids = 0.5 * (nodes[unique[:, 0]] + nodes[unique[:, 1]])
    mid_ids = len(nodes) + inverse.reshape(-1, 6)
    return np.vstack([nodes, mids]), np.hstack([elements, mid_ids])


def box_tet10(
    lx: float, ly: float, lz: float, nx: int, ny: int, nz: int
) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and Tet10 elements of a box (see :func:`box_tet4`)."""
    return tet4_to_tet10(*box_tet4(lx, ly, lz, nx, ny, nz))


def surface_triangles(elements: np.ndarray) -> np.ndarray:
    """Outward boundary faces (faces used by one element): (nt, 3) for Tet4, (nt, 6) for Tet10."""
    faces = elements[:, _TET_FACES].reshape(-1, 3)
    key = np.sort(faces, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    once = counts[inverse.ravel()] == 1
    if elements.shape[1] == 4:
        return faces[once]
    mids = elements[:, _TET10_FACE_MIDS].reshape(-1, 3)
    return np.hstack([faces[once], mids[once]])


def nodes_where(nodes: np.ndarray, axis: int, value: float, tol: float = 1e-9) -> np.ndarray:
    """Sorted indices of the nodes on the plane ``x[axis] == value``."""
    return np.flatnonzero(np.abs(nodes[:, axis] - value) < tol)


def beam_mesh_artifact(
    length: float,
    width: float,
    height: float,
    n_length: int,
    n_width: int,
    n_height: int,
    element_type: str = "tet10",
) -> dict[str, np.ndarray]:
    """A mesh artifact (contract keys) of a beam along x with interfaces at both end faces.

    ``interface.root`` is the face x = 0, ``interface.tip`` the face x = length.
    """
    make = box_tet10 if element_type == "tet10" else box_tet4
    nodes, elements = make(length, width, height, n_length, n_width, n_height)
    tris = surface_triangles(elements)
    x = nodes[elements[:, :4]]
    volume = (
        np.einsum(
            "ei,ei->e", np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), x[:, 3] - x[:, 0]
        ).sum()
        / 6.0
    )
    return {
        "nodes": nodes,
        "elements": elements.astype(np.int64),
        "element_type": np.array(element_type),
        "surface_triangles": tris.astype(np.int64),
        "surface_nodes": np.unique(tris).astype(np.int64),
        "interface.root": nodes_where(nodes, 0, 0.0).astype(np.int64),
        "interface.tip": nodes_where(nodes, 0, length).astype(np.int64),
        "volume": np.array(volume),
    }


def rigid_interface_basis(flex: dict) -> sp.csc_matrix:
    """P (3 n x m): nodal displacements u = P x of an unreduced FE model whose interfaces are
    rigid (RBE2 master-slave) and whose first (frame) interface is held, from the unknowns x:
    the interior DoFs, then six rigid coordinates (translation, rotation) of each other
    interface in the flex's order. ``P^T K P x = P^T f`` is the full-FE static solve."""
    from models.fe.rbe2 import make_interface, rigid_mapping

    nodes = flex["nodes"]
    n = 3 * len(nodes)
    names = [str(s) for s in np.atleast_1d(flex["interface_names"])]
    boundary = np.zeros(n, bool)
    for name in names:
        ids = flex[f"interface.{name}"]
        boundary[(3 * ids[:, None] + np.arange(3)).ravel()] = True
    interior = np.flatnonzero(~boundary)
    cols = [
        sp.csr_matrix(
            (np.ones(len(interior)), (interior, np.arange(len(interior)))), shape=(n, len(interior))
        )
    ]
    for name in names[1:]:
        iface = make_interface(name, nodes, flex["surface_triangles"], flex[f"interface.{name}"])
        dofs = (3 * iface.nodes[:, None] + np.arange(3)).ravel()
        T = sp.lil_matrix((n, 6))
        T[dofs, :] = rigid_mapping(nodes, iface)
        cols.append(T.tocsr())
    return sp.hstack(cols).tocsc()

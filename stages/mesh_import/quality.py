"""Element checks, vectorised over elements: orientation, Jacobian at the nodes, mid-node order.

Node order (contract, = VTK = Exudyn): corners 0-3, then mid-edge 01, 12, 20, 03, 13, 23.
A Tet10's map x(L) = sum N_a(L) x_a with N_i = L_i (2 L_i - 1) at corners and N_ab = 4 L_a L_b
at mid-edges (Zienkiewicz & Taylor, The Finite Element Method, vol. 1, sec. 6.6).
"""
from __future__ import annotations

import numpy as np

EDGES = np.array([[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]])
# swapping corners 1 and 2 turns an element inside out; the mid-edge slots follow:
# 01 <-> 20, 12 stays (as 21), 03 stays, 13 <-> 23
FLIP = {4: np.array([0, 2, 1, 3]), 10: np.array([0, 2, 1, 3, 6, 5, 4, 7, 9, 8])}


def corner_volumes(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """Signed volume of each element's corner tetrahedron: det[x1-x0, x2-x0, x3-x0] / 6."""
    x = nodes[elements[:, :4]]
    return np.einsum("ij,ij->i", x[:, 1] - x[:, 0],
                     np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 0])) / 6.0


# Below this corner-tet shape quality an element is a sliver: its quadratic stress field, averaged
# per node, makes false hot spots (1887 MPa against 400-1200 MPa at the neighbours, measured on a
# 0.05 mm^3 sliver of an earlier arm mesh); a regular tetrahedron has 1.
SLIVER_QUALITY = 0.05


def shape_quality(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """Shape quality of each element's corner tetrahedron, 6 sqrt(2) V / L_max^3 (1 for a regular
    one, 0 for a flat one; L_max its longest edge)."""
    x = nodes[elements[:, :4]]
    longest = np.linalg.norm(x[:, EDGES[:, 1]] - x[:, EDGES[:, 0]], axis=2).max(axis=1)
    return 6.0 * np.sqrt(2.0) * corner_volumes(nodes, elements) / longest**3


_DL = np.array([[-1.0, -1.0, -1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


def _tet10_gradients(L: np.ndarray) -> np.ndarray:
    """d N_a / d(xi, eta, zeta) at points of barycentric coordinates L (q, 4): (q, 10, 3)."""
    a, b = EDGES[:, 0], EDGES[:, 1]
    dcorner = (4.0 * L - 1.0)[:, :, None] * _DL[None]
    dmid = 4.0 * (L[:, b, None] * _DL[a][None] + L[:, a, None] * _DL[b][None])
    return np.concatenate([dcorner, dmid], axis=1)


_NODES_L = np.vstack([np.eye(4), 0.5 * (np.eye(4)[EDGES[:, 0]] + np.eye(4)[EDGES[:, 1]])])
# Keast's 5-point rule, exact to degree 3 (Keast 1986, CMAME 55, 339): centroid weight -4/5,
# the four points (1/2, 1/6, 1/6, 1/6) weight 9/20; times the reference volume 1/6
_KEAST_L = np.vstack([np.full(4, 0.25), np.full((4, 4), 1.0 / 6.0) + np.eye(4) / 3.0])
_KEAST_W = np.array([-0.8, 0.45, 0.45, 0.45, 0.45]) / 6.0


# the 4-point degree-2 rule (Zienkiewicz & Taylor vol. 1, table 6.4): where FE codes evaluate a
# Tet10's stiffness and judge its Jacobian (a = 0.58541020, b = 0.13819660)
_GAUSS4_L = np.full((4, 4), 0.1381966011250105) + np.eye(4) * (0.5854101966249685
                                                             - 0.1381966011250105)


def _det_j(nodes: np.ndarray, elements: np.ndarray, L: np.ndarray) -> np.ndarray:
    J = np.einsum("eai,pak->epik", nodes[elements], _tet10_gradients(L))   # (ne, q, 3, 3)
    return np.linalg.det(J)


def tet10_jacobians_at_nodes(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """det(dx/dxi) of each Tet10 at each of its ten nodes: (ne, 10); 6 V for a straight one."""
    return _det_j(nodes, elements, _NODES_L)


def tet10_jacobians_at_integration_points(nodes: np.ndarray, elements: np.ndarray
                                          ) -> np.ndarray:
    """det(dx/dxi) of each Tet10 at the 4 points of the stiffness rule: (ne, 4)."""
    return _det_j(nodes, elements, _GAUSS4_L)


def tet10_volumes(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """Volume of each (curved) Tet10, exact: det J is a cubic, integrated by Keast's rule."""
    return _det_j(nodes, elements, _KEAST_L) @ _KEAST_W


# A mid node may sit off its chord's midpoint: by the sagitta of a curved edge, tan(theta/4)/2
# of the chord for an arc of angle theta (0.207 for a quarter circle), and further where gmsh's
# high-order optimiser has moved it to untangle the element (0.34 of the chord measured on the
# shipped arm, in slivers whose opposite edges' midpoints nearly meet). So a mid node passes if
# it is within a quarter chord of its own edge's midpoint, or nearer to it than to any other
# edge's; and the node ORDER of a file (a systematic mapping) is taken as wrong when more than
# MIDNODE_FAIL_FRACTION of the elements fail: a wrong order fails in most elements.
MIDNODE_NEAR = 0.25
MIDNODE_FAIL_FRACTION = 0.01


def midnode_order_ok(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """Per Tet10: is every mid-edge node at (or, curved, near) its own edge's midpoint?"""
    x = nodes[elements]
    a, b = x[:, EDGES[:, 0]], x[:, EDGES[:, 1]]
    mids = 0.5 * (a + b)                                                 # (ne, 6, 3)
    chord = np.linalg.norm(b - a, axis=2)
    d = np.linalg.norm(x[:, 4:, None, :] - mids[:, None, :, :], axis=3)  # (ne, mid, edge)
    own = d[:, np.arange(6), np.arange(6)]
    nearest = np.argmin(d, axis=2) == np.arange(6)
    return np.all((own <= MIDNODE_NEAR * chord) | nearest, axis=1)

"""Element checks, vectorised over elements: orientation, Jacobian at the nodes, mid-node order.

Node order, shape functions, Jacobians and volumes: :mod:`models.fe.tet10` (one module for every
floor); here the mesh stage's judgements on them.
"""

from __future__ import annotations

import numpy as np

# the element geometry is the models floor's (shared with the reduce stage and the generator)
from models.fe.tet10 import EDGES, FLIP, corner_volumes, tet10_volumes  # noqa: F401
from models.fe.tet10 import jacobian_determinants as _det_j
from models.fe.tet10 import rule_degree2 as _rule_degree2
from models.fe.tet10 import tet10_node_points as _tet10_node_points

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


def sliver_count(nodes: np.ndarray, elements: np.ndarray) -> int:
    """How many elements are slivers (shape quality below :data:`SLIVER_QUALITY`)."""
    return int(np.sum(shape_quality(nodes, elements) < SLIVER_QUALITY))


def tet10_jacobians_at_nodes(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """det(dx/dxi) of each Tet10 at each of its ten nodes: (ne, 10); 6 V for a straight one."""
    return _det_j(nodes, elements, _tet10_node_points())


def tet10_jacobians_at_integration_points(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    """det(dx/dxi) of each Tet10 at the 4 points of the stiffness rule: (ne, 4)."""
    return _det_j(nodes, elements, _rule_degree2()[0])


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
    mids = 0.5 * (a + b)  # (ne, 6, 3)
    chord = np.linalg.norm(b - a, axis=2)
    d = np.linalg.norm(x[:, 4:, None, :] - mids[:, None, :, :], axis=3)  # (ne, mid, edge)
    own = d[:, np.arange(6), np.arange(6)]
    nearest = np.argmin(d, axis=2) == np.arange(6)
    return np.all((own <= MIDNODE_NEAR * chord) | nearest, axis=1)

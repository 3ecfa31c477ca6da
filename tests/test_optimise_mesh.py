"""The design loop's coarse arms: nearly folded curved Tet10 are straightened (``min_ratio``).

On arms regenerated with other sections, curved Tet10 spanning a 4 mm web-rib fillet can be
nearly folded: det J at a corner a few per cent of the straight element's. The stress recovered
at that node (det J divides the gradients) is then a spike of one node, 20-25 times its
neighbours' (measured, docs/validation.md). Here a hand-made element: one mid node pushed towards the
opposite corner until det J at corner 0 is small; checked against the analytic det J of the
quadratic map, straightened with ``min_ratio`` and left alone without it.
"""

from __future__ import annotations

import numpy as np
import pytest

from models.fe.tet10 import (
    EDGES,
    corner_volumes,
    jacobian_determinants,
    straighten_folded,
    tet10_node_points,
)


def _element(push: float) -> tuple[np.ndarray, np.ndarray]:
    """The unit corner tetrahedron as a Tet10 whose mid node of edge 01 moves by ``push`` along
    -x (towards corner 0's side): det J at corner 0 is 1 - 4 push (the map's x-derivative at
    xi = 0 is -3 x0 + 4 x4 - x1 along x, with x4 = 0.5 - push)."""
    corners = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    mids = 0.5 * (corners[EDGES[:, 0]] + corners[EDGES[:, 1]])
    nodes = np.vstack([corners, mids])
    nodes[4, 0] -= push
    return nodes, np.arange(10)[None, :]


def test_the_nearly_folded_element_and_its_analytic_jacobian():
    nodes, e = _element(0.24)
    det = jacobian_determinants(nodes, e, tet10_node_points())[0]
    straight = 6 * corner_volumes(nodes, e)[0]
    assert straight == pytest.approx(1.0)
    assert det[0] == pytest.approx(1 - 4 * 0.24)  # 0.04 of the straight element's
    assert det.min() > 0  # not folded: the det J <= 0 rule leaves it


def test_min_ratio_straightens_the_nearly_folded_only():
    nodes, e = _element(0.24)
    same, done = straighten_folded(nodes, e, points=tet10_node_points())
    assert not done.any() and np.array_equal(same, nodes)  # the default rule: untouched
    fixed, done = straighten_folded(nodes, e, points=tet10_node_points(), min_ratio=0.1)
    assert done.all()
    assert fixed[4] == pytest.approx([0.5, 0.0, 0.0])  # back on its chord's midpoint
    det = jacobian_determinants(fixed, e, tet10_node_points())[0]
    assert det == pytest.approx(np.ones(10))  # straight: det J = 6 V everywhere
    mild, _ = _element(0.1)  # det J at corner 0: 0.6 of the straight element's
    kept, done = straighten_folded(mild, e, points=tet10_node_points(), min_ratio=0.1)
    assert not done.any() and np.array_equal(kept, mild)

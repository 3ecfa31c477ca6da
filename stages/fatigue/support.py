"""The related stress gradient G at the surface nodes and the support factors it gives.

**Gradient method.** G = (d sigma_v / d x_n) / sigma_v at the surface (1/m), the slope of the
von Mises stress into the material along the inward surface normal, related to its surface
value (FKM guideline 2012, assessment with local stresses; FKM non-linear guideline 2019,
2.5.5). The stress field is the flex body's own: sigma(x) = stress_modes(x) q at a load state q
(the modal coordinates of the instant of an event's peak stress). Per element, the gradient of
the von Mises field interpolated by the element's shape functions (Tet10: quadratic, Tet4:
linear, with the barycentric gradients of the element's corner tetrahedron) is evaluated at its
nodes and averaged over the elements sharing a node; its component along the inward normal
(area-weighted normal of the surface triangles at the node) divided by sigma_v is G, clipped at
0 (a stress that rises into the material gives no support).

**Support factors.**
- stress-life, ``fkm_support_factor`` (FKM guideline 6th ed. 2012, local stresses, support factor
  n_sigma(G) with the material constants a_G, b_G):
  n = 1 + G mm 10^-(a_G - 0.5 + R_m / b_G)           for G <= 0.1 / mm,
  n = 1 + sqrt(G mm) 10^-(a_G + R_m / b_G)           for 0.1 / mm < G <= 1 / mm,
  n = 1 + (G mm)^(1/4) 10^-(a_G + R_m / b_G)         above (continuous at both joints);
  it divides the equivalent stress amplitude (= multiplies the component's S-N curve).
- strain-life: the FKM non-linear guideline's fracture-mechanics factor n_bm(G)
  (:func:`stages.fatigue.fkm_nonlinear.support_factor_bm`, statistical factor n_st = 1: the
  highly stressed area is not computed, which is conservative); it divides P_RAM and P_SWT.
"""

from __future__ import annotations

import numpy as np

# Tet10 mid-edge nodes in VTK order: edges (0,1), (1,2), (2,0), (0,3), (1,3), (2,3)
_EDGES = np.array([[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]])
# barycentric coordinates of the 10 nodes
_NODE_L = np.zeros((10, 4))
_NODE_L[np.arange(4), np.arange(4)] = 1.0
for _k, (_i, _j) in enumerate(_EDGES):
    _NODE_L[4 + _k, [_i, _j]] = 0.5


def _dN_dL(lam: np.ndarray, n_nodes: int) -> np.ndarray:
    """(n_points, n_nodes, 4) derivatives of the shape functions by the barycentric coords."""
    p = lam.shape[0]
    d = np.zeros((p, n_nodes, 4))
    if n_nodes == 4:
        d[:, np.arange(4), np.arange(4)] = 1.0
        return d
    for i in range(4):
        d[:, i, i] = 4.0 * lam[:, i] - 1.0
    for k, (i, j) in enumerate(_EDGES):
        d[:, 4 + k, i] = 4.0 * lam[:, j]
        d[:, 4 + k, j] = 4.0 * lam[:, i]
    return d


def nodal_gradient(nodes: np.ndarray, elements: np.ndarray, field: np.ndarray) -> np.ndarray:
    """(n, 3) gradient of a nodal scalar ``field`` (unit per m), element-wise from the shape
    functions at the element's nodes, averaged over the elements sharing each node."""
    nn = elements.shape[1]
    corners = nodes[elements[:, :4]]  # (ne, 4, 3)
    # barycentric gradients of the corner tetrahedron: rows of inv([x1-x0, x2-x0, x3-x0]^T)
    J = corners[:, 1:] - corners[:, :1]  # (ne, 3, 3)
    inv = np.linalg.inv(J)  # columns: grad L1..L3
    gL = np.zeros((elements.shape[0], 4, 3))
    gL[:, 1:] = np.transpose(inv, (0, 2, 1))
    gL[:, 0] = -gL[:, 1:].sum(axis=1)
    lam = _NODE_L[:nn] if nn == 10 else np.eye(4)
    dN = _dN_dL(lam, nn)  # (nn_pts, nn, 4)
    f = field[elements]  # (ne, nn)
    # grad at node a of element e: sum_k (sum_b f_b dN[a, b, k]) gL[e, k], as two products
    # (a three-operand einsum without a contraction path took 25 times as long)
    n_pts = dN.shape[0]
    h = (f @ np.transpose(dN, (1, 0, 2)).reshape(nn, n_pts * 4)).reshape(-1, n_pts, 4)
    g = h @ gL  # (ne, n_pts, 3)
    out = np.zeros((nodes.shape[0], 3))
    cnt = np.zeros(nodes.shape[0])
    np.add.at(out, elements.ravel(), g.reshape(-1, 3))
    np.add.at(cnt, elements.ravel(), 1.0)
    return out / np.maximum(cnt, 1.0)[:, None]


def surface_normals(nodes: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(n, 3) outward unit normals at the nodes, area-weighted from the surface triangles (their
    corner nodes; a 6-node triangle's mid nodes get the triangle's normal too)."""
    tri = np.asarray(triangles)
    p = nodes[tri[:, :3]]
    a = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])  # 2 x area x normal
    out = np.zeros((nodes.shape[0], 3))
    for col in range(tri.shape[1]):
        np.add.at(out, tri[:, col], a)
    norm = np.linalg.norm(out, axis=1)
    return out / np.where(norm > 0, norm, 1.0)[:, None]


def von_mises(s: np.ndarray) -> np.ndarray:
    """von Mises stress of (n, 6) xx, yy, zz, yz, xz, xy."""
    xx, yy, zz, yz, xz, xy = s.T
    return np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3.0 * (yz**2 + xz**2 + xy**2)
    )


def related_gradient(
    nodes: np.ndarray,
    elements: np.ndarray,
    triangles: np.ndarray,
    stress: np.ndarray,
    at: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """G (1/m) and sigma_v (Pa) at the nodes ``at`` for a nodal stress field (n, 6) Pa."""
    vm = von_mises(stress)
    grad = nodal_gradient(nodes, elements, vm)
    inward = -surface_normals(nodes, triangles)[at]
    slope = -np.einsum("ij,ij->i", grad[at], inward)  # decrease into the material
    with np.errstate(divide="ignore", invalid="ignore"):
        G = np.where(vm[at] > 0, np.maximum(slope, 0.0) / vm[at], 0.0)
    return G, vm[at]


def fkm_support_factor(G: np.ndarray, ultimate: float, a_G: float, b_G: float) -> np.ndarray:
    """n_sigma(G) of the FKM guideline (G in 1/m, R_m and b_G in Pa), >= 1."""
    g = np.asarray(G, dtype=float) * 1e-3  # 1/mm
    r = ultimate / b_G
    return np.where(
        g <= 0.1,
        1.0 + g * 10.0 ** -(a_G - 0.5 + r),
        np.where(
            g <= 1.0, 1.0 + np.sqrt(g) * 10.0 ** -(a_G + r), 1.0 + g**0.25 * 10.0 ** -(a_G + r)
        ),
    )


def peak_state_gradient(
    nodes: np.ndarray,
    elements: np.ndarray,
    triangles: np.ndarray,
    stress_modes: np.ndarray,
    histories: list[np.ndarray],
    hot_nodes: list[int],
    at: np.ndarray,
) -> np.ndarray:
    """G (1/m) at the nodes ``at`` from the load states of the events' peaks.

    ``histories[i]`` (n_t, m) are the modal coordinates of event i and ``hot_nodes[i]`` its most
    stressed node: its peak instant (largest von Mises there) gives the event's load state
    q_i; each node takes G of the state in which its own von Mises stress is largest."""
    best_vm = np.full(at.size, -1.0)
    G = np.zeros(at.size)
    for q_t, hot in zip(histories, hot_nodes):
        s_hot = np.einsum("cj,tj->tc", stress_modes[hot], q_t)
        q = q_t[int(np.argmax(von_mises(s_hot)))]
        stress = np.einsum("ncj,j->nc", stress_modes, q)
        g, vm = related_gradient(nodes, elements, triangles, stress, at)
        take = vm > best_vm
        G[take], best_vm[take] = g[take], vm[take]
    return G

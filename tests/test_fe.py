"""FE assembly (stages.reduce.assembly) against beam theory and exact properties.

References: Euler-Bernoulli cantilever (tip deflection F L^3 / 3EI, bending stress M c / I, first
frequency (1.8751^2 / 2 pi) sqrt(EI / rho A L^4)); free-free bar, axial f_n = n c / 2L with
c = sqrt(E / rho). A beam of L/h = 20 keeps Timoshenko shear (about 0.2 % in deflection) and
rotary inertia well inside the 2 % tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as sla

import models.fe.tet10 as el
from fe_meshes import box_tet4, box_tet10, nodes_where, surface_triangles
from models.fe.assembly import (
    Material,
    element_volumes,
    mass_matrix,
    physical_gradients,
    stiffness_matrix,
)
from models.fe.stress_modes import stress_modes

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)
L, B, H = 1.0, 0.05, 0.05  # m: cantilever length, width (y), height (z)
F = 1000.0  # N, tip load in -z
I_AREA = B * H**3 / 12.0  # m^4
DELTA_EB = F * L**3 / (3 * STEEL.E * I_AREA)
BETA1 = 1.875104068711961  # first root of cos(b) cosh(b) = -1


def _mesh(kind: str, n: tuple[int, int, int]):
    make = box_tet10 if kind == "tet10" else box_tet4
    return make(L, B, H, *n)


def _tip_load(nodes, elements, kind):
    """Consistent nodal forces of a uniform shear traction -F/(B H) on the face x = L."""
    tris = surface_triangles(elements)
    on_tip = np.all(np.abs(nodes[tris[:, :3], 0] - L) < 1e-12, axis=1)
    tris = tris[on_tip]
    x = nodes[tris[:, :3]]
    area = 0.5 * np.linalg.norm(np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), axis=1)
    f = np.zeros(3 * len(nodes))
    if kind == "tet10":  # quadratic triangle: int N_corner = 0, int N_mid = A/3
        np.add.at(f, 3 * tris[:, 3:].ravel() + 2, np.repeat(-F / (B * H) * area / 3.0, 3))
    else:  # linear triangle: A/3 per corner
        np.add.at(f, 3 * tris[:, :3].ravel() + 2, np.repeat(-F / (B * H) * area / 3.0, 3))
    return f


def _clamped_solve(kind, n):
    nodes, elements = _mesh(kind, n)
    K = stiffness_matrix(nodes, elements, kind, STEEL)
    fixed = nodes_where(nodes, 0, 0.0)
    free = np.setdiff1d(np.arange(3 * len(nodes)), (3 * fixed[:, None] + np.arange(3)).ravel())
    f = _tip_load(nodes, elements, kind)
    u = np.zeros(3 * len(nodes))
    u[free] = sla.spsolve(K[free][:, free].tocsc(), f[free])
    return nodes, elements, K, u, free


def _tip_deflection(nodes, u):
    tip = nodes_where(nodes, 0, L)
    return -u[3 * tip + 2].mean()


@pytest.fixture(scope="module")
def tet10_cantilever():
    return _clamped_solve("tet10", (20, 2, 2))


def test_quadrature_rules_integrate_monomials_exactly():
    # int over the reference tet of L^a: a! b! c! d! 3! / (|a| + 3)! * (1/6)
    from math import factorial

    for rule, degree in ((el.rule_degree2, 2), (el.rule_degree5, 5)):
        pts, w = rule()
        Lb = el.barycentric(pts)
        for e in [(degree, 0, 0, 0), (1, 1, 0, 0), (degree - 1, 1, 0, 0), (0, 1, 1, 0)]:
            exact = np.prod([factorial(k) for k in e]) / factorial(sum(e) + 3)
            assert abs(w @ np.prod(Lb ** np.array(e), axis=1) - exact) < 1e-15


@pytest.mark.parametrize("kind", ["tet4", "tet10"])
def test_mass_rigid_modes_and_symmetry(kind):
    nodes, elements = _mesh(kind, (6, 2, 2))
    K = stiffness_matrix(nodes, elements, kind, STEEL)
    M = mass_matrix(nodes, elements, kind, STEEL)
    n = len(nodes)
    e_x = np.zeros(3 * n)
    e_x[0::3] = 1.0
    assert abs(e_x @ M @ e_x / (STEEL.rho * L * B * H) - 1) < 1e-13
    assert abs(element_volumes(nodes, elements, kind).sum() / (L * B * H) - 1) < 1e-13
    rot_z = np.zeros((n, 3))
    rot_z[:, 0], rot_z[:, 1] = -nodes[:, 1], nodes[:, 0]
    scale = abs(K).max()
    for rigid in (e_x, rot_z.ravel()):
        assert np.abs(K @ rigid).max() < 1e-12 * scale * np.abs(rigid).max()
    assert abs(K - K.T).max() < 1e-13 * scale
    assert abs(M - M.T).max() < 1e-13 * abs(M).max()
    # positive definite once the six rigid modes are removed: smallest eigenvalues of K
    # restricted to its 3n - 6 non-rigid directions are positive (checked through a support).
    fixed = nodes_where(nodes, 0, 0.0)
    free = np.setdiff1d(np.arange(3 * n), (3 * fixed[:, None] + np.arange(3)).ravel())
    smallest = sla.eigsh(K[free][:, free], k=1, sigma=0, which="LM")[0][0]
    assert smallest > 0


def test_tet10_cantilever_tip_deflection_within_2_percent(tet10_cantilever):
    nodes, _, _, u, _ = tet10_cantilever
    err = _tip_deflection(nodes, u) / DELTA_EB - 1
    assert abs(err) < 0.02, err


def test_tet10_cantilever_root_stress_within_2_percent(tet10_cantilever):
    """sigma_xx at the top and bottom fibres, at x = 2h from the clamp (Saint-Venant: the clamp's
    suppressed Poisson contraction has decayed there), against M(x) c / I."""
    nodes, elements, _, u, _ = tet10_cantilever
    S = stress_modes(nodes, elements, "tet10", STEEL, u[:, None])[:, 0, 0]
    x0 = 2 * H
    moment = F * (L - x0)
    sigma_eb = moment * (H / 2) / I_AREA
    top = np.flatnonzero((np.abs(nodes[:, 0] - x0) < 1e-9) & (np.abs(nodes[:, 2] - H) < 1e-9))
    bottom = np.flatnonzero((np.abs(nodes[:, 0] - x0) < 1e-9) & (np.abs(nodes[:, 2]) < 1e-9))
    assert len(top) and len(bottom)
    err_top = S[top].mean() / sigma_eb - 1  # tension on top for a downward tip load
    err_bottom = -S[bottom].mean() / sigma_eb - 1
    assert abs(err_top) < 0.02 and abs(err_bottom) < 0.02, (err_top, err_bottom)


def test_tet10_cantilever_first_frequency_within_2_percent(tet10_cantilever):
    nodes, elements, K, _, free = tet10_cantilever
    M = mass_matrix(nodes, elements, "tet10", STEEL)
    lam = sla.eigsh(K[free][:, free].tocsc(), k=1, M=M[free][:, free].tocsc(), sigma=0)[0][0]
    f_fe = np.sqrt(lam) / (2 * np.pi)
    f_eb = BETA1**2 / (2 * np.pi) * np.sqrt(STEEL.E * I_AREA / (STEEL.rho * B * H * L**4))
    assert abs(f_fe / f_eb - 1) < 0.02, (f_fe, f_eb)


def test_free_free_bar_axial_frequencies():
    """The first three axial modes of a free-free bar: f_n = n c / 2L (within 1 %; lateral
    inertia lowers them by about nu^2 n^2 pi^2 r^2 / 2L^2 < 0.2 %)."""
    nodes, elements = box_tet10(L, B, H, 16, 1, 1)
    K = stiffness_matrix(nodes, elements, "tet10", STEEL)
    M = mass_matrix(nodes, elements, "tet10", STEEL)
    c = np.sqrt(STEEL.E / STEEL.rho)
    x_dofs = np.zeros(K.shape[0], bool)
    x_dofs[0::3] = True
    for n in (1, 2, 3):
        f_an = n * c / (2 * L)
        vals, vecs = sla.eigsh(K, k=4, M=M, sigma=(2 * np.pi * f_an * 0.98) ** 2)
        kinetic_x = np.array([(v * (M @ v))[x_dofs].sum() / (v @ M @ v) for v in vecs.T])
        axial = np.argmax(kinetic_x)
        assert kinetic_x[axial] > 0.9
        f_fe = np.sqrt(vals[axial]) / (2 * np.pi)
        assert abs(f_fe / f_an - 1) < 0.01, (n, f_fe, f_an)


def test_tet4_is_too_stiff_in_bending_and_converges():
    """Linear tetrahedra lock in bending (known): on the same mesh as the Tet10 check the tip
    deflection falls far short of beam theory, and refining the mesh reduces the shortfall."""

    def error(n):
        nodes, _, _, u, _ = _clamped_solve("tet4", n)
        return _tip_deflection(nodes, u) / DELTA_EB - 1

    coarse, fine = error((20, 2, 2)), error((40, 4, 4))
    assert coarse < -0.25, coarse
    assert coarse < fine < -0.05, (coarse, fine)


def test_tet10_gradients_exact_for_quadratic_and_curved_linear_fields():
    """Isoparametric Tet10: a quadratic displacement on straight-sided elements, and a linear one
    on curved elements (mid-edge nodes moved), give the exact gradient at every element node."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((3, 3))
    Q = rng.standard_normal((3, 3, 3))
    straight, elements = box_tet10(0.2, 0.1, 0.1, 2, 1, 1)
    curved = straight.copy()
    mids = np.unique(elements[:, 4:])
    curved[mids] += rng.uniform(-2e-3, 2e-3, (len(mids), 3))
    for nodes, quadratic in ((straight, True), (curved, False)):
        u = nodes @ A.T + (np.einsum("ijk,nj,nk->ni", Q, nodes, nodes) if quadratic else 0.0)
        _, G, _ = physical_gradients(nodes, elements, "tet10", el.tet10_node_points())
        grad = np.einsum("eqak,eai->eqik", G, u[elements])  # du_i/dx_k at element nodes
        exact = A[None, None] + (
            np.einsum("ijk,eqk->eqij", Q + Q.transpose(0, 2, 1), nodes[elements])
            if quadratic
            else 0.0
        )
        assert np.abs(grad - exact).max() < 1e-11 * np.abs(exact).max()


def test_inverted_curved_tet10_is_straightened_and_corner_inversion_refused():
    from models.fe.assembly import jacobian_determinants, straighten_inverted
    from models.runtime.errors import InputError

    nodes, elements = box_tet10(0.1, 0.1, 0.1, 2, 2, 2)
    tris = surface_triangles(elements)
    mid = int(tris[0, 3])  # a surface mid-edge node, pushed across its face
    bent = nodes.copy()
    bent[mid] += 0.6 * 0.05 * np.array([1.0, 1.0, 1.0]) * np.sign(0.05 - nodes[mid])
    pts = np.vstack([el.rule_degree2()[0], el.rule_degree5()[0], el.tet10_node_points()])
    assert (jacobian_determinants(bent, elements, "tet10", pts) <= 0).any()
    fixed, count, moved = straighten_inverted(bent, elements, "tet10")
    assert count >= 1 and moved > 0.01
    assert (jacobian_determinants(fixed, elements, "tet10", pts) > 0).all()
    assert np.allclose(fixed[mid], nodes[mid])  # back on the straight edge
    # a valid mesh is left alone
    same, none, _ = straighten_inverted(nodes, elements, "tet10")
    assert none == 0 and np.array_equal(same, nodes)
    # an element inverted at its corners cannot be repaired: the assembly refuses it
    flipped = elements.copy()
    flipped[0, [1, 2, 4, 6, 8, 9]] = flipped[0, [2, 1, 6, 4, 9, 8]]  # mirrored, mids consistent
    assert straighten_inverted(nodes, flipped, "tet10")[1] == 1
    with pytest.raises(InputError, match="inverted"):
        stiffness_matrix(nodes, flipped, "tet10", STEEL)

"""The I-section arm's mesh passes the shipped arm's mesh checks (issue 21 item 6's shipping
blockers): ``meshes/lower_arm_i_section_light_best.toml`` generated here at its own mesh settings
(about 60 s on 2 cores) has its bores' nodes on their CAD cylinders (tests/test_mesh_import.py's
20 um), at most 0.5 % slivers (quality below 0.05) and none below 0.004, within the shipped
arm's node budget (tests/test_mesh_import.py NODE_BUDGET), and its thin rear flanges meshed at their own size.

Before (the loop's 12 mm mesh, 24 Dec 2026): 15 bore nodes up to 0.83 mm off (the mid nodes of
flat elements lying on the bores, folded by the bore's curvature, straightened onto chords),
131 slivers (0.60 %; 83 of them in the 3.56 mm rear flanges). The fix (meshes/refine.py
``thin_walls``, models/fe/tet10.py ``straighten_folded``'s ``keep``): the bores and the rear
flanges meshed by their walls, and a bore's mid node straightened only if its element stays
folded with its other mid nodes straight. docs/validation.md, "Meshing the I-section arm for
shipping", has the figures.
"""

from __future__ import annotations

import numpy as np
import pytest

from meshes.arm import ArmFrame
from models.config import schemas
from models.config.params import Params
from models.fe.tet10 import EDGES, jacobian_determinants, straighten_folded, tet10_node_points
from models.runtime.paths import PROJECT_ROOT
from pipeline.artifacts import read_npz
from pipeline.cli import main
from stages.mesh_import import quality
from tests import test_mesh_import as mesh_import_tests

GEOMETRY = PROJECT_ROOT / "meshes" / "lower_arm_i_section_light_best.toml"
VEHICLE = PROJECT_ROOT / "models" / "mpv.toml"


def _unit_tet10() -> tuple[np.ndarray, np.ndarray]:
    """The unit corner tetrahedron as a straight Tet10 (VTK order) and its one element."""
    corners = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    mids = 0.5 * (corners[EDGES[:, 0]] + corners[EDGES[:, 1]])
    return np.vstack([corners, mids]), np.arange(10)[None, :]


def test_a_kept_mid_node_stays_where_its_element_mends_without_it():
    """The unit corner Tet10 folded by its edge 01's mid node (pushed 0.3 towards corner 0: det
    J there 1 - 4 x 0.3 < 0, tests/test_optimise_mesh.py's analytic map) with edge 23's mid node
    curved outward by 0.1 (a bore's arc, valid by itself): kept, edge 23's node stays and edge
    01's goes to its chord, and the element is valid; not kept, both go to their chords; a kept
    node that folds the element itself moves all the same."""
    nodes, e = _unit_tet10()
    nodes[4, 0] -= 0.3
    arc = nodes[9] + 0.1 * np.array([0.0, 1.0, 1.0]) / np.sqrt(2)
    nodes[9] = arc
    points = tet10_node_points()
    assert jacobian_determinants(nodes, e, points).min() == pytest.approx(1 - 4 * 0.3)
    keep = np.zeros(10, bool)
    keep[9] = True
    x, done = straighten_folded(nodes, e, points=points, keep=keep)
    assert done.all() and np.array_equal(x[9], arc)
    np.testing.assert_allclose(x[4], [0.5, 0.0, 0.0])
    assert jacobian_determinants(x, e, points).min() > 0
    x, _ = straighten_folded(nodes, e, points=points)
    np.testing.assert_allclose(x[9], [0.0, 0.5, 0.5])
    keep[:] = False
    keep[4] = True
    x, done = straighten_folded(nodes, e, points=points, keep=keep)
    assert done.all()
    np.testing.assert_allclose(x[4], [0.5, 0.0, 0.0])


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    """The stand-in generated here and imported (``durability mesh``)."""
    from meshes.generate import generate_arm

    folder = tmp_path_factory.mktemp("i-section-mesh")
    msh, npz = folder / "arm.msh", folder / "arm.npz"
    generate_arm(msh, None, arm_file=GEOMETRY)
    assert main(["--quiet", "mesh", "--input", str(msh), "--out", str(npz)]) == 0
    return read_npz(npz)


def test_the_shipped_arms_bore_and_sliver_checks_pass(arm):
    """tests/test_mesh_import.py's own checks of the shipped arm, on this mesh: the bushing bores'
    and the ball-joint seat's nodes within 20 um of their cylinders (measured 0.0 um; the loop's
    12 mm mesh 0.83 mm; its bore sizes are the shipped file's, which that test reads), the pad's
    face level; at most 0.5 % slivers, none below 0.004 (measured 42 of 21 997, 0.19 %, min 0.033;
    the loop's mesh 0.60 %); within the shipped arm's node budget (measured 42 323)."""
    mine = Params.load(GEOMETRY, schemas.LOWER_ARM_GEOMETRY)
    shipped = Params.load(mesh_import_tests.ARM_GEOMETRY)
    for name in ("front_bushing", "rear_bushing", "ball_joint"):
        assert mine.quantity(f"{name}.bore", "m") == shipped.quantity(f"{name}.bore", "m")
    assert len(arm["nodes"]) <= mesh_import_tests.NODE_BUDGET
    mesh_import_tests.test_shipped_arm_bores_on_their_hardpoints(arm)
    mesh_import_tests.test_shipped_arm_has_no_bad_slivers(arm)


def test_the_rear_flanges_are_meshed_at_their_own_size(arm):
    """The elements of the rear leg's flanges (centroid in a flange's thickness, beside the
    web, between the eye and the hub): their median longest edge at most 2.1 times the flange's
    3.56 mm thickness (``refinement.flange_size_ratio`` 2; measured 2.03, the loop's 12 mm
    mesh 2.18 with 83 slivers there) and at most 10 slivers there (measured 4). The stress this
    buys: beam theory at mid-leg within +2.9..+6.8 % of the FE (9-18 % at 12 mm), by
    tests/test_beam_reference_i_section.py's reference (docs/validation.md)."""
    hp = Params.load(VEHICLE).section("hardpoints.lower_arm")
    geo = Params.load(GEOMETRY, schemas.LOWER_ARM_GEOMETRY)
    frame = ArmFrame(*(hp.quantity(k, "m") for k in ("front_pivot", "rear_pivot", "ball_joint")))
    x, el = arm["nodes"], arm["elements"]
    local = (x - frame.origin) @ frame.rot
    corners = local[el[:, :4]]
    centroid = corners.mean(axis=1)
    longest = np.linalg.norm(corners[:, :, None] - corners[:, None], axis=3).max(axis=(1, 2))
    eye = frame.local(hp.quantity("rear_pivot", "m"))[:2]
    hub = frame.local(hp.quantity("ball_joint", "m"))[:2]
    length = np.linalg.norm(hub - eye)
    a = (hub - eye) / length
    rel = centroid[:, :2] - eye
    along, across = rel @ a, np.abs(rel[:, 0] * a[1] - rel[:, 1] * a[0])
    g = lambda k: geo.quantity(f"i_section.{k}", "m")  # noqa: E731
    t = g("rear_flange_thickness")
    flange = (
        (along > geo.quantity("rear_bushing.outer", "m") / 2 + 0.014)
        & (along < length - 0.05)
        & (across > g("web") / 2 + 1e-3)
        & (across < g("rear_flange") / 2)
        & (np.abs(centroid[:, 2]) > g("leg_height") / 2 - t)
    )
    assert flange.sum() > 500
    assert np.median(longest[flange]) <= 2.1 * t
    q = quality.shape_quality(x, el)
    assert np.sum(q[flange] < quality.SLIVER_QUALITY) <= 10

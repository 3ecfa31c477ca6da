"""Per-spot element sizes of the hot-spot field (meshes/refine.py ``set_hot_spot_field``,
``refinement.spot_size_ratios`` read by meshes/arm_checks.py ``spot_sizes``): a spot's size is
its own, measured on a meshed solid against the size asked for; without the key every spot
keeps the one ``size_ratio`` (every geometry file's sizes the same floats as before); a spot's
ball (``refinement.spot_ball_radii``) refines a plane face the curved faces' grading leaves at
the bulk; bad lists refused with one line and exit 2."""

from __future__ import annotations

import glob

import numpy as np
import pytest

from models.runtime.gmsh_start import start_gmsh


def _edge_lengths_near(sizes, spots_mm, balls=None):
    """A 60 x 20 x 20 mm box with every edge rounded 3 mm (curved faces at both ends), meshed on
    its surface under the hot-spot field with the spots ``spots_mm`` at ``sizes`` (m), bulk 8 mm
    (``balls``: the spots' ball radii, m); returns each spot's mean edge length (m) of the
    surface triangles within 3 mm of it, and the node count."""
    import gmsh

    from meshes.refine import set_hot_spot_field

    start_gmsh(gmsh)
    gmsh.option.setNumber("General.Terminal", 0)
    try:
        occ = gmsh.model.occ
        box = occ.addBox(0, 0, 0, 0.06, 0.02, 0.02)
        occ.synchronize()
        edges = [abs(e) for _, e in gmsh.model.getEntities(1)]
        box = occ.fillet([box], edges, [0.003])[0][1]
        occ.synchronize()
        h = 0.008
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.MeshSizeMin", min(sizes) if np.ndim(sizes) else sizes)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        spots = np.array(spots_mm) * 1e-3
        set_hot_spot_field(gmsh, box, spots, 0.008, sizes, h, 0.003, balls=balls)
        gmsh.model.mesh.generate(2)
        tags, xyz, _ = gmsh.model.mesh.getNodes()
        x = np.zeros((int(tags.max()) + 1, 3))
        x[tags] = xyz.reshape(-1, 3)
        _, _, tri = gmsh.model.mesh.getElements(2)
        t = np.concatenate(tri).reshape(-1, 3).astype(int)
        lengths = np.linalg.norm(x[t] - x[np.roll(t, 1, axis=1)], axis=2).mean(axis=1)
        centre = x[t].mean(axis=1)
        means = [float(lengths[np.linalg.norm(centre - c, axis=1) < 0.003].mean()) for c in spots]
        return means, len(tags)
    finally:
        gmsh.finalize()


# two spots on the rounded edges at both ends of the box (on the fillet of the top end edge)
SPOTS = [[0.88, 10.0, 19.12], [59.12, 10.0, 19.12]]


def test_each_spot_meshes_at_its_own_size():
    (fine, coarse), _ = _edge_lengths_near([0.001, 0.0025], SPOTS)
    # a triangle's mean edge at the size asked (the field's target edge length), within 30 %
    assert fine == pytest.approx(0.001, rel=0.3)
    assert coarse == pytest.approx(0.0025, rel=0.3)


def test_one_size_for_all_is_the_same_mesh_as_that_size_per_spot():
    one, n_one = _edge_lengths_near(0.0015, SPOTS)
    each, n_each = _edge_lengths_near([0.0015, 0.0015], SPOTS)
    assert n_one == n_each and one == each


def test_a_spots_ball_refines_a_plane_face_too():
    """The top face's centre, 7 mm from the nearest rounded edge: the curved faces' grading
    (1 mm growing to the 8 mm bulk over 3 mm) leaves the bulk there; a 4 mm ball at 1 mm does
    not."""
    top = [[30.0, 10.0, 20.0]]
    (plain,), _ = _edge_lengths_near([0.001], top)
    (ball,), _ = _edge_lengths_near([0.001], top, balls=np.array([0.004]))
    assert plain > 0.005
    assert ball == pytest.approx(0.001, rel=0.3)


def test_without_the_key_every_files_spots_keep_the_one_size_ratio():
    from meshes.arm_checks import check_arm_geometry, spot_sizes
    from models.config import schemas
    from models.config.params import Params

    checked = 0
    for path in sorted(glob.glob("meshes/*.toml")):
        arm = Params.load(path)
        if not arm.has("refinement.spots") or arm.has("refinement.spot_size_ratios"):
            continue
        arm = Params.load(path, schemas.LOWER_ARM_GEOMETRY)
        h, h_spot = check_arm_geometry(arm)
        n = len(np.atleast_2d(arm.quantity("refinement.spots", "m")))
        sizes = spot_sizes(arm, h, n)
        assert sizes.tolist() == [h * arm.number("refinement.size_ratio")] * n == [h_spot] * n
        checked += 1
    assert checked >= 5


def _eleven(v: str) -> str:
    return "[" + ", ".join([v] * 11) + "]"  # o2's file has 11 spots


@pytest.mark.parametrize(
    "key, values, unit, words",
    [
        ("spot_size_ratios", "[0.1, 0.1]", "1", ["one value per spot", "(11)", "got 2"]),
        # 0.03 x the 12.5 mm bulk = 0.375 mm, below the 0.5 mm of meshes/size_bounds.toml
        ("spot_size_ratios", _eleven("0.03"), "1", [">= 0.5 mm", "0.375 mm"]),
        ("spot_size_ratios", _eleven("-0.1"), "1", ["positive"]),
        ("spot_ball_radii", "[5, 5]", "mm", ["one value per spot", "(11)", "got 2"]),
        ("spot_ball_radii", _eleven("-1"), "mm", ["non-negative"]),
        ("spot_ball_radii", _eleven("21"), "mm", ["at most refinement.radius (20 mm)"]),
    ],
)
def test_a_bad_list_is_refused_with_one_line_and_exit_2(tmp_path, capfd, key, values, unit, words):
    from tests.test_aluminium_mount import assert_generate_refuses

    text = open("meshes/lower_arm_al_best.toml").read()
    line = f'{key} = {{ value = {values}, unit = "{unit}", source = "chosen: test" }}\n'
    text = text.replace("[refinement]\n", "[refinement]\n" + line)
    assert_generate_refuses(tmp_path, capfd, text, [f"refinement.{key}", *words])

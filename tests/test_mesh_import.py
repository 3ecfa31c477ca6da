"""durability mesh: every format round-trips a known Tet4/Tet10 mesh, STL mass properties match
formulas, bad input exits 2 with one line and writes nothing, and the shipped arm (whichever
design meshes/lower_arm.toml is) and the H-plate variant (meshes/lower_arm_h_plate.msh) import."""

from __future__ import annotations

import math
from pathlib import Path

import meshio
import numpy as np
import pytest
import trimesh

from models.config.params import Params
from models.runtime.gmsh_start import start_gmsh
from pipeline.artifacts import read_npz
from pipeline.cli import main
from stages.mesh_import import quality
from tests.fe_meshes import box_tet4, box_tet10, surface_triangles

ROOT = Path(__file__).resolve().parent.parent
ARM = ROOT / "meshes" / "lower_arm.msh"
ARM_GEOMETRY = ROOT / "meshes" / "lower_arm.toml"  # the shipped arm's geometry file
H_PLATE = ROOT / "meshes" / "lower_arm_h_plate.msh"  # the arm shipped until 24 Dec 2026
PARTS = ROOT / "meshes" / "parts.toml"
STEEL = 7850.0  # kg/m^3, models/materials.toml [steel]
GMSH_NATIVE_TET10 = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]  # gmsh numbers the last mid nodes 23, 13
# kg, Levesley et al., "Dynamic Simulation of Vehicle Suspension Systems for Durability
# Analysis" (University of Leeds), Table 2: hub with wheel 38.75, upper arm 2.35, tie rod 2.2
TABLE_2_MASS = {"hub": 38.75, "upper_arm": 2.35, "tie_rod": 2.2}


def run_mesh(*argv) -> int:
    return main(["--quiet", "mesh", *map(str, argv)])


def distorted_box(kind: str, nx=3, ny=2, nz=2, seed=1):
    """A box of 0.3 x 0.2 x 0.1 m whose inner nodes are jittered (straight-sided elements), so
    each element's mid nodes are at distinct, known midpoints."""
    make = box_tet10 if kind == "tet10" else box_tet4
    nodes, elements = make(0.3, 0.2, 0.1, nx, ny, nz)
    corners = np.unique(elements[:, :4])
    inner = corners[
        np.all(
            (nodes[corners] > 1e-9) & (nodes[corners] < [0.3 - 1e-9, 0.2 - 1e-9, 0.1 - 1e-9]),
            axis=1,
        )
    ]
    rng = np.random.default_rng(seed)
    nodes = nodes.copy()
    nodes[inner] += rng.uniform(-0.01, 0.01, (len(inner), 3))
    if kind == "tet10":  # mid nodes back onto the midpoints of the jittered corners
        e = elements
        for k, (a, b) in enumerate(quality.EDGES):
            nodes[e[:, 4 + k]] = 0.5 * (nodes[e[:, a]] + nodes[e[:, b]])
    return nodes, elements


def face_nodes(nodes, axis, value):
    return np.flatnonzero(np.abs(nodes[:, axis] - value) < 1e-9)


def assert_refused(capsys, tmp_path, argv, *words):
    out = tmp_path / "out" / "m.npz"
    assert run_mesh(*argv, "--out", out) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    for w in words:
        assert w in err, err
    assert not out.parent.exists() or not any(out.parent.iterdir())
    return err


# ---------------------------------------------------------------------------------------------
# formats round-trip


def write_format(path: Path, nodes, elements, kind, root):
    """Write the box with the face x = 0 as a named set, in the format of ``path``'s suffix."""
    cell = "tetra10" if kind == "tet10" else "tetra"
    suffix = path.suffix
    if suffix == ".msh":
        # the root face as surface triangles in a physical group (Gmsh's way of naming sets)
        tri = surface_triangles(elements)
        tri = tri[np.all(np.isin(tri[:, :3], root), axis=1)]
        if path.stem.endswith("22"):  # meshio's writer, Gmsh 2.2 ASCII
            tri_type = "triangle6" if kind == "tet10" else "triangle"
            mesh = meshio.Mesh(
                nodes,
                [(tri_type, tri), (cell, elements)],
                cell_data={
                    "gmsh:physical": [np.full(len(tri), 1), np.full(len(elements), 2)],
                    "gmsh:geometrical": [np.full(len(tri), 1), np.full(len(elements), 1)],
                },
                field_data={"root": np.array([1, 2]), "body": np.array([2, 3])},
            )
            meshio.write(path, mesh, file_format="gmsh22", binary=False)
        else:  # gmsh itself, Gmsh 4.1 binary (its native Tet10 order)
            write_gmsh41(path, nodes, elements, tri)
    elif suffix == ".inp":
        meshio.write(path, meshio.Mesh(nodes, [(cell, elements)], point_sets={"root": root}))
    elif suffix in (".bdf", ".nas"):
        meshio.write(
            path, meshio.Mesh(np.round(nodes, 9), [(cell, elements)]), file_format="nastran"
        )
        # an RBE2 spider on the root face (grid ids are meshio's: index + 1), continuation lines
        grids = [str(i + 1) for i in root]
        fields = ["RBE2", "101", str(len(nodes) + 1), "123456"] + grids
        lines, row = [], fields[:9]
        rest = fields[9:]
        lines.append("".join(f"{f:<8}" for f in row) + "+")
        while rest:
            row, rest = rest[:8], rest[8:]
            lines.append("+       " + "".join(f"{f:<8}" for f in row) + ("+" if rest else ""))
        # the spider's independent grid: a GRID of its own at the face's centre
        lines.append(f"GRID,{len(nodes) + 1},,0.,0.1,0.05")
        # meshio names its 10-node tetrahedron "CTETRA_", which no Nastran reads: CTETRA it is
        text = path.read_text().replace("CTETRA_ ", "CTETRA  ")
        text = text.replace("ENDDATA", "\n".join(lines) + "\nENDDATA")
        path.write_text(text)
    elif suffix == ".vtu":
        meshio.write(path, meshio.Mesh(nodes, [(cell, elements)]))


def write_gmsh41(path: Path, nodes, elements, tri):
    import gmsh

    tet10 = elements.shape[1] == 10
    start_gmsh(gmsh)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("box")
        vol, surf = gmsh.model.addDiscreteEntity(3), gmsh.model.addDiscreteEntity(2)
        gmsh.model.mesh.addNodes(3, vol, list(range(1, len(nodes) + 1)), nodes.ravel().tolist())
        order = GMSH_NATIVE_TET10 if tet10 else [0, 1, 2, 3]
        gmsh.model.mesh.addElementsByType(
            vol, 11 if tet10 else 4, [], (elements[:, order] + 1).ravel().tolist()
        )
        gmsh.model.mesh.addElementsByType(surf, 9 if tet10 else 2, [], (tri + 1).ravel().tolist())
        gmsh.model.addPhysicalGroup(2, [surf], name="root")
        gmsh.model.addPhysicalGroup(3, [vol], name="body")
        gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
        gmsh.option.setNumber("Mesh.Binary", 1)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()


ROUND_TRIP = ["box_22.msh", "box_41.msh", "box.inp", "box.bdf", "box.vtu"]
SET_NAME = {".msh": "root", ".inp": "root", ".bdf": "rbe2_101", ".vtu": "root"}


@pytest.mark.parametrize("kind", ["tet4", "tet10"])
@pytest.mark.parametrize("name", ROUND_TRIP)
def test_format_round_trip(tmp_path, kind, name):
    nodes, elements = distorted_box(kind)
    root = face_nodes(nodes, 0, 0.0)
    path = tmp_path / name
    write_format(path, nodes, elements, kind, root)
    argv = ["--input", path, "--out", tmp_path / "m.npz"]
    if path.suffix == ".vtu":
        # no named sets in VTK: a cylinder selector 1 mm long at x = 0 whose wide tolerance
        # takes every surface node within 0.5 mm of the plane, i.e. the root face
        part = tmp_path / "parts.toml"
        part.write_text(
            '[box.selectors.root]\nshape = "cylinder"\n'
            'centre = { value = [0, 100, 50], unit = "mm" }\n'
            'axis = { value = [1, 0, 0], unit = "1" }\n'
            'radius = { value = 1000, unit = "mm" }\n'
            'tolerance = { value = 1000, unit = "mm" }\n'
            'length = { value = 1, unit = "mm" }\n'
        )
        argv += ["--part", "box", "--parts", part]
    assert run_mesh(*argv) == 0
    art = read_npz(tmp_path / "m.npz")
    assert str(art["element_type"]) == kind
    tol = 1e-9 if path.suffix != ".bdf" else 1e-8  # Nastran fields hold ~9 digits
    np.testing.assert_allclose(art["nodes"], nodes, atol=tol)
    np.testing.assert_array_equal(art["elements"], elements)  # same node order, no flips
    assert float(art["volume"]) == pytest.approx(0.3 * 0.2 * 0.1, rel=1e-9)
    name_ = SET_NAME[path.suffix]
    assert list(art["interface_names"]) == [name_]
    np.testing.assert_array_equal(art[f"interface.{name_}"], root)
    # the surface: outward triangles whose areas sum to the box's (0.22 m^2)
    tri = art["surface_triangles"]
    x = art["nodes"][tri[:, :3]]
    area = 0.5 * np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0])
    assert np.linalg.norm(area, axis=1).sum() == pytest.approx(2 * (0.06 + 0.03 + 0.02), rel=1e-9)
    centroid = x.mean(axis=1) - np.array([0.15, 0.1, 0.05])
    assert np.all(np.einsum("ij,ij->i", area, centroid) > 0)  # every normal points out
    assert tri.shape[1] == (6 if kind == "tet10" else 3)
    np.testing.assert_array_equal(art["surface_nodes"], np.unique(tri))


def test_inside_out_elements_are_flipped(tmp_path):
    nodes, elements = distorted_box("tet10")
    inside_out = elements.copy()
    inside_out[::2] = elements[::2][:, quality.FLIP[10]]
    meshio.write(tmp_path / "b.vtu", meshio.Mesh(nodes, [("tetra10", inside_out)]))
    assert run_mesh("--input", tmp_path / "b.vtu", "--out", tmp_path / "m.npz") == 0
    art = read_npz(tmp_path / "m.npz")
    assert np.all(quality.corner_volumes(art["nodes"], art["elements"]) > 0)
    np.testing.assert_array_equal(np.sort(art["elements"], axis=1), np.sort(elements, axis=1))
    assert float(art["volume"]) == pytest.approx(0.006, rel=1e-9)


def test_permuted_tet10_order_is_caught(tmp_path, capsys):
    """Mid nodes in gmsh's native order (23 and 13 swapped) written as VTK order: refused."""
    nodes, elements = distorted_box("tet10")
    meshio.write(
        tmp_path / "p.vtu", meshio.Mesh(nodes, [("tetra10", elements[:, GMSH_NATIVE_TET10])])
    )
    assert_refused(
        capsys, tmp_path, ["--input", tmp_path / "p.vtu"], "p.vtu", "elements[", "mid-edge"
    )


def test_midpoint_check_accepts_curved_and_rejects_every_other_order():
    nodes, elements = distorted_box("tet10")
    assert quality.midnode_order_ok(nodes, elements).all()
    # each of the 719 other orders of the six mid nodes fails in some element
    import itertools

    for perm in itertools.permutations(range(6)):
        if perm == tuple(range(6)):
            continue
        order = np.r_[0:4, 4 + np.array(perm)]
        assert not quality.midnode_order_ok(nodes, elements[:, order]).all(), perm


# ---------------------------------------------------------------------------------------------
# STL rigid parts: mass properties against formulas


def test_stl_box_mass_properties(tmp_path):
    a, b, c = 0.3, 0.2, 0.1
    box = trimesh.creation.box(extents=[a * 1e3, b * 1e3, c * 1e3])  # in mm
    box.apply_translation([100.0, -50.0, 20.0])
    box.export(tmp_path / "box.stl")
    stl = ["--input", tmp_path / "box.stl", "--units", "mm"]
    assert run_mesh(*stl, "--density", STEEL, "--out", tmp_path / "box.npz") == 0
    art = read_npz(tmp_path / "box.npz")
    m = STEEL * a * b * c
    assert float(art["mass"]) == pytest.approx(m, rel=1e-12)
    np.testing.assert_allclose(art["centre_of_mass"], [0.1, -0.05, 0.02], atol=1e-12)
    expected = m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    np.testing.assert_allclose(art["inertia"], expected, rtol=1e-10, atol=1e-14 * m)


def test_stl_cylinder_mass_properties(tmp_path):
    """An N-sided prism: exact against the polygon's formulas; against the circle's within the
    tessellation bound alpha^2/6 for the mass and alpha^2/3 for the axial inertia (alpha = 2 pi/N:
    sin(a)/a >= 1 - a^2/6; sin(a)(2 + cos a)/(3a) >= 1 - a^2/3)."""
    r, h, n = 0.05, 0.2, 128
    cyl = trimesh.creation.cylinder(radius=r, height=h, sections=n)
    cyl.export(tmp_path / "cyl.stl")
    assert (
        run_mesh("--input", tmp_path / "cyl.stl", "--density", STEEL, "--out", tmp_path / "cyl.npz")
        == 0
    )
    art = read_npz(tmp_path / "cyl.npz")
    alpha = 2 * math.pi / n
    area = n / 2 * r * r * math.sin(alpha)  # regular N-gon, circumradius r
    polar = n * r**4 * math.sin(alpha) * (2 + math.cos(alpha)) / 12
    m = STEEL * area * h
    i_axial, i_diam = STEEL * h * polar, m * (polar / (2 * area) + h * h / 12)
    # STL stores 32-bit floats: coordinates carry a relative rounding of 6e-8
    assert float(art["mass"]) == pytest.approx(m, rel=1e-6)
    np.testing.assert_allclose(np.diag(art["inertia"]), [i_diam, i_diam, i_axial], rtol=1e-6)
    np.testing.assert_allclose(art["centre_of_mass"], 0, atol=1e-8)
    m_circle = STEEL * math.pi * r * r * h
    assert abs(float(art["mass"]) / m_circle - 1) <= alpha**2 / 6
    assert abs(art["inertia"][2, 2] / (0.5 * m_circle * r * r) - 1) <= alpha**2 / 3


# ---------------------------------------------------------------------------------------------
# bad input: exit 2, one line naming file and field, nothing written


def test_open_stl_refused(tmp_path, capsys):
    box = trimesh.creation.box(extents=[0.1, 0.1, 0.1])
    box.update_faces(np.arange(len(box.faces)) != 0)
    box.export(tmp_path / "open.stl")
    assert_refused(
        capsys,
        tmp_path,
        ["--input", tmp_path / "open.stl", "--density", 7850],
        "open.stl",
        "surface",
        "watertight",
    )


def test_tangled_element_refused(tmp_path, capsys):
    nodes, elements = distorted_box("tet4", 2, 2, 2)
    centre = np.argmin(np.linalg.norm(nodes - [0.15, 0.1, 0.05], axis=1))
    nodes[centre] += [0.2, 0, 0]  # through its neighbours: elements fold over
    meshio.write(tmp_path / "t.vtu", meshio.Mesh(nodes, [("tetra", elements)]))
    assert_refused(
        capsys, tmp_path, ["--input", tmp_path / "t.vtu"], "t.vtu", "elements", "inverted"
    )


def test_inverted_curved_tet10_refused(tmp_path, capsys):
    """A mid node pulled 0.2 L towards a corner and 0.15 L sideways: still nearest its own edge
    (within the quarter-chord tolerance) but det J < 0 near the corner."""
    nodes, elements = distorted_box("tet10")
    e = elements[0]
    a, b = nodes[e[0]], nodes[e[1]]
    length = np.linalg.norm(b - a)
    t = (b - a) / length
    side = np.cross(t, [0, 0, 1.0]) if abs(t[2]) < 0.9 else np.cross(t, [1.0, 0, 0])
    side /= np.linalg.norm(side)
    assert quality.tet10_jacobians_at_nodes(nodes, elements).min() > 0  # valid before
    best = None
    for s in (side, -side, np.cross(t, side), -np.cross(t, side)):
        trial = nodes.copy()
        trial[e[4]] += length * (-0.2 * t + 0.15 * s)
        det = quality.tet10_jacobians_at_nodes(trial, elements).min()
        if quality.midnode_order_ok(trial, elements).all() and (best is None or det < best[0]):
            best = (det, trial)
    assert best is not None and best[0] < 0
    meshio.write(tmp_path / "c.vtu", meshio.Mesh(best[1], [("tetra10", elements)]))
    assert_refused(
        capsys, tmp_path, ["--input", tmp_path / "c.vtu"], "c.vtu", "elements[", "Jacobian"
    )


def test_flat_element_refused(tmp_path, capsys):
    nodes = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]])
    meshio.write(tmp_path / "f.vtu", meshio.Mesh(nodes, [("tetra", np.array([[0, 1, 2, 3]]))]))
    assert_refused(
        capsys, tmp_path, ["--input", tmp_path / "f.vtu"], "f.vtu", "elements[0]", "flat"
    )


def test_mm_mesh_without_units_refused(tmp_path, capsys):
    nodes, elements = distorted_box("tet4")
    meshio.write(tmp_path / "mm.vtu", meshio.Mesh(nodes * 1e3, [("tetra", elements)]))
    assert_refused(
        capsys, tmp_path, ["--input", tmp_path / "mm.vtu"], "mm.vtu", "--units", "millimetres"
    )
    # with --units mm it imports, in metres
    assert (
        run_mesh("--input", tmp_path / "mm.vtu", "--units", "mm", "--out", tmp_path / "m.npz") == 0
    )
    np.testing.assert_allclose(read_npz(tmp_path / "m.npz")["nodes"], nodes, atol=1e-12)


def test_unknown_format_refused(tmp_path, capsys):
    (tmp_path / "part.xyz").write_text("1 2 3\n")
    assert_refused(
        capsys, tmp_path, ["--input", tmp_path / "part.xyz"], "part.xyz", "format", ".msh"
    )


def test_empty_interface_refused(tmp_path, capsys):
    nodes, elements = distorted_box("tet4")
    meshio.write(tmp_path / "b.vtu", meshio.Mesh(nodes, [("tetra", elements)]))
    part = tmp_path / "parts.toml"
    part.write_text(
        '[box.selectors.far]\nshape = "sphere"\n'
        'centre = { value = [5, 5, 5], unit = "m" }\n'
        'radius = { value = 10, unit = "mm" }\n'
    )
    assert_refused(
        capsys,
        tmp_path,
        ["--input", tmp_path / "b.vtu", "--part", "box", "--parts", part],
        "b.vtu",
        "interface.far",
        "no nodes",
    )


def test_two_pieces_refused(tmp_path, capsys):
    nodes, elements = distorted_box("tet4")
    both = np.vstack([nodes, nodes + [1.0, 0, 0]])
    meshio.write(
        tmp_path / "two.vtu",
        meshio.Mesh(both, [("tetra", np.vstack([elements, elements + len(nodes)]))]),
    )
    assert_refused(
        capsys,
        tmp_path,
        ["--input", tmp_path / "two.vtu"],
        "two.vtu",
        "elements",
        "2 separate bodies",
    )


def test_two_piece_stl_refused(tmp_path, capsys):
    a = trimesh.creation.box(extents=[0.1, 0.1, 0.1])
    b = a.copy()
    b.apply_translation([1, 0, 0])
    trimesh.util.concatenate([a, b]).export(tmp_path / "two.stl")
    assert_refused(
        capsys,
        tmp_path,
        ["--input", tmp_path / "two.stl", "--density", 7850],
        "two.stl",
        "surface",
        "2 separate bodies",
    )


# ---------------------------------------------------------------------------------------------
# STL as a flexible part: tetrahedralised by gmsh


def test_flexible_stl_is_tetrahedralised(tmp_path):
    box = trimesh.creation.box(extents=[60.0, 40.0, 20.0])  # mm
    box.export(tmp_path / "box.stl")
    stl = ["--input", tmp_path / "box.stl", "--units", "mm"]
    assert run_mesh(*stl, "--flexible", "--size", 10, "--out", tmp_path / "m.npz") == 0
    art = read_npz(tmp_path / "m.npz")
    assert str(art["element_type"]) == "tet10"
    assert float(art["volume"]) == pytest.approx(60e-3 * 40e-3 * 20e-3, rel=1e-9)
    np.testing.assert_allclose(np.ptp(art["nodes"], axis=0), [0.06, 0.04, 0.02], atol=1e-12)


# ---------------------------------------------------------------------------------------------
# the shipped arm

# The shipped arm's node budget: its mesh feeds the reduction, the stress recovery at every
# surface node and the static cases of the default run, which must stay under 3 minutes on
# 2 cores from an empty build (docs/benchmarks.md); the flexible body's solve does not grow with
# the nodes (its FFRF terms go with the modes' count). Chosen: 60 000, above the aluminium arm's
# 55 657 (25 Dec 2026: 12.5 mm bulk, 1.25 mm hot spots; a 15 mm bulk within 45 000 read jounce-3g,
# its binding case, 8.3 % low, docs/validation.md).
NODE_BUDGET = 60_000


@pytest.fixture(scope="module")
def arm(tmp_path_factory):
    out = tmp_path_factory.mktemp("arm") / "lower_arm.npz"
    assert run_mesh("--input", ARM, "--out", out) == 0
    return read_npz(out)


def test_shipped_arm_imports(arm):
    """One Tet10 body within the node budget (refined at its hot spots only: NODE_BUDGET) whose volume is the generated solid's (meshes/parts.toml ``cad_volume``, OpenCASCADE's
    volume of the CAD solid, written with the mesh by ``make meshes``) within 1 % (measured 24 Dec
    2026: the H-plate arm's Tet10 0.60 % more, an I-section's 0.66 %), its interfaces in the
    contract's order with the front bushing (the floating frame) first."""
    assert str(arm["element_type"]) == "tet10"
    assert len(arm["nodes"]) <= NODE_BUDGET
    cad = Params.load(PARTS).quantity("lower_arm.cad_volume", "m^3", positive=True)
    assert float(arm["volume"]) == pytest.approx(cad, rel=0.01)
    names = list(arm["interface_names"])
    assert names == ["front_bushing", "rear_bushing", "ball_joint", "damper_mount", "bumpstop_pad"]
    surface = set(arm["surface_nodes"].tolist())
    for n in names:
        assert len(arm[f"interface.{n}"]) > 20 and set(arm[f"interface.{n}"]) <= surface


def test_h_plate_variant_is_the_arm_shipped_until_24_december(tmp_path):
    """meshes/lower_arm_h_plate.msh is the 12.44 kg H-plate arm whose rows the variant's run
    (models/runs/h-plate-arm.toml) reproduces: its 41 493 nodes and 1585.3 cm^3 of Tet10 (12.44 kg
    in steel), as docs/validation.md "The shipped arm" measured them on the mesh shipped then."""
    assert run_mesh("--input", H_PLATE, "--out", tmp_path / "h.npz") == 0
    h = read_npz(tmp_path / "h.npz")
    assert len(h["nodes"]) == 41_493 and len(h["elements"]) == 21_882
    assert float(h["volume"]) * STEEL == pytest.approx(12.44, abs=0.01)


def test_shipped_arm_bores_on_their_hardpoints(arm):
    """The bushing bores' nodes lie on the pivot axis's cylinder and the ball-joint seat's on a
    vertical cylinder through the ball joint (models/mpv.toml hardpoints, bore sizes in
    meshes/lower_arm.toml)."""
    hp = Params.load(ROOT / "models" / "mpv.toml").section("hardpoints.lower_arm")
    geo = Params.load(ARM_GEOMETRY)
    front, rear = hp.quantity("front_pivot", "m"), hp.quantity("rear_pivot", "m")
    axis = (front - rear) / np.linalg.norm(front - rear)
    x = arm["nodes"]
    for name, centre, ax in (
        ("front_bushing", front, axis),
        ("rear_bushing", rear, axis),
        ("ball_joint", hp.quantity("ball_joint", "m"), np.array([0, 0, 1.0])),
    ):
        rel = x[arm[f"interface.{name}"]] - centre
        radial = np.linalg.norm(rel - np.outer(rel @ ax, ax), axis=1)
        bore = geo.quantity(f"{name}.bore", "m") / 2
        np.testing.assert_allclose(radial, bore, atol=2e-5)  # on the CAD cylinder (20 um)
    pad = x[arm["interface.bumpstop_pad"]]
    np.testing.assert_allclose(pad[:, 2], hp.quantity("bumpstop_pad", "m")[2], atol=1e-9)


def test_shape_quality_of_known_tetrahedra():
    """6 sqrt(2) V / L_max^3: 1 for a regular tetrahedron (of any size); for the corner of a unit
    cube (V = 1/6, L_max = sqrt 2) 1/2; 0 for a flat one."""
    regular = np.array([[1, 1, 1], [-1, 1, -1], [1, -1, -1], [-1, -1, 1]], dtype=float) * 0.003
    corner = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    flat = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    nodes = np.vstack([regular, corner, flat])
    q = quality.shape_quality(nodes, np.arange(12).reshape(3, 4))
    np.testing.assert_allclose(q, [1.0, 0.5, 0.0], atol=1e-12)


def test_shipped_arm_has_no_bad_slivers(arm):
    """The generator's mesh (MeshAdapt surfaces + Netgen optimisation) keeps every corner tet's
    shape quality at 0.004 or more and at most 0.5 % of its elements below the sliver threshold
    0.05. (The 5.66 kg arm reached 0.029 and 3 elements; the 12.44 kg H-plate arm's 89, min
    0.0044, sit on the micro-faces where the damper boss's pedestal meets its end faces:
    docs/validation.md, not yet repaired.)"""
    q = quality.shape_quality(arm["nodes"], arm["elements"])
    assert q.min() >= 0.004, q.min()
    assert np.sum(q < quality.SLIVER_QUALITY) <= 0.005 * len(q)


def test_cylinder_selector_matches_physical_group(tmp_path, arm):
    """A cylinder selector round the front bore (its diameter and the eye's length from the
    shipped arm's geometry file, the length 2 mm over) picks the same nodes as the physical
    group."""
    hp = Params.load(ROOT / "models" / "mpv.toml").section("hardpoints.lower_arm")
    front, rear = hp.quantity("front_pivot", "m"), hp.quantity("rear_pivot", "m")
    axis = (front - rear) / np.linalg.norm(front - rear)
    eye = Params.load(ARM_GEOMETRY).section("front_bushing")
    radius, length = eye.quantity("bore", "m") * 1e3 / 2, eye.quantity("length", "m") * 1e3 + 2
    part = tmp_path / "parts.toml"
    part.write_text(
        f'[arm]\ninterfaces = "bore"\n[arm.selectors.bore]\nshape = "cylinder"\n'
        f'centre = {{ value = {front.tolist()}, unit = "m" }}\n'
        f'axis = {{ value = {axis.tolist()}, unit = "1" }}\n'
        f'radius = {{ value = {radius!r}, unit = "mm" }}\n'
        'tolerance = { value = 0.05, unit = "mm" }\n'
        f'length = {{ value = {length!r}, unit = "mm" }}\n'
    )
    assert (
        run_mesh("--input", ARM, "--part", "arm", "--parts", part, "--out", tmp_path / "m.npz") == 0
    )
    art = read_npz(tmp_path / "m.npz")
    assert list(art["interface_names"]) == ["bore"]
    np.testing.assert_array_equal(art["interface.bore"], arm["interface.front_bushing"])


@pytest.mark.parametrize("name", ["hub", "upper_arm", "tie_rod"])
def test_shipped_rigid_parts_weigh_table_2(tmp_path, name):
    """Each rigid STL with its density from meshes/parts.toml weighs its mass in the paper's
    Table 2 (0.1 %; the values written here from the paper, not read from the generated file
    whose density was derived from them); its centre of mass lies between its hardpoints and
    the inertia is positive definite."""
    out = tmp_path / f"{name}.npz"
    assert (
        run_mesh(
            "--input",
            ROOT / "meshes" / f"{name}.stl",
            "--part",
            name,
            "--parts",
            PARTS,
            "--out",
            out,
        )
        == 0
    )
    art = read_npz(out)
    assert float(art["mass"]) == pytest.approx(TABLE_2_MASS[name], rel=1e-3)
    hp = Params.load(ROOT / "models" / "mpv.toml").section(f"hardpoints.{name}")
    points = np.array([hp.quantity(k, "m") for k in hp.keys()])
    lo, hi = points.min(axis=0) - 0.06, points.max(axis=0) + 0.06
    assert np.all(art["centre_of_mass"] > lo) and np.all(art["centre_of_mass"] < hi)
    assert np.all(np.linalg.eigvalsh(art["inertia"]) > 0)

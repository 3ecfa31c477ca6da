"""Generate the shipped geometry: the forged lower control arm (Tet10 .msh + STL) and rigid parts.

Run ``python -m meshes.generate`` (``make meshes``); ``--size MM --out FILE.msh`` writes a finer or
coarser arm mesh for benchmarks. gmsh's OpenCASCADE kernel builds the solids headless
(:mod:`meshes.arm`, :mod:`meshes.rigid_parts`); one thread (``General.NumThreads=1``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from meshes.arm import build_arm, interface_surfaces
from meshes.arm_checks import check_arm_geometry, family, spot_balls, spot_sizes
from meshes.fillets import SKIPPED_SEAMS
from meshes.i_section import build_i_section_arm
from meshes.refine import set_hot_spot_field, thin_walls
from meshes.rigid_parts import write_rigid_parts
from models.config import schemas
from models.config.params import Params
from models.runtime.errors import InputError
from models.runtime.gmsh_start import start_gmsh
from models.vehicle.corner_layout import ARM_INTERFACES, RIGID_PARTS

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
VEHICLE = ROOT / "models" / "mpv.toml"
ARM_PARAMS = HERE / "lower_arm.toml"
PARTS = HERE / "parts.toml"
RIGID_PARAMS = HERE / "rigid_parts.toml"

# Physical-group order of the arm's interfaces: the FIRST becomes the flexible body's floating
# frame (models/vehicle/corner_layout.py). The front bushing eye is the natural reference: it is fixed to the body.
INTERFACE_ORDER = ARM_INTERFACES


def generate_arm(
    out_msh: Path,
    out_stl: Path | None,
    size: float | None = None,
    vehicle_file: Path = VEHICLE,
    arm_file: Path = ARM_PARAMS,
    refine: bool = True,
) -> dict:
    """The arm from the hardpoints of ``vehicle_file`` and the sections of ``arm_file``.

    ``size`` (m) overrides the global element size; the hot spots' size stays the fraction
    ``refinement.size_ratio`` of it (``refine=False``: one size everywhere); both within the
    bounds of ``meshes/size_bounds.toml`` (:mod:`meshes.arm_checks`), else an InputError.
    """
    import gmsh

    vehicle = Params.load(vehicle_file, schemas.VEHICLE)
    arm = Params.load(arm_file, schemas.LOWER_ARM_GEOMETRY)
    h, _ = check_arm_geometry(arm, size)  # the sizes within their bounds, before gmsh
    spots = np.atleast_2d(arm.quantity("refinement.spots", "m"))
    start_gmsh(gmsh)  # not interruptible, SIGPIPE kept ignored (models/runtime/gmsh_start)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("lower_arm")
        build = build_i_section_arm if family(arm) == "i_section" else build_arm
        body, frame, features = build(gmsh, vehicle, arm)
        faces = interface_surfaces(gmsh, body, features)
        for name in INTERFACE_ORDER:
            gmsh.model.addPhysicalGroup(2, faces[name], name=name)
        gmsh.model.addPhysicalGroup(3, [body], name="lower_arm")
        mass_props = {"volume": gmsh.model.occ.getMass(3, body)}
        # each spot's size (refinement.spot_size_ratios, else the one size_ratio)
        h_spot = spot_sizes(arm, h, len(spots)) if refine else h
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.MeshSizeMin", min(h / 4, float(np.min(h_spot))))
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        # the curves' node spacing integrates the size field to a relative 1e-6 (gmsh's default
        # 1e-9 took 25 of the shipped arm's 48 s of generation: the hot spots' field, a distance
        # to sampled faces, is not smooth, and the adaptive quadrature refined it for ever;
        # measured 24 Dec 2026, docs/benchmarks.md: 1D meshing 31 -> 4.2 s of CPU)
        gmsh.option.setNumber("Mesh.LcIntegrationPrecision", 1e-6)
        if refine:  # fine elements on the hot spots' fillets only (meshes/refine.py)
            interface_faces = {t for tags in faces.values() for t in tags}
            mass_props.update(
                set_hot_spot_field(
                    gmsh,
                    body,
                    spots,
                    arm.quantity("refinement.radius", "m", positive=True),
                    h_spot,
                    h,
                    arm.quantity("refinement.grow", "m", positive=True),
                    interface_faces,
                    thin_walls(gmsh, body, arm, frame, features, faces, h),
                    spot_balls(arm, len(spots)),
                )
            )
        # MeshAdapt surfaces (1), not Frontal-Delaunay (6): on the narrow fillet strips (5 mm wide,
        # 38 mm long) Frontal-Delaunay fanned triangles along the strip (36 mm edges), and the
        # tetrahedra resting on them were slivers (corner-tet shape quality 0.0015) that no volume
        # optimiser can mend, their four corners being on the boundary. Measured at h = 9.5 mm:
        # min quality 0.0015 -> 0.013 (MeshAdapt) -> 0.029 (+ Netgen); elements below 0.05: 37 -> 3.
        gmsh.option.setNumber("Mesh.Algorithm", 1)
        gmsh.option.setNumber("Mesh.Algorithm3D", 1)
        gmsh.model.mesh.generate(3)
        gmsh.model.mesh.optimize("Netgen")  # on the linear mesh; deterministic with one thread
        gmsh.model.mesh.setOrder(2)
        # mesh.min_jacobian_ratio (optional, 0 if absent): also straighten the nearly folded
        ratio = arm.number("mesh.min_jacobian_ratio") if arm.has("mesh.min_jacobian_ratio") else 0.0
        # the bores' mid nodes stay on their cylinders where the element mends without them
        bores = [t for name in ("front_bushing", "rear_bushing", "ball_joint") for t in faces[name]]
        mass_props.update(straighten_inverted(gmsh, ratio, bores))
        out_msh.parent.mkdir(parents=True, exist_ok=True)
        gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
        gmsh.option.setNumber("Mesh.Binary", 1)
        gmsh.write(str(out_msh))
        if (
            out_stl is not None
        ):  # the arm's skin as linear triangles (for viewing, or as a rigid part)
            gmsh.model.mesh.setOrder(1)
            gmsh.model.removePhysicalGroups()
            skin = [abs(s) for _, s in gmsh.model.getBoundary([(3, body)], oriented=False)]
            gmsh.model.addPhysicalGroup(2, skin, name="skin")
            gmsh.write(str(out_stl))
        mass_props["frame_origin"] = frame.origin
        return mass_props
    finally:
        gmsh.finalize()


def straighten_inverted(gmsh, min_ratio: float = 0.0, keep_faces: list[int] = ()) -> dict:
    """Make every curved Tet10 valid by moving its mid-edge nodes back onto the chords.

    ``setOrder(2)`` puts the boundary mid nodes on the CAD surface; on the small fillets some
    elements then fold (a negative Jacobian at a node). gmsh's high-order optimisers untangle
    them but give a different mesh on each run (measured 24 Dec 2026 on an I-section arm:
    ``optimize("HighOrder")`` mended all 131 folded in 15 s, but two runs put 17 920 nodes up to
    46 um apart, with one thread and OMP_NUM_THREADS=1 too), so instead
    the mid nodes of each folded element go to their edges' midpoints (a straight-sided Tet10
    whose corners are valid is valid), repeated until none is folded. Deterministic; the price
    is a local chord error on those fillets, reported.

    ``min_ratio`` > 0 (``[mesh] min_jacobian_ratio`` of the geometry file) also straightens the
    nearly folded: det J at a node below that fraction of the straight element's. Measured on a
    3 mm web arm (h = 12.5 mm): the five highest nodes under the 3 g jounce, 1.7-3.8 GPa, each
    20-25 times its neighbours, were corners of curved Tet10 with det J there 0.1-3.6 % of the
    straight element's (an element spanning a 4 mm fillet); the stress recovered at a node has
    det J in the denominator of its gradients.

    ``keep_faces``: faces (the bores) whose mid nodes move only if their element is still folded
    with its other mid nodes straightened (``straighten_folded``'s ``keep``): an element that
    touches a bore along an edge and folds by the curvature of the eye's outer face or fillets
    is mended without taking the bore's node off its cylinder.
    """
    import numpy as np

    from models.fe.tet10 import GMSH_TO_VTK_TET10, straighten_folded, tet10_node_points

    tags, xyz, _ = gmsh.model.mesh.getNodes()
    original = xyz.reshape(-1, 3)
    _, enodes = gmsh.model.mesh.getElementsByType(11)
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    e = index[enodes.astype(np.int64)].reshape(-1, 10)[:, GMSH_TO_VTK_TET10]
    # folded = det J <= 0 at a node (the committed arm's criterion; reduce also checks its
    # integration points)
    keep = np.zeros(len(tags), bool)
    for face in keep_faces:
        on_face = gmsh.model.mesh.getNodes(2, face, includeBoundary=True)[0]
        keep[index[on_face.astype(np.int64)]] = True
    x, done = straighten_folded(
        original, e, points=tet10_node_points(), min_ratio=min_ratio, keep=keep
    )
    moved = np.any(x != original, axis=1)
    folded_first = int(done.sum())
    for i in np.flatnonzero(moved):
        gmsh.model.mesh.setNode(int(tags[i]), x[i].tolist(), [])
    shift = np.linalg.norm(x - original, axis=1)
    return {
        "folded_elements": int(folded_first),
        "straightened_nodes": int(moved.sum()),
        "max_chord_shift": float(shift.max()),
    }


def arm_material(arm: Params) -> str:
    """The arm's material: the geometry file's ``material`` (default steel), a name of
    models/materials.toml, else InputError naming the field."""
    name = arm.text("material") if arm.has("material") else "steel"
    known = [n for n, _ in Params.load(ROOT / "models" / "materials.toml").sections()]
    if name not in known:
        raise InputError(
            arm.file, "material", "a material of models/materials.toml: " + ", ".join(known), name
        )
    return name


def write_parts_file(
    path: Path, rigid: dict[str, dict], arm_volume: float, arm_material: str = "steel"
) -> None:
    """meshes/parts.toml: what ``durability mesh --part NAME`` needs for each shipped part
    (``arm_material``: the lower arm's name in models/materials.toml)."""
    lines = [
        "# Parts of the MPV corner for `durability mesh --part NAME` (densities of the rigid parts,",
        "# the lower arm's interface order). GENERATED by meshes/generate.py (`make meshes`) from",
        "# meshes/rigid_parts.toml and meshes/lower_arm.toml: edit those, not this file.",
        "",
        "[lower_arm]",
        'description = "forged front lower control arm, flexible (Tet10 meshes/lower_arm.msh)"',
        "# interface order: the first is the flexible body's floating frame (the front bushing eye)",
        f'interfaces = "{", ".join(INTERFACE_ORDER)}"',
        f'material = "{arm_material}"',
        f'cad_volume = {{ value = {arm_volume!r}, unit = "m^3", source = "OpenCASCADE volume of '
        'the generated solid" }',
    ]
    notes = {
        "hub": "effective density of the hub-with-wheel composite: Table 2 mass / STL volume",
        "upper_arm": "steel (models/materials.toml); the generator sized the {sized} for the "
        "Table 2 mass",
        "tie_rod": "steel (models/materials.toml); the generator sized the {sized} for the "
        "Table 2 mass",
    }
    for name in RIGID_PARTS:
        r = rigid[name]
        lines += [
            "",
            f"[{name}]",
            f'description = "rigid part, meshes/{name}.stl"',
            f'density = {{ value = {r["density"]!r}, unit = "kg/m^3", source = "'
            + notes[name].format(**r)
            + '" }',
            f'mass = {{ value = {r["mass"]!r}, unit = "kg", source = "paper Table 2" }}',
        ]
    path.write_text("\n".join(lines) + "\n")


def _report_arm(props: dict, path: Path) -> None:
    print(
        f"lower arm -> {path}: CAD volume {props['volume'] * 1e6:.1f} cm^3; "
        f"{props['folded_elements']} folded Tet10 straightened ({props['straightened_nodes']} "
        f"mid nodes moved onto chords, at most {props['max_chord_shift'] * 1e3:.2f} mm); "
        f"{len(SKIPPED_SEAMS)} short seams left unfilleted"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m meshes.generate", description=__doc__.splitlines()[0]
    )
    parser.add_argument(
        "--size", type=float, help="arm mesh size in mm (default: meshes/lower_arm.toml)"
    )
    parser.add_argument(
        "--out",
        type=Path,
        help="arm .msh to write (default: meshes/lower_arm.msh; "
        "with --out no STL or rigid parts are written)",
    )
    args = parser.parse_args(argv)
    size = args.size * 1e-3 if args.size is not None else None
    try:  # the geometry, the sizes and the material, before anything is built
        arm = Params.load(ARM_PARAMS, schemas.LOWER_ARM_GEOMETRY)
        check_arm_geometry(arm, size)
        material = arm_material(arm)
    except InputError as exc:
        print(f"python -m meshes.generate: error: {exc}", file=sys.stderr)
        return 2
    if args.out is not None:
        props = generate_arm(args.out, None, size)
        _report_arm(props, args.out)
        return 0
    props = generate_arm(HERE / "lower_arm.msh", HERE / "lower_arm.stl", size)
    _report_arm(props, HERE / "lower_arm.msh")
    steel = Params.load(ROOT / "models" / "materials.toml").quantity(
        "steel.rho", "kg/m^3", positive=True
    )
    rigid = write_rigid_parts(
        HERE,
        Params.load(VEHICLE, schemas.VEHICLE),
        Params.load(RIGID_PARAMS, schemas.RIGID_PARTS_GEOMETRY),
        steel,
    )
    write_parts_file(PARTS, rigid, props["volume"], material)
    for name, r in rigid.items():
        print(f"{name}: density {r['density']:.6g} kg/m^3 {r.get('sized', '')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

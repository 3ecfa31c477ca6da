"""``durability mesh``: a part's mesh or surface file -> the mesh artifact (SI units).

(contract) ``durability mesh --input FILE [--units m|mm] --out MESH.npz``

A volume mesh (.msh, .inp, .bdf/.nas/.dat (also gzipped), .vtu, .vtk; Tet4 or Tet10) becomes an FE part with its
surface and interface node sets; a surface STL becomes a rigid part (mass properties for the
density of ``--part`` in the parts file, or ``--density``), or with ``--flexible`` an FE part
tetrahedralised by gmsh. Interfaces come from the file's named sets and the part's geometric
selectors; ``interface_names`` keeps their order, the first being the flexible body's floating
frame.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from models.runtime.progress import say
from pipeline.artifacts import provenance, write_npz
from pipeline.checks import check_mesh_arrays, size_warnings
from stages.mesh_import import prepare, read_volume, rigid_part
from stages.mesh_import.interface_names import load_names, rename
from stages.mesh_import.quality import SLIVER_QUALITY, sliver_count
from stages.mesh_import.rigid import part_density
from stages.mesh_import.selectors import part_table
from stages.mesh_import.tetralise import tetralise_stl_mm

HELP = "import a part: FE volume mesh (Gmsh, Abaqus, Nastran, VTK) or STL -> mesh artifact"
ORDER = 10
DEFAULT_PARTS = Path("meshes/parts.toml")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--input",
        required=True,
        type=Path,
        help="mesh (.msh .inp .bdf .nas .vtu .vtk) or surface (.stl) file",
    )
    p.add_argument("--out", required=True, type=Path, help="mesh artifact to write (.npz)")
    p.add_argument(
        "--units",
        choices=("m", "mm"),
        default=None,
        help="length unit of the file (required when its size says mm)",
    )
    p.add_argument(
        "--part",
        default=None,
        help="part name in the parts file: density, interface selectors and order",
    )
    p.add_argument(
        "--parts", type=Path, default=DEFAULT_PARTS, help=f"parts file (default: {DEFAULT_PARTS})"
    )
    p.add_argument(
        "--names",
        type=Path,
        default=None,
        help='interface names file (TOML [interfaces] <set> = "<name>"), e.g. '
        "for a Nastran deck's rbe2_<EID> spiders",
    )
    p.add_argument(
        "--density",
        type=float,
        default=None,
        help="density of a rigid STL part in kg/m^3 (overrides the parts file)",
    )
    p.add_argument(
        "--flexible",
        action="store_true",
        help="STL: tetrahedralise it as a flexible FE part instead of a rigid one",
    )
    p.add_argument(
        "--size", type=float, default=6.0, help="STL --flexible: mesh size in mm (default 6)"
    )
    p.add_argument(
        "--order",
        type=int,
        choices=(1, 2),
        default=2,
        help="STL --flexible: element order, 1 = Tet4, 2 = Tet10 (default)",
    )


def run(args: argparse.Namespace) -> int:
    part = None if args.part is None else part_table(args.parts, args.part)
    inputs = {"input": args.input} | ({"parts": args.parts} if part is not None else {})
    options = {"units": args.units, "part": args.part}
    is_stl = args.input.suffix.lower() == ".stl"
    if is_stl and not args.flexible:
        density = part_density(args.input, args.density, part)
        arrays, summary = rigid_part(args.input, density, args.units)
        options["density"] = density
        write_npz(args.out, arrays, provenance("mesh", options, inputs))
        say(
            f"mesh: rigid part {args.input.name}: {float(arrays['mass']):.4g} kg, centre of mass "
            f"{arrays['centre_of_mass'].round(4).tolist()} m -> {args.out}"
        )
        for warning in size_warnings(arrays["vertices"], args.units, float(arrays["mass"])):
            say(f"mesh: warning: {args.input.name}: {warning}")
        return 0
    if is_stl:
        raw, units = tetralise_stl_mm(args.input, args.size, args.order, args.units)
        options |= {"flexible": True, "size_mm": args.size, "order": args.order}
    else:
        raw = read_volume(args.input)
        units = args.units
    if args.names is not None:
        raw = rename(raw, load_names(args.names), args.names)
        inputs["names"] = args.names
    arrays, summary = prepare(raw, args.input, units, part)
    check_mesh_arrays(arrays, args.input)  # e.g. overlapping interface sets: refused here
    write_npz(args.out, arrays, provenance("mesh", options, inputs))
    sets = ", ".join(f"{n} {len(arrays['interface.' + n])}" for n in arrays["interface_names"])
    scale_note = " (converted from mm)" if summary["length_scale"] != 1.0 else ""
    flip_note = f", {summary['flipped']} inside-out elements flipped" if summary["flipped"] else ""
    say(
        f"mesh: {summary['element_type']} {summary['nodes']} nodes, {summary['elements']} "
        f"elements, volume {float(arrays['volume']) * 1e6:.1f} cm^3{scale_note}{flip_note}; "
        f"interfaces (nodes): {sets or 'none'} -> {args.out}"
    )
    mass = (
        float(arrays["volume"]) * float(arrays["material.rho"])
        if "material.rho" in arrays
        else None
    )
    for warning in [*summary["warnings"], *size_warnings(arrays["nodes"], units, mass)]:
        say(f"mesh: warning: {args.input.name}: {warning}")
    if "material.E" in arrays:
        say(
            f"mesh: the file's material: E {float(arrays['material.E']) / 1e9:.4g} GPa, nu "
            f"{float(arrays['material.nu']):.4g}, rho {float(arrays['material.rho']):.5g} kg/m^3"
        )
    slivers = sliver_count(arrays["nodes"], arrays["elements"])
    if slivers:
        say(
            f"mesh: warning: {slivers} elements of shape quality below {SLIVER_QUALITY} "
            "(slivers: their nodes may show false stress hot spots)"
        )
    return 0

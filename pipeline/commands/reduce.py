"""``durability reduce``: a mesh artifact -> the flex artifact (Craig-Bampton body, stress modes).

(contract) ``durability reduce --mesh MESH.npz --material NAME --modes N --out FLEX.npz``
Every interface set of the mesh becomes an RBE2 interface; the first (the mesh's
``interface_names`` order, else alphabetical, or ``--frame``) is the floating frame.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from models.errors import InputError
from models.params import PACKAGE_DATA, Params
from models.schemas import MATERIALS
from models.progress import say
from pipeline.artifacts import atomic_path, provenance, read_npz, write_npz
from stages.reduce import reduce_body
from stages.reduce.assembly import Material
from stages.reduce.factor import SOLVERS
from stages.reduce.stress_modes import von_mises
from stages.report.render import render_surface_field

HELP = "Craig-Bampton reduction of a Tet4/Tet10 mesh with RBE2 interfaces and stress modes"
ORDER = 20
MESH_REQUIRED = ("nodes", "elements", "element_type", "surface_triangles", "surface_nodes")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--mesh", required=True, type=Path, help="mesh artifact (durability mesh)")
    p.add_argument("--material", required=True, help="material name in the materials file")
    p.add_argument("--modes", required=True, type=int, help="number of fixed-interface modes")
    p.add_argument("--out", required=True, type=Path, help="flex artifact to write (.npz)")
    p.add_argument("--materials", type=Path, default=PACKAGE_DATA / "materials.toml",
                   help="materials file (default: models/materials.toml)")
    p.add_argument("--frame", default=None,
                   help="interface to use as the floating frame (default: the first)")
    p.add_argument("--solver", choices=SOLVERS, default="auto",
                   help="factorisation of K_ii: pardiso (if installed), superlu; auto picks")
    p.add_argument("--render", type=Path, default=None,
                   help="also write a PNG of the surface coloured by the first mode's stress")


def load_material(path: Path, name: str) -> Material:
    """E, nu, rho of ``[name]`` in the materials file (unknown name -> InputError)."""
    params = Params.load(path, MATERIALS)
    if not params.has(name):
        raise InputError(path, name, f"a material table, one of {params.keys()}")
    sec = params.section(name)
    nu = sec.number("nu")
    if not 0.0 <= nu < 0.5:
        raise InputError(path, f"{name}.nu", "Poisson's ratio in [0, 0.5)", nu)
    return Material(E=sec.quantity("E", "Pa", positive=True), nu=nu,
                    rho=sec.quantity("rho", "kg/m^3", positive=True))


def run(args: argparse.Namespace) -> int:
    if args.modes < 1:
        raise InputError(None, "--modes", "an integer >= 1", args.modes)
    material = load_material(args.materials, args.material)
    mesh = read_npz(args.mesh, required=MESH_REQUIRED)
    if str(mesh["element_type"]) not in ("tet4", "tet10"):
        raise InputError(args.mesh, "element_type", "tet4 or tet10 (a volume mesh)",
                         str(mesh["element_type"]))
    try:
        flex = reduce_body(mesh, material, args.modes, frame=args.frame, solver=args.solver)
    except InputError as exc:   # name the mesh file in errors about its content
        raise InputError(exc.file or args.mesh, exc.field, exc.expected, exc.got) from None
    options = {"material": args.material, "modes": args.modes, "frame": args.frame,
               "solver": args.solver}
    inputs = {"mesh": args.mesh, "materials": args.materials}
    if args.render is not None:
        # the first fixed-interface mode, scaled to 1 mm peak displacement (readable units)
        first = int(flex["n_static_modes"])
        scale = 1e-3 / np.abs(flex["mode_basis"][:, first]).max()
        vm = von_mises(flex["stress_modes"][:, :, first], axis=1) * scale / 1e6
        with atomic_path(args.render) as tmp:
            render_surface_field(flex["nodes"], flex["surface_triangles"], vm, tmp,
                                 f"{args.mesh.stem}: fixed-interface mode 1, "
                                 f"{flex['fixed_interface_hz'][0]:.1f} Hz",
                                 "von Mises stress at 1 mm peak modal displacement (MPa)")
    write_npz(args.out, flex, provenance("reduce", options, inputs))
    say(f"reduce: wrote {args.out} (mass {float(flex['mass']):.4g} kg; fixed-interface "
        + ", ".join(f"{f:.1f}" for f in np.asarray(flex['fixed_interface_hz'])[:6]) + " Hz)")
    return 0

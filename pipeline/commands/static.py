"""``durability static``: the flex body's full FE model under loads at its interfaces.

(contract) ``durability static --flex FLEX.npz --fix NAME [--fix NAME]
--load NAME:FX,FY,FZ[,MX,MY,MZ] ... --out STATIC.npz``: forces in N and moments in N m about
the interface's reference point, body axes; the named interfaces clamped. Keys: ``nodes``,
``displacement`` (n, 3) m, ``stress`` (n, 6) Pa (xx yy zz yz xz xy), ``von_mises`` (n,) Pa,
``interface_motion.<name>`` (6,) (translation m, rotation rad of each interface's reference
point), ``reaction.<name>`` (6,) (force N, moment N m on the body at each clamped interface),
``load.<name>`` (6,) as given.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from models.errors import InputError
from models.progress import say
from pipeline.artifacts import provenance, read_npz, write_npz
from stages.reduce.factor import SOLVERS
from stages.static import parse_load, solve_static

HELP = "linear static FE solution of the flex body for loads at its interfaces"
ORDER = 25
FLEX_REQUIRED = ("nodes", "elements", "element_type", "interface_names", "material.E",
                 "material.nu", "stiffness_matrix.data", "stiffness_matrix.indices",
                 "stiffness_matrix.indptr")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--flex", required=True, type=Path, help="flex artifact (durability reduce)")
    p.add_argument("--fix", required=True, action="append", metavar="NAME",
                   help="interface to clamp (repeat for several)")
    p.add_argument("--load", action="append", default=[], metavar="NAME:FX,FY,FZ[,MX,MY,MZ]",
                   help="force (N) and moment (N m) at an interface's reference point, body axes")
    p.add_argument("--out", required=True, type=Path, help="static artifact to write (.npz)")
    p.add_argument("--solver", choices=SOLVERS, default="auto",
                   help="sparse Cholesky: pardiso (if installed), superlu; auto picks")


def run(args: argparse.Namespace) -> int:
    flex = read_npz(args.flex, required=FLEX_REQUIRED)
    loads: dict[str, np.ndarray] = {}
    for text in args.load:
        name, v = parse_load(text)
        if name in loads:
            raise InputError(None, "--load", "each interface loaded once", name)
        loads[name] = v
    if len(set(args.fix)) != len(args.fix):
        raise InputError(None, "--fix", "each interface named once", args.fix)
    try:
        res = solve_static(flex, args.fix, [loads], solver=args.solver)
    except InputError as exc:
        raise InputError(exc.file, exc.field, exc.expected + f" (in {args.flex})",
                         exc.got) from None
    out = {"nodes": np.asarray(flex["nodes"]), "displacement": res.displacement[0],
           "stress": res.stress[0], "von_mises": res.von_mises[0],
           "fixed": np.array(list(args.fix))}
    out.update({f"interface_motion.{n}": v[0] for n, v in res.interface_motion.items()})
    out.update({f"reaction.{n}": v[0] for n, v in res.reaction.items()})
    out.update({f"load.{n}": v for n, v in loads.items()})
    options = {"fix": list(args.fix), "load": list(args.load), "solver": args.solver}
    write_npz(args.out, out, provenance("static", options, {"flex": args.flex}))
    vm = res.von_mises[0]
    surf = np.asarray(flex["surface_nodes"]) if "surface_nodes" in flex else np.arange(len(vm))
    peak = int(surf[np.argmax(vm[surf])])
    say(f"static: wrote {args.out} (largest von Mises {vm[peak] / 1e6:.4g} MPa at node {peak}, "
        f"largest displacement {np.linalg.norm(res.displacement[0], axis=1).max() * 1e3:.4g} mm)")
    return 0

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

from models.config.params import Params
from models.fe.spd_factor import SOLVERS
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import provenance, read_npz, write_npz
from stages.static import parse_load, solve_static
from stages.static.jounce import jounce_case

HELP = "linear static FE solution of the flex body for loads at its interfaces"
ORDER = 25
FLEX_REQUIRED = (
    "nodes",
    "elements",
    "element_type",
    "interface_names",
    "material.E",
    "material.nu",
    "stiffness_matrix.data",
    "stiffness_matrix.indices",
    "stiffness_matrix.indptr",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--flex", required=True, type=Path, help="flex artifact (durability reduce)")
    p.add_argument(
        "--fix",
        required=True,
        action="append",
        metavar="NAME",
        help="interface to clamp (repeat for several)",
    )
    p.add_argument(
        "--load",
        action="append",
        default=[],
        metavar="NAME:FX,FY,FZ[,MX,MY,MZ]",
        help="force (N) and moment (N m) at an interface's reference point, body axes",
    )
    p.add_argument("--out", required=True, type=Path, help="static artifact to write (.npz)")
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default="auto",
        help="sparse Cholesky: pardiso (if installed), superlu; auto picks",
    )
    p.add_argument(
        "--jounce",
        type=float,
        metavar="G",
        help="instead of --load: the lower arm's jounce case of G times the corner's "
        "static tyre load (stages/static/jounce.py; needs --vehicle), and the ball "
        "joint's vertical stiffness with the --fix interfaces clamped",
    )
    p.add_argument("--vehicle", type=Path, help="vehicle file of the corner (--jounce)")


def surface_peak(flex: dict, von_mises: np.ndarray) -> tuple[int, float]:
    """The largest von Mises stress on the surface off the interfaces' patches (whose rigid
    RBE2 load introduction is not the part's stress), and its node."""
    surf = (
        np.asarray(flex["surface_nodes"]) if "surface_nodes" in flex else np.arange(len(von_mises))
    )
    names = [str(n) for n in np.atleast_1d(flex["interface_names"])]
    surf = np.setdiff1d(surf, np.concatenate([flex[f"interface.{n}"] for n in names]))
    node = int(surf[np.argmax(von_mises[surf])])
    return node, float(von_mises[node])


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
    cases = [loads]
    extra: dict[str, np.ndarray] = {}
    if args.jounce is not None:
        if loads or args.vehicle is None:
            raise InputError(None, "--jounce", "--vehicle FILE and no --load")
        if not (np.isfinite(args.jounce) and args.jounce > 0):
            raise InputError(
                None, "--jounce", "a positive multiple of the static load", args.jounce
            )
        case = jounce_case(Params.load(args.vehicle), args.jounce)
        loads = case.loads()
        cases = [loads, {"ball_joint": np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])}]
        extra = {
            "jounce.factor": np.array(args.jounce),
            "jounce.corner_load": np.array(case.corner_load),
            "jounce.tie_rod": np.array(case.tie_rod),
            "jounce.bar_torque": np.array(case.bar_torque),
        }
    try:
        res = solve_static(flex, args.fix, cases, solver=args.solver)
    except InputError as exc:
        raise InputError(
            exc.file, exc.field, exc.expected + f" (in {args.flex})", exc.got
        ) from None
    if args.jounce is not None:  # 1 N up at the ball joint: its stiffness (N/m)
        extra["ball_joint_stiffness"] = np.array(1.0 / res.interface_motion["ball_joint"][1][2])
        node, peak = surface_peak(flex, res.von_mises[0])
        extra["jounce.max_von_mises"], extra["jounce.max_von_mises_node"] = (
            np.array(peak),
            np.array(node),
        )
    out = {
        "nodes": np.asarray(flex["nodes"]),
        "displacement": res.displacement[0],
        "stress": res.stress[0],
        "von_mises": res.von_mises[0],
        "fixed": np.array(list(args.fix)),
    }
    out.update({f"interface_motion.{n}": v[0] for n, v in res.interface_motion.items()})
    out.update({f"reaction.{n}": v[0] for n, v in res.reaction.items()})
    out.update({f"load.{n}": v for n, v in loads.items()})
    out.update(extra)
    options = {
        "fix": list(args.fix),
        "load": list(args.load),
        "solver": args.solver,
        "jounce": args.jounce,
    }
    inputs = {"flex": args.flex} | ({"vehicle": args.vehicle} if args.vehicle else {})
    write_npz(args.out, out, provenance("static", options, inputs))
    peak, vm = surface_peak(flex, res.von_mises[0])
    say(
        f"static: wrote {args.out} (largest von Mises off the interfaces {vm / 1e6:.4g} MPa at "
        f"node {peak}, largest displacement "
        f"{np.linalg.norm(res.displacement[0], axis=1).max() * 1e3:.4g} mm"
        + (
            f", ball joint {float(extra['ball_joint_stiffness']) / 1e6:.3g} kN/mm"
            if "ball_joint_stiffness" in extra
            else ""
        )
        + ")"
    )
    return 0

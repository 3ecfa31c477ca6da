"""``durability place``: put a user's arm mesh into the vehicle's corner.

(contract) ``durability place --mesh MESH.npz --vehicle mpv|FILE --interface ARM=SET ...
[--transform none|best-fit] [--tolerance MM] [--overlay VEHICLE.toml] --out PLACED.npz``
maps each of the corner's arm interfaces (front_bushing, rear_bushing, ball_joint, damper_mount,
bumpstop_pad) to a mesh interface set, checks each interface point against its
``[hardpoints.lower_arm]`` point (exit 2 naming the interface and the distance), and writes the
mesh in the vehicle's axes with the corner's interface names; with ``--overlay`` it writes a
vehicle file whose lower-arm hardpoints are the placed interface points instead of refusing.
Beside PLACED.npz: ``PLACED.placement.json`` (transform and per-interface distances).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from models.config.params import Params
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import provenance, read_npz, write_bytes, write_json, write_npz
from pipeline.options.vehicle_file import vehicle_file
from stages.place import HARDPOINT_OF, TRANSFORMS, lower_arm_hardpoints, overlay_text, place_part

HELP = "place a user's arm mesh in the corner: interfaces -> lower-arm hardpoints (checked)"
ORDER = 15


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--mesh", required=True, type=Path, help="mesh artifact (durability mesh)")
    p.add_argument("--vehicle", required=True, help="vehicle name (models/<name>.toml) or file")
    p.add_argument(
        "--interface",
        action="append",
        default=[],
        metavar="ARM=SET",
        help="arm interface = mesh interface set (once for each of "
        + ", ".join(HARDPOINT_OF)
        + ")",
    )
    p.add_argument(
        "--transform",
        choices=TRANSFORMS,
        default="none",
        help="none: the mesh is in the vehicle's axes; best-fit: rigid motion of "
        "least squares onto the hardpoints",
    )
    p.add_argument(
        "--tolerance",
        type=float,
        default=1.0,
        help="largest distance interface point - hardpoint, mm (default 1)",
    )
    p.add_argument(
        "--overlay",
        type=Path,
        default=None,
        help="write this vehicle overlay (lower-arm hardpoints = placed points) "
        "instead of refusing a mismatch",
    )
    p.add_argument("--out", required=True, type=Path, help="placed mesh artifact (.npz)")


def run(args: argparse.Namespace) -> int:
    if not (args.tolerance > 0 and np.isfinite(args.tolerance)):
        raise InputError(None, "--tolerance", "a positive distance in mm", args.tolerance)
    mapping: dict[str, str] = {}
    for item in args.interface:
        arm, sep, name = item.partition("=")
        if not sep or not arm.strip() or not name.strip() or arm.strip() in mapping:
            raise InputError(None, "--interface", "ARM=SET, once per arm interface", item)
        mapping[arm.strip()] = name.strip()
    vfile = vehicle_file(args.vehicle)
    vehicle = Params.load(vfile)
    hardpoints = lower_arm_hardpoints(vehicle)
    mesh = read_npz(args.mesh, required=("nodes", "interface_names"))
    try:
        placed, report = place_part(
            mesh,
            mapping,
            hardpoints,
            args.transform,
            args.tolerance * 1e-3,
            args.overlay is not None,
        )
    except InputError as exc:  # name the mesh in errors about its interfaces
        raise InputError(exc.file or args.mesh, exc.field, exc.expected, exc.got) from None
    options = {
        "interface": sorted(args.interface),
        "transform": args.transform,
        "tolerance_mm": args.tolerance,
        "overlay": args.overlay is not None,
    }
    inputs = {"mesh": args.mesh, "vehicle": vfile}
    if args.overlay is not None:
        write_bytes(args.overlay, overlay_text(vfile.read_text(), report, args.mesh.name).encode())
    write_json(
        args.out.with_suffix(".placement.json"),
        {**provenance("place", options, inputs), "placement": report},
    )
    write_npz(args.out, placed, provenance("place", options, inputs))
    worst = max(report["interfaces"].items(), key=lambda kv: kv[1]["distance_m"])
    say(
        f"place: {args.mesh.name} -> {args.out} ({args.transform}); interface points to "
        f"hardpoints: rms {report['rms_residual_m'] * 1e3:.2f} mm, largest {worst[0]} "
        f"{worst[1]['distance_m'] * 1e3:.2f} mm"
        + (f"; overlay {args.overlay}" if args.overlay is not None else "")
    )
    return 0

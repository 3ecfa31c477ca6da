"""``durability simulate``: one load case through Exudyn, written as a sim artifact.

``durability simulate --vehicle saloon --model qvm|fvm --event NAME [--station rr|all]
[--duration S] [--step S] --out build/sim/saloon-fvm-kerb.npz``
"""

from __future__ import annotations

import argparse
from pathlib import Path

from models.config.params import PACKAGE_DATA, Params
from models.config.schemas import VEHICLE
from models.road.events import Event
from models.runtime.errors import InputError
from models.runtime.progress import say
from models.vehicle.corner_layout import RIGID_PARTS
from models.vehicle.mpv_vehicle import check_vehicle
from pipeline.artifacts import provenance, read_npz, write_npz
from pipeline.checks import bounded_int, check_corner_flex, finite, positive_float
from stages.simulate import simulate

HELP = "simulate a vehicle model over a road event (static equilibrium, then the event)"
ORDER = 30


def vehicle_file(name: str) -> Path:
    """``models/<name>.toml`` for a vehicle name, or the path of a vehicle file itself."""
    path = Path(name)
    if path.suffix == ".toml":
        return path
    path = PACKAGE_DATA / f"{name}.toml"
    if not path.exists() or not Params.load(path).has("kind"):
        known = sorted(f.stem for f in PACKAGE_DATA.glob("*.toml") if Params.load(f).has("kind"))
        raise InputError(None, "--vehicle", f"one of {', '.join(known)} or a .toml file", name)
    return path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vehicle", required=True, help="vehicle name (models/<name>.toml) or file")
    p.add_argument("--model", required=True, help="model of the vehicle, e.g. qvm or fvm")
    p.add_argument(
        "--event", required=True, help="road event name (models/events/<name>.toml) or file"
    )
    p.add_argument(
        "--station",
        default=None,
        help="wheel station the event is applied at (fl, fr, rl, rr), or 'all' for "
        "the whole vehicle (rear delayed by wheelbase/speed); default: the "
        "vehicle file's event_station",
    )
    p.add_argument(
        "--duration", type=positive_float("s"), default=None, help="s (default: the event's)"
    )
    p.add_argument(
        "--step",
        type=positive_float("s", 0.1),
        default=None,
        help="solver step and output period, s",
    )
    p.add_argument(
        "--seed",
        type=bounded_int(0, 2**63 - 1, "(a seed)"),
        default=0,
        help="seed of random road events (a non-negative integer)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help=f"run more than {MAX_STEPS:.0e} solver steps (a long event)",
    )
    p.add_argument(
        "--arm",
        choices=("flexible", "rigid"),
        default=None,
        help="detailed corner (mpv): the lower arm as a flexible FFRF body (default) "
        "or a rigid body of the same mass and inertia",
    )
    p.add_argument(
        "--flex",
        type=Path,
        default=None,
        help="detailed corner (mpv, required): the lower arm's flex artifact (durability reduce)",
    )
    p.add_argument(
        "--rigid",
        action="append",
        default=[],
        metavar="PART=FILE",
        help="detailed corner (mpv, required for each of "
        f"{', '.join(RIGID_PARTS)}): a rigid part's mesh artifact "
        "(durability mesh --part PART)",
    )
    p.add_argument("--out", required=True, type=Path, help="output .npz")


def _rigid_paths(values: list[str]) -> dict[str, Path]:
    """``--rigid PART=FILE`` options: exactly one artifact for each rigid part of the corner."""
    out: dict[str, Path] = {}
    for v in values:
        name, sep, file = v.partition("=")
        if not sep or name not in RIGID_PARTS or not file or name in out:
            raise InputError(
                None, "--rigid", f"PART=FILE, once for each of {', '.join(RIGID_PARTS)}", v
            )
        out[name] = Path(file)
    missing = [n for n in RIGID_PARTS if n not in out]
    if missing:
        raise InputError(
            None,
            "--rigid",
            f"PART=FILE for each of {', '.join(RIGID_PARTS)}",
            f"none for {', '.join(missing)}",
        )
    return out


def corner_inputs(
    vehicle: Params, arm: str | None, flex: Path | None, rigid: list[str]
) -> tuple[dict, dict[str, Path]]:
    """A corner vehicle's artifacts (every one named on the command line, none built here):
    the simulator's keyword options and the provenance inputs."""
    check_vehicle(vehicle)  # every field, before any artifact is read
    if flex is None:
        raise InputError(None, "--flex", "the lower arm's flex artifact (durability reduce)")
    part_paths = _rigid_paths(rigid)
    arrays = read_npz(flex, required=("nodes", "mode_basis", "mass_matrix.data", "interface_names"))
    check_corner_flex(arrays, flex, vehicle)  # before Exudyn sees it (no solver chatter)
    parts = {
        n: read_npz(p, required=("mass", "centre_of_mass", "inertia"))
        for n, p in part_paths.items()
    }
    inputs = {"flex": flex} | {f"part.{n}": p for n, p in part_paths.items()}
    return {"arm": arm or "flexible", "flex": arrays, "parts": parts}, inputs


# About 3 ms a step for the corner with the flexible arm (README, bench_corner): 2e6 steps are
# about 2 hours; a mistyped duration (1e9 s) would run for years without a word.
MAX_STEPS = 2_000_000


def check_cost(vehicle: Params, event: Event, args: argparse.Namespace) -> None:
    """Refuse a run of more than MAX_STEPS solver steps unless --force, with its cost."""
    step = (
        args.step if args.step is not None else vehicle.quantity("solver.step", "s", positive=True)
    )
    duration = args.duration if args.duration is not None else event.duration
    steps = duration / step
    if steps > MAX_STEPS and not args.force:
        raise InputError(
            None,
            "--duration",
            f"at most {MAX_STEPS:.0e} solver steps, or --force "
            f"(about {steps * 3e-3 / 3600:.3g} h at 3 ms a step)",
            f"{duration:g} s at {step:g} s = {steps:.3g} steps",
        )


def run(args: argparse.Namespace) -> int:
    vpath = vehicle_file(args.vehicle)
    vehicle = Params.load(vpath, VEHICLE)
    event = Event.load(args.event, seed=args.seed)
    if args.out.suffix != ".npz":
        raise InputError(None, "--out", "a path ending in .npz", str(args.out))
    check_cost(vehicle, event, args)
    info: dict = {}
    extra, inputs = {}, {}
    if vehicle.has("kind") and vehicle.text("kind") == "corner":
        extra, inputs = corner_inputs(vehicle, args.arm, args.flex, args.rigid)
    channels = simulate(
        vehicle,
        args.model,
        event,
        station=args.station,
        duration=args.duration,
        step=args.step,
        info=info,
        **extra,
    )
    for key, values in channels.items():  # a diverged solve is not a result
        finite(
            vpath,
            key,
            values,
            f"of the simulated channel: the solve of {event.name} diverged (try a smaller --step)",
        )
    options = {
        "vehicle": args.vehicle,
        "model": args.model,
        "event": args.event,
        "station": info["station"],
        "duration": info["duration"],
        "step": info["step"],
        "seed": args.seed,
    } | ({"arm": extra["arm"]} if extra else {})
    prov = provenance("simulate", options, {"vehicle": vpath, "event": event.file, **inputs})
    # the solve's wall times are printed below, never stored: an artifact depends on its inputs only
    prov["solver"] = info["solver"]  # Exudyn's compiled module and Newton's settings
    write_npz(args.out, channels, prov)
    say(
        f"simulate: {vpath.stem} {args.model} {event.name} at {info['station']}: "
        f"{info['steps']} steps of {info['step'] * 1e3:g} ms, static {info['static_seconds']:.3f} s, "
        f"dynamic {info['dynamic_seconds']:.3f} s -> {args.out}"
    )
    return 0

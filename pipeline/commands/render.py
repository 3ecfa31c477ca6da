"""``durability render``: a picture of a flex artifact, its first fixed-interface mode's stress.

``durability render --flex build/flex/lower_arm.npz --out build/flex/lower_arm.png``: the surface
coloured by the von Mises stress of the first fixed-interface mode at 1 mm peak modal
displacement (a readable scale). A report step of the plan, so that an edit of the renderer
reruns the picture and the report, never the reduction.
"""

from __future__ import annotations

import argparse

from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import atomic_path, read_npz
from pipeline.options.arguments import add_required_paths
from stages.report.render import mode_stress_at_1mm, render_surface_field

HELP = "picture of a flex artifact: its first fixed-interface mode's von Mises stress (PNG)"
ORDER = 75
FLEX_REQUIRED = (
    "nodes",
    "surface_triangles",
    "mode_basis",
    "stress_modes",
    "n_static_modes",
    "fixed_interface_hz",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_required_paths(p, flex="flex artifact (durability reduce)", out="picture to write (.png)")


def run(args: argparse.Namespace) -> int:
    if args.out.suffix != ".png":
        raise InputError(None, "--out", "a path ending in .png", str(args.out))
    flex = read_npz(args.flex, required=FLEX_REQUIRED)
    first = int(flex["n_static_modes"])
    if first >= flex["mode_basis"].shape[1] or len(flex["fixed_interface_hz"]) == 0:
        raise InputError(args.flex, "mode_basis", "at least one fixed-interface mode")
    vm = mode_stress_at_1mm(flex["mode_basis"], flex["stress_modes"], first)
    with atomic_path(args.out) as tmp:
        render_surface_field(
            flex["nodes"],
            flex["surface_triangles"],
            vm,
            tmp,
            f"{args.flex.stem}: fixed-interface mode 1, "
            f"{float(flex['fixed_interface_hz'][0]):.1f} Hz",
            "von Mises stress at 1 mm peak modal displacement (MPa)",
        )
    say(f"render: wrote {args.out}")
    return 0

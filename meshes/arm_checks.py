"""The generator's geometry file checked before gmsh starts: every size of the solid positive, the
element sizes within the bounds of ``meshes/size_bounds.toml``; the arm's family and its
packaging at the damper mount (:func:`damper_clearance`, a design loop's output).

A size the arm cannot be meshed at (larger than the part) or one that would take days (a few
micrometres) is refused as bad input (exit 2), not left to gmsh to fail or run for ever.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from models.config.params import Params
from models.config.schemas import LOWER_ARM_GEOMETRY
from models.runtime.errors import InputError

SIZE_BOUNDS = Path(__file__).resolve().parent / "size_bounds.toml"
_BOSSES = ("front_bushing", "rear_bushing", "ball_joint", "damper_mount", "bumpstop_pad")
# the I-section's lengths that default to another (meshes/i_section.py): the legs' height to the
# mount's, the rear leg's flange to the front leg's; the grooves' run-out and their distance from
# the pad's land (none if absent)
_OPTIONAL = (
    "leg_height",
    "rear_flange",
    "rear_flange_thickness",
    "groove_taper",
    "pad_groove_clearance",
    "rear_groove_taper",
    "bridge_groove_clearance",
    "mount_drop",
)
# the bosses' optional lengths: the damper bore's run past the boss's ends (meshes/i_section.py;
# 10 mm if absent), the damper mount's land round the boss
# (section.boss_clearance if absent)
# the pad land's own fillet where it meets the front leg (meshes/i_section.py; the boss
# fillet if absent)
_OPTIONAL_BOSS = (
    "damper_mount.overrun",
    "damper_mount.land_margin",
    "damper_mount.relief",
    "bumpstop_pad.land_fillet",
)
# every length each family's solid is built from (meshes/arm.py, meshes/i_section.py)
_SOLID = {
    "h_plate": [f"section.{k}" for k in LOWER_ARM_GEOMETRY["section"]],
    "i_section": [f"i_section.{k}" for k in LOWER_ARM_GEOMETRY["i_section"] if k not in _OPTIONAL]
    + ["section.boss_fillet", "section.boss_clearance"],
}


def family(arm: Params) -> str:
    """The geometry file's arm family: ``h_plate`` (the default, meshes/arm.py) or
    ``i_section`` (meshes/i_section.py)."""
    return arm.text("family") if arm.has("family") else "h_plate"


def section_height(arm: Params) -> float:
    """The arm's section height (m) where the damper boss stands: the H-plate's slab, the
    I-section's bridge and damper land (``i_section.height``; its legs may be taller,
    ``i_section.leg_height``)."""
    return arm.quantity(
        "section.thickness" if family(arm) == "h_plate" else "i_section.height", "m"
    )


def damper_clearance(vehicle: Params, arm: Params) -> float:
    """Packaging at the damper mount (m): the height of the damper boss's axis above the arm's
    plane (from the hardpoints) less the section's half-height there. The boss stands on a
    pedestal whose wall under the axis is this clearance (the shipped arm: 22.9 - 19 = 3.9 mm;
    a section face at or above the axis buries the damper's eye and leaves slivers OpenCASCADE
    cannot fillet, meshes/arm.py)."""
    from meshes.arm import ArmFrame  # gmsh-free, but keep this module's import light

    hp = vehicle.section("hardpoints.lower_arm")
    frame = ArmFrame(*(hp.quantity(k, "m") for k in ("front_pivot", "rear_pivot", "ball_joint")))
    return float(frame.local(hp.quantity("damper_mount", "m"))[2]) - section_height(arm) / 2


def _within(file, field: str, h: float, low: float, high: float | None, what: str) -> None:
    if not (h >= low and (high is None or h <= high)):
        span = f"{low * 1e3:g} to {high * 1e3:g} mm" if high is not None else f">= {low * 1e3:g} mm"
        raise InputError(
            file,
            field,
            f"{what} of {span} (bounds in {SIZE_BOUNDS.name}; the arm cannot be meshed "
            "beyond them, or not in hours)",
            f"{h * 1e3:g} mm",
        )


def check_arm_geometry(arm: Params, size: float | None = None) -> tuple[float, float]:
    """Check the geometry file ``arm`` (its keys, every length of the solid positive) and the
    element sizes: the bulk's (``size`` in m, or the file's ``mesh.size``) and the hot spots'
    (bulk x ``refinement.size_ratio``). Returns (bulk, hot-spot) size in m."""
    arm.check(LOWER_ARM_GEOMETRY)
    bosses = [f"{t}.{k}" for t in _BOSSES for k in LOWER_ARM_GEOMETRY[t]]
    for field in _SOLID[family(arm)] + [f for f in bosses if f not in _OPTIONAL_BOSS or arm.has(f)]:
        arm.quantity(field, "m", positive=True)
    for key in _OPTIONAL if family(arm) == "i_section" else ():
        if arm.has(f"i_section.{key}"):
            arm.quantity(f"i_section.{key}", "m", positive=True)
    for key in ("radius", "grow"):
        arm.quantity(f"refinement.{key}", "m", positive=True)
    if family(arm) == "i_section" and not arm.quantity("ball_joint.height", "m") <= arm.quantity(
        "i_section.height", "m"
    ):  # the I-section's seat is its hub's land, the section's height (meshes/i_section.py)
        raise InputError(
            arm.file, "ball_joint.height", "at most i_section.height (the housing in the hub)"
        )
    if (
        family(arm) == "i_section"
        and arm.has("i_section.leg_height")
        and not arm.quantity("i_section.leg_height", "m", positive=True)
        >= arm.quantity("i_section.height", "m")
    ):  # the legs stand on the mount's section or taller (meshes/i_section.py)
        raise InputError(arm.file, "i_section.leg_height", "at least i_section.height")
    if family(arm) == "i_section" and arm.has("i_section.mount_drop"):
        legs = arm.quantity("i_section.leg_height", "m") if arm.has("i_section.leg_height") else 0
        if (
            not arm.quantity("i_section.mount_drop", "m", positive=True)
            <= (legs - arm.quantity("i_section.height", "m")) / 2 + 1e-12
        ):  # the bridge's bottom no lower than the legs' (meshes/i_section.py)
            raise InputError(
                arm.file,
                "i_section.mount_drop",
                "at most (i_section.leg_height - i_section.height) / 2 (the legs' bottom face)",
            )
    bounds = Params.load(SIZE_BOUNDS)
    lo, hi = (bounds.quantity(f"bulk.{k}", "m", positive=True) for k in ("min", "max"))
    if size is None:
        h, field, file = arm.quantity("mesh.size", "m", positive=True), "mesh.size", arm.file
    else:
        h, field, file = size, "--size", None
    _within(file, field, h, lo, hi, "an element size")
    h_spot = h * arm.number("refinement.size_ratio", positive=True)
    spot_min = bounds.quantity("hot_spot.min", "m", positive=True)
    _within(
        arm.file, "refinement.size_ratio", h_spot, spot_min, None, "a hot-spot size (x mesh.size)"
    )
    # the thin walls' sizes (optional, meshes/refine.py thin_walls): no finer than a hot spot's
    if arm.has("refinement.wall_grow"):
        arm.quantity("refinement.wall_grow", "m", positive=True)
    if arm.has("refinement.bore_size"):
        size = arm.quantity("refinement.bore_size", "m", positive=True)
        _within(arm.file, "refinement.bore_size", size, spot_min, None, "a bore's element size")
    if arm.has("refinement.flange_size_ratio") and family(arm) == "i_section":
        ratio = arm.number("refinement.flange_size_ratio", positive=True)
        for key in ("flange_thickness", "rear_flange_thickness"):
            if arm.has(f"i_section.{key}"):
                size = ratio * arm.quantity(f"i_section.{key}", "m", positive=True)
                _within(
                    arm.file,
                    "refinement.flange_size_ratio",
                    size,
                    spot_min,
                    None,
                    f"a flange's element size (x i_section.{key})",
                )
    if arm.has("damper_mount.relief") and arm.has("damper_mount.overrun"):
        raise InputError(
            arm.file, "damper_mount.relief", "no damper_mount.overrun beside it (one or the other)"
        )
    if arm.has("damper_mount.relief"):  # a sphere round the bore's end, inside the boss's wall
        r_bore, r_out = (arm.quantity(f"damper_mount.{k}", "m") / 2 for k in ("bore", "outer"))
        if not r_bore < arm.quantity("damper_mount.relief", "m") < r_out:
            raise InputError(
                arm.file,
                "damper_mount.relief",
                f"a radius between the bore's {r_bore * 1e3:g} and the boss's {r_out * 1e3:g} mm",
                f"{arm.quantity('damper_mount.relief', 'm') * 1e3:g} mm",
            )
    if arm.has("bumpstop_pad.land_fillet"):
        _pad_land_fillet(arm)
    n_spots = len(np.atleast_2d(arm.quantity("refinement.spots", "m")))
    spot_sizes(arm, h, n_spots)
    spot_balls(arm, n_spots)
    return h, h_spot


def _pad_land_fillet(arm: Params) -> None:
    """``bumpstop_pad.land_fillet`` (I-section only): at least the boss fillet, and less than
    i_section.pad_groove_clearance, else an InputError: the fillet's circle touches the land's
    (radius r) and the leg's side, so its run along the side ends within r + the fillet's radius
    of the pad's axis, short of where the grooves may start (r + the clearance)."""
    field = "bumpstop_pad.land_fillet"
    if family(arm) != "i_section":
        raise InputError(arm.file, field, "no such key in the h_plate family (I-section only)")
    r, fillet = arm.quantity(field, "m"), arm.quantity("section.boss_fillet", "m")
    gap_field = "i_section.pad_groove_clearance"
    gap = arm.quantity(gap_field, "m") if arm.has(gap_field) else 0.0
    if not fillet <= r < gap:
        raise InputError(
            arm.file,
            field,
            f"a radius from section.boss_fillet's {fillet * 1e3:g} mm to below "
            f"{gap_field}'s {gap * 1e3:g} mm",
            f"{r * 1e3:g} mm",
        )


def _per_spot(arm, field: str, unit: str, n_spots: int, **sign) -> np.ndarray:
    """The list ``field`` of one value per hot spot (SI), else an InputError."""
    values = np.atleast_1d(arm.quantity(field, unit, **sign))
    if values.shape != (n_spots,):
        raise InputError(
            arm.file, field, f"one value per spot of refinement.spots ({n_spots})", values.size
        )
    return values


def spot_balls(arm, n_spots: int) -> np.ndarray | None:
    """Each hot spot's ball meshed at its size throughout (m; 0: none), from the optional
    ``refinement.spot_ball_radii`` (meshes/refine.py), None without it; a radius beyond
    ``refinement.radius`` is an InputError."""
    field = "refinement.spot_ball_radii"
    if not arm.has(field):
        return None
    radii = _per_spot(arm, field, "m", n_spots, nonnegative=True)
    reach = arm.quantity("refinement.radius", "m", positive=True)
    if not np.all(radii <= reach):
        raise InputError(
            arm.file, field, f"radii of at most refinement.radius ({reach * 1e3:g} mm)", radii.max()
        )
    return radii


def spot_sizes(arm, h: float, n_spots: int) -> np.ndarray:
    """Each hot spot's element size (m) at the bulk size ``h``: ``refinement.spot_size_ratios``
    (optional, one fraction of the bulk per spot, so that the spots that need it are finer
    without refining the others) or ``refinement.size_ratio`` for every spot. A list of another
    length than ``refinement.spots``, or a size below the hot spots' bound
    (``meshes/size_bounds.toml``), is an InputError."""
    if not arm.has("refinement.spot_size_ratios"):
        return np.full(n_spots, h * arm.number("refinement.size_ratio", positive=True))
    field = "refinement.spot_size_ratios"
    ratios = _per_spot(arm, field, "1", n_spots, positive=True)
    low = Params.load(SIZE_BOUNDS).quantity("hot_spot.min", "m", positive=True)
    if not np.all(h * ratios >= low):
        raise InputError(
            arm.file,
            field,
            f"hot-spot sizes (x mesh.size) of >= {low * 1e3:g} mm (bounds in {SIZE_BOUNDS.name})",
            f"{h * ratios.min() * 1e3:g} mm",
        )
    return h * ratios

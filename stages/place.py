"""A user's arm in the vehicle's corner: its interfaces mapped to the lower-arm hardpoints.

A part meshed elsewhere (a Nastran deck, another CAD frame) names its interfaces its own way
(``rbe2_44209``) and sits in its own axes. The run file maps each arm interface of the corner
(``front_bushing``, ``rear_bushing``, ``ball_joint``, ``damper_mount``, ``bumpstop_pad``) to one of
the mesh's interface sets; each interface's point (the spider's own point ``interface_point.<name>``
where the file has one, else the mean of its nodes) is then compared with its hardpoint of
``[hardpoints.lower_arm]``:

* ``transform = "none"``: the part is in the vehicle's axes; every point must lie within the
  tolerance of its hardpoint;
* ``transform = "best-fit"``: the rigid motion (rotation R, translation t) that minimises
  sum |R p_i + t - h_i|^2 (Kabsch 1976, Acta Cryst. A32 922; via the SVD of the covariance, with
  the reflection excluded: Arun, Huang & Blostein 1987, IEEE PAMI 9 698) moves the part into the
  vehicle's axes, and the residuals are checked against the tolerance;
* ``overlay``: instead of refusing, the vehicle gets an overlay whose lower-arm hardpoints are the
  placed part's interface points (a new arm design moves its hardpoints); the residuals are
  reported as the hardpoint moves.
"""

from __future__ import annotations

import re
from typing import Mapping

import numpy as np

from models.config.params import Params
from models.runtime.errors import InputError
from models.vehicle.corner_layout import ARM_HARDPOINT_OF

# the corner's arm interfaces -> their points of [hardpoints.lower_arm]
HARDPOINT_OF = ARM_HARDPOINT_OF
TRANSFORMS = ("none", "best-fit")


def best_fit_rigid(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation R (3, 3), det +1, and translation t (3,) minimising sum |R p_i + t - q_i|^2."""
    cp, cq = p.mean(axis=0), q.mean(axis=0)
    H = (p - cp).T @ (q - cq)
    U, _, Vt = np.linalg.svd(H)
    d = np.sign(np.linalg.det(Vt.T @ U.T)) or 1.0
    R = Vt.T @ np.diag([1.0, 1.0, d]) @ U.T
    return R, cq - R @ cp


def interface_point(mesh: Mapping[str, np.ndarray], name: str) -> np.ndarray:
    """The spider's own point where the mesh has one, else the mean of the interface's nodes."""
    if f"interface_point.{name}" in mesh:
        return np.asarray(mesh[f"interface_point.{name}"], float)
    return np.asarray(mesh["nodes"], float)[np.asarray(mesh[f"interface.{name}"])].mean(axis=0)


def lower_arm_hardpoints(vehicle: Params) -> dict[str, np.ndarray]:
    """The vehicle file's ``[hardpoints.lower_arm]`` points (m) that the arm's interfaces sit
    on, by hardpoint name (the ``hardpoints`` of :func:`place_part`)."""
    return {
        hp: np.asarray(vehicle.quantity(f"hardpoints.lower_arm.{hp}", "m"), float)
        for hp in HARDPOINT_OF.values()
    }


def place_part(
    mesh: Mapping[str, np.ndarray],
    mapping: Mapping[str, str],
    hardpoints: Mapping[str, np.ndarray],
    transform: str,
    tolerance: float,
    overlay: bool,
) -> tuple[dict[str, np.ndarray], dict]:
    """The placed mesh artifact (vehicle axes, the corner's interface names in its order) and a
    report: the transform, each interface's hardpoint, placed point and distance (m).

    ``mapping``: corner interface -> mesh interface set; ``hardpoints``: [hardpoints.lower_arm]
    points by hardpoint name (m). Refuses (InputError) a distance above ``tolerance`` (m) unless
    ``overlay``."""
    if transform not in TRANSFORMS:
        raise InputError(None, "arm_placement.transform", " or ".join(TRANSFORMS), transform)
    missing = [n for n in HARDPOINT_OF if n not in mapping]
    unknown = [n for n in mapping if n not in HARDPOINT_OF]
    if missing or unknown:
        raise InputError(
            None,
            "arm_placement.interfaces",
            "one mesh interface for each of " + ", ".join(HARDPOINT_OF),
            f"missing {missing}" if missing else f"unknown {unknown}",
        )
    have = [str(n) for n in np.atleast_1d(mesh["interface_names"])]
    for arm, name in mapping.items():
        if name not in have:
            raise InputError(
                None,
                f"arm_placement.interfaces.{arm}",
                f"an interface of the mesh ({', '.join(have)})",
                name,
            )
    if len(set(mapping.values())) != len(mapping):
        raise InputError(
            None,
            "arm_placement.interfaces",
            "a different mesh interface for each arm interface",
            sorted(mapping.values()),
        )
    order = list(HARDPOINT_OF)
    p = np.array([interface_point(mesh, mapping[n]) for n in order])
    h = np.array([hardpoints[HARDPOINT_OF[n]] for n in order], float)
    if transform == "best-fit":
        R, t = best_fit_rigid(p, h)
    else:
        R, t = np.eye(3), np.zeros(3)
    placed = p @ R.T + t
    dist = np.linalg.norm(placed - h, axis=1)
    if not overlay and dist.max() > tolerance:
        k = int(np.argmax(dist))
        raise InputError(
            None,
            f"interface {order[k]} ({mapping[order[k]]})",
            f"its point within {tolerance * 1e3:g} mm of hardpoint "
            f"lower_arm.{HARDPOINT_OF[order[k]]}",
            f"{dist[k] * 1e3:.2f} mm away",
        )
    out: dict[str, np.ndarray] = {}
    for k, v in mesh.items():
        if k.startswith(("interface.", "interface_point.")) or k == "interface_names":
            continue
        out[k] = np.asarray(v)
    out["nodes"] = np.asarray(mesh["nodes"], float) @ R.T + t
    for arm, pt in zip(order, placed):
        out[f"interface.{arm}"] = np.asarray(mesh[f"interface.{mapping[arm]}"], np.int64)
        out[f"interface_point.{arm}"] = pt
    out["interface_names"] = np.array(order)
    out["placement.rotation"] = R
    out["placement.translation"] = t
    report = {
        "transform": transform,
        "overlay": overlay,
        "tolerance_m": tolerance,
        "rotation": R.tolist(),
        "translation_m": t.tolist(),
        "unmapped_interfaces": [n for n in have if n not in mapping.values()],
        "interfaces": {
            arm: {
                "mesh_interface": mapping[arm],
                "hardpoint": f"lower_arm.{HARDPOINT_OF[arm]}",
                "hardpoint_m": hp.tolist(),
                "placed_point_m": pt.tolist(),
                "distance_m": float(d),
            }
            for arm, hp, pt, d in zip(order, h, placed, dist)
        },
        "rms_residual_m": float(np.sqrt(np.mean(dist**2))),
    }
    return out, report


def overlay_text(vehicle_text: str, report: dict, mesh_name: str) -> str:
    """The vehicle file's text with its ``[hardpoints.lower_arm]`` points replaced by the placed
    part's interface points (each line's source says where it came from and how far it moved)."""
    lines = vehicle_text.splitlines()
    try:
        start = next(i for i, ln in enumerate(lines) if ln.strip() == "[hardpoints.lower_arm]")
    except StopIteration:
        raise InputError(None, "hardpoints.lower_arm", "a vehicle file with that table") from None
    end = next(
        (i for i in range(start + 1, len(lines)) if lines[i].lstrip().startswith("[")), len(lines)
    )
    done = set()
    for arm, info in report["interfaces"].items():
        key = HARDPOINT_OF[arm]
        pattern = re.compile(rf"^{re.escape(key)}\s*=")
        for i in range(start + 1, end):
            if pattern.match(lines[i]):
                x = ", ".join(f"{v:.6f}" for v in info["placed_point_m"])
                lines[i] = (
                    f'{key} = {{ value = [{x}], unit = "m", source = "overlay: '
                    f"interface {info['mesh_interface']} of {mesh_name}, placed by a "
                    f"{report['transform']} rigid transform, moved "
                    f"{info['distance_m'] * 1e3:.2f} mm from the vehicle's hardpoint\" }}"
                )
                done.add(arm)
    if len(done) != len(report["interfaces"]):
        raise InputError(
            None,
            "hardpoints.lower_arm",
            "every lower-arm hardpoint",
            sorted(set(report["interfaces"]) - done),
        )
    head = (
        "# Vehicle overlay written by `durability place`: the lower-arm hardpoints are the "
        "placed part's\n# interface points; everything else is the vehicle file's.\n"
    )
    return head + "\n".join(lines) + "\n"

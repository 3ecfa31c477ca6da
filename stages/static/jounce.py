"""The lower arm's 3 g jounce load case, from the corner's geometry and static load.

A quasi-static statics solution of the double-wishbone corner at its design position
(``models/mpv.toml`` hardpoints; small displacements, no velocities, so no damper force; parts'
own weights neglected against the tyre load). The corner load W is the tyre's static force,
(QVM body mass + corner parts' masses) g. The jounce case is the tyre pushing up with 3 W at the
contact patch, carried as the corner carries it:

* the torsion bar (on the upper arm's pivot axis) keeps the torque that holds the static 1 W, and
* the bump stop on the lower arm's pad takes all of the 2 W above it.

That split is the design case for the lower arm: the bar's torque in fact rises with the travel
to the stop (first contact at 20-40 mm, about 46 N/mm at the wheel, i.e. 1-2 kN of the 11.5 kN),
which would only unload the pad; the stop taking everything above static is the conservative end
(and the stop's curve, being tuned, does not enter).

Unknowns (9): the upper arm's force on the hub at its ball joint (3), the tie rod's axial force
(1, a two-force member), the lower arm's force on the hub at its ball joint (3), the bump stop's
force on the pad (1, along the stop's line) and the bar's torque about the upper pivot axis (1).
Equations (9): the hub's force and moment balance (6), the upper arm's and the lower arm's moment
balance about their pivot axes (2; the eyes take everything else), and the share (the bar's
torque fixed, or the stop's force zero in the static state). The state is the sum of the static
state (W, stop out of contact) and the increment (2 W, bar torque unchanged).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models.config.params import Params

G = 9.81  # m/s^2, standard gravity (as the corner model)
PARTS = ("hub", "upper_arm", "tie_rod", "lower_arm")


@dataclass(frozen=True)
class JounceCase:
    """Forces (N, vehicle axes = the arm's body axes at design) of the jounce case."""

    corner_load: float  # W, the tyre's static force (N)
    factor: float  # the tyre force in units of W
    ball_joint: np.ndarray  # force of the hub ON the lower arm at its ball joint (3,)
    bumpstop_pad: np.ndarray  # force of the bump stop ON the pad (3,)
    tie_rod: float  # tie rod axial force (N, tension positive)
    bar_torque: float  # torsion bar torque about the upper pivot axis (N m)

    def loads(self) -> dict[str, np.ndarray]:
        """The arm's interface loads (6,) for :func:`stages.static.solve_static` (no moments:
        a spherical joint and a pad contact)."""
        return {
            "ball_joint": np.concatenate([self.ball_joint, np.zeros(3)]),
            "bumpstop_pad": np.concatenate([self.bumpstop_pad, np.zeros(3)]),
        }


def _skew(p: np.ndarray) -> np.ndarray:
    return np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])


def corner_load(vehicle: Params) -> float:
    """W (N): the QVM body's share plus the corner's parts, times g (the tyre's static force)."""
    mass = vehicle.quantity("body.qvm.mass", "kg", positive=True)
    mass += sum(vehicle.quantity(f"parts.{p}", "kg", positive=True) for p in PARTS)
    return mass * G


def _solve(hp: dict[str, np.ndarray], tyre: float, bar_torque: float | None) -> np.ndarray:
    """x = (f_U (3), t, f_L (3), p, tau) for a vertical tyre force ``tyre`` (N, up on the hub);
    ``bar_torque`` None: the stop out of contact (p = 0), else the bar's torque is given."""
    e_t = (hp["tie_inner"] - hp["tie_outer"]) / np.linalg.norm(hp["tie_inner"] - hp["tie_outer"])
    e_u = hp["upper_front"] - hp["upper_rear"]
    e_u /= np.linalg.norm(e_u)
    e_l = hp["lower_front"] - hp["lower_rear"]
    e_l /= np.linalg.norm(e_l)
    d_s = (hp["pad"] - hp["stop_body"]) / np.linalg.norm(hp["pad"] - hp["stop_body"])
    o = hp["lower_ball"]
    A = np.zeros((9, 9))
    b = np.zeros(9)
    # hub: forces (rows 0-2) and moments about the lower ball joint (rows 3-5)
    A[0:3, 0:3] = np.eye(3)
    A[0:3, 3] = e_t
    A[0:3, 4:7] = np.eye(3)
    A[3:6, 0:3] = _skew(hp["upper_ball"] - o)
    A[3:6, 3] = np.cross(hp["tie_outer"] - o, e_t)
    f_tyre = np.array([0.0, 0.0, tyre])
    b[0:3] = -f_tyre
    b[3:6] = -np.cross(hp["contact"] - o, f_tyre)
    # upper arm about its axis: the hub pushes it with -f_U; the bar's torque tau balances it
    A[6, 0:3] = -e_u @ _skew(hp["upper_ball"] - hp["upper_front"])
    A[6, 8] = 1.0
    # lower arm about its axis: -f_L at the ball joint, p d_s at the pad
    A[7, 4:7] = -e_l @ _skew(hp["lower_ball"] - hp["lower_front"])
    A[7, 7] = e_l @ np.cross(hp["pad"] - hp["lower_front"], d_s)
    if bar_torque is None:
        A[8, 7] = 1.0
    else:
        A[8, 8] = 1.0
        b[8] = bar_torque
    return np.linalg.solve(A, b)


def jounce_case(vehicle: Params, factor: float = 3.0) -> JounceCase:
    """The jounce case of ``factor`` W (see the module doc) from the vehicle file."""
    q = lambda f: np.asarray(vehicle.quantity(f, "m"), float)  # noqa: E731
    hp = {
        "lower_front": q("hardpoints.lower_arm.front_pivot"),
        "lower_rear": q("hardpoints.lower_arm.rear_pivot"),
        "lower_ball": q("hardpoints.lower_arm.ball_joint"),
        "pad": q("hardpoints.lower_arm.bumpstop_pad"),
        "stop_body": q("hardpoints.bump_stop.body_mount"),
        "upper_front": q("hardpoints.upper_arm.front_pivot"),
        "upper_rear": q("hardpoints.upper_arm.rear_pivot"),
        "upper_ball": q("hardpoints.upper_arm.ball_joint"),
        "tie_outer": q("hardpoints.tie_rod.outer"),
        "tie_inner": q("hardpoints.tie_rod.inner"),
        "contact": q("hardpoints.hub.contact_patch"),
    }
    w = corner_load(vehicle)
    static = _solve(hp, w, None)
    extra = _solve(hp, (factor - 1.0) * w, 0.0)
    x = static + extra
    d_s = (hp["pad"] - hp["stop_body"]) / np.linalg.norm(hp["pad"] - hp["stop_body"])
    return JounceCase(
        corner_load=w,
        factor=factor,
        ball_joint=-x[4:7],
        bumpstop_pad=x[7] * d_s,
        tie_rod=float(x[3]),
        bar_torque=float(x[8]),
    )


def jounce_load_cases(
    vehicle: Params, factor: float
) -> tuple[list[dict[str, np.ndarray]], dict[str, np.ndarray]]:
    """The two load cases of ``durability static --jounce``: the arm's jounce loads of
    ``factor`` W (:func:`jounce_case`), then 1 N up at the ball joint (its stiffness, see
    :func:`stages.static.artifact.static_arrays`); and the case's ``jounce.*`` arrays (the
    factor, W in N, the tie rod's force in N and the bar's torque in N m)."""
    case = jounce_case(vehicle, factor)
    cases = [case.loads(), {"ball_joint": np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])}]
    arrays = {
        "jounce.factor": np.array(factor),
        "jounce.corner_load": np.array(case.corner_load),
        "jounce.tie_rod": np.array(case.tie_rod),
        "jounce.bar_torque": np.array(case.bar_torque),
    }
    return cases, arrays

"""The 7-DoF full vehicle model (FVM) in Exudyn (paper, Fig. 2b; data from [fvm]).

A rigid body free in heave, pitch and roll (x, y and yaw locked by a generic joint to ground,
Tait-Bryan Rxyz rotation coordinates), four vertical unsprung masses, a linear spring-damper from
each body point above a wheel to that wheel, and a tyre spring from each wheel to its road. The
body points sit at the height of the centre of gravity, so a preloaded spring adds no geometric
stiffness to pitch or roll and the model linearises exactly to the textbook 7-DoF matrices.
"""

from __future__ import annotations

import exudyn as exu
import numpy as np
from exudyn.itemInterface import MarkerBodyPosition, ObjectGround
from exudyn.utilities import RigidBodyInertia

from models.config.params import Params
from models.road.events import STATIONS, RoadGate, StationRoad
from models.runtime.errors import InputError
from models.vehicle.elements import (
    ground_coordinate,
    station_sensors,
    suspension,
    tyre,
    vertical_mass,
)
from models.vehicle.solve import BuiltModel


def station_positions(vehicle: Params) -> dict[str, tuple[float, float]]:
    """(x, y) of each wheel station relative to the centre of gravity (m), ISO 8855 axes."""
    f = vehicle.section("fvm")
    a = f.quantity("cg_to_front_axle", "m", positive=True)
    b = f.quantity("cg_to_rear_axle", "m", positive=True)
    w = f.quantity("half_track", "m", positive=True)
    return {c: (a if c[0] == "f" else -b, w if c[1] == "l" else -w) for c in STATIONS}


def wheelbase(vehicle: Params) -> float:
    f = vehicle.section("fvm")
    return f.quantity("cg_to_front_axle", "m", positive=True) + f.quantity(
        "cg_to_rear_axle", "m", positive=True
    )


def corner(vehicle: Params, c: str) -> Params:
    """The [fvm.front] or [fvm.rear] table of station ``c``."""
    return vehicle.section("fvm." + ("front" if c[0] == "f" else "rear"))


def build_fvm(vehicle: Params, roads: dict[str, StationRoad], gate: RoadGate) -> BuiltModel:
    missing = [c for c in STATIONS if c not in roads]
    if missing:  # a bad input, not a bug: the caller gives a road per station
        raise InputError(
            None,
            "--station",
            f"a road under every station {', '.join(STATIONS)}",
            f"none under {', '.join(missing)}",
        )
    f = vehicle.section("fvm")
    g = vehicle.quantity("gravity", "m/s^2", positive=True)
    radius = vehicle.quantity("tyre.rolling_radius", "m", positive=True)
    length = vehicle.quantity("geometry.suspension_length", "m", positive=True)
    height = radius + length  # body points and CG above ground (m)

    system = exu.SystemContainer()
    mbs = system.AddSystem()
    m_b = f.quantity("body_mass", "kg", positive=True)
    positions = station_positions(vehicle)
    base = wheelbase(vehicle)
    inertia = RigidBodyInertia(
        mass=m_b,
        inertiaTensor=np.diag(
            [
                f.quantity("roll_inertia", "kg m^2", positive=True),
                f.quantity("pitch_inertia", "kg m^2", positive=True),
                f.quantity("yaw_inertia", "kg m^2", positive=True),
            ]
        ),
    )
    body = mbs.CreateRigidBody(
        inertia=inertia,
        referencePosition=[0.0, 0.0, height],
        nodeType=exu.NodeType.RotationRxyz,
        gravity=[0.0, 0.0, -g],
    )
    fixed = mbs.AddObject(ObjectGround(referencePosition=[0.0, 0.0, 0.0]))
    # Lock x, y (translations) and yaw (rotation about z); heave, roll, pitch stay free.
    mbs.CreateGenericJoint(
        itemNumbers=[fixed, body],
        position=[0.0, 0.0, height],
        constrainedAxes=[1, 1, 0, 0, 0, 1],
        useGlobalFrame=True,
        show=False,
    )
    ground = ground_coordinate(mbs)

    stations = {}
    for c, (x, y) in positions.items():
        p = corner(vehicle, c)
        k_s = p.quantity("suspension_stiffness", "N/m", positive=True)
        m_w = p.quantity("wheel_mass", "kg", positive=True)
        # Static body load on this corner: the axle's share by moment balance about the CG
        # (front m g l2 / L, rear m g l1 / L), halved between the two sides (y-symmetric body).
        other_axle = positions["rr" if c[0] == "f" else "fr"][0]
        share = m_b * g * abs(other_axle) / base / 2.0
        wheel = vertical_mass(mbs, m_w, [x, y, radius], g)
        body_point = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[x, y, 0.0]))
        spring = suspension(
            mbs,
            body_point,
            wheel,
            k_s,
            p.quantity("suspension_damping", "N s/m", nonnegative=True),
            length,
            preload=share,
        )
        tyre_force = tyre(
            mbs,
            ground,
            wheel,
            p,
            roads[c],
            preload=share + m_w * g,
        )
        stations[c] = station_sensors(
            mbs, wheel, body, [x, y, 0.0], spring, tyre_force, k_s, length, share
        )
    return BuiltModel(system, mbs, gate, dict(roads), stations)

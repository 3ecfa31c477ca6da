"""The 2-DoF quarter vehicle model (QVM) in Exudyn: body mass on a spring-damper over a wheel
mass on a tyre spring, both moving vertically only (paper, Fig. 2a; data from the vehicle file's
[qvm] table)."""

from __future__ import annotations

import exudyn as exu

from models.config.params import Params
from models.road.events import STATIONS, RoadGate, StationRoad
from models.vehicle.elements import (
    ground_coordinate,
    station_sensors,
    suspension,
    tyre,
    vertical_mass,
)
from models.vehicle.solve import BuiltModel


def qvm_station(vehicle: Params) -> str:
    """The wheel station the QVM stands for (study 1: rr)."""
    return vehicle.section("qvm").text("station", choices=STATIONS)


def build_qvm(vehicle: Params, roads: dict[str, StationRoad], gate: RoadGate) -> BuiltModel:
    q = vehicle.section("qvm")
    c = qvm_station(vehicle)
    g = vehicle.quantity("gravity", "m/s^2", positive=True)
    radius = vehicle.quantity("tyre.rolling_radius", "m", positive=True)
    length = vehicle.quantity("geometry.suspension_length", "m", positive=True)
    k_s = q.quantity("suspension_stiffness", "N/m", positive=True)
    c_s = q.quantity("suspension_damping", "N s/m", nonnegative=True)
    m_b = q.quantity("body_mass", "kg", positive=True)
    m_w = q.quantity("wheel_mass", "kg", positive=True)

    system = exu.SystemContainer()
    mbs = system.AddSystem()
    ground = ground_coordinate(mbs)
    wheel = vertical_mass(mbs, m_w, [0, 0, radius], g)
    body = vertical_mass(mbs, m_b, [0, 0, radius + length], g)
    # Static loads at the design position: the spring carries the body, the tyre both masses.
    spring = suspension(mbs, body.point, wheel, k_s, c_s, length, preload=m_b * g)
    tyre_force = tyre(
        mbs,
        ground,
        wheel,
        q,
        roads[c],
        preload=(m_b + m_w) * g,
    )
    sensors = station_sensors(
        mbs, wheel, body.body, [0.0, 0.0, 0.0], spring, tyre_force, k_s, length, m_b * g
    )
    return BuiltModel(system, mbs, gate, {c: roads[c]}, {c: sensors})

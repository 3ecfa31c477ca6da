"""Exudyn building blocks shared by the vehicle models: vertical masses, rigid bodies with their
weight, the tyre force element that carries the road input, the suspension spring-damper, and
each wheel station's sensors.

Conventions: vertical displacement positive up; forces reported compression positive (N).

Every model is built at its design position: the body level, each spring and tyre already
carrying its static load (its preload). Built there, the static solve only confirms the
equilibrium, and the linearisation about it is the textbook one; built unloaded instead, the
saloon's front springs would sag 218 mm and the rear 139 mm, pitching the body 1.6 deg and
coupling roll and yaw through the rotation parameters (measured: 0.3 % off in the 7-DoF matrices).
"""

from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    LoadCoordinate,
    LoadMassProportional,
    MarkerBodyMass,
    MarkerBodyPosition,
    MarkerNodeCoordinate,
    Node1D,
    NodePointGround,
    NodeRigidBodyRxyz,
    ObjectConnectorCoordinateSpringDamper,
    ObjectConnectorSpringDamper,
    ObjectMass1D,
    ObjectRigidBody,
    SensorBody,
    SensorNode,
    SensorObject,
)

from models.config.params import Params
from models.road.events import StationRoad
from models.vehicle.sensors import stored_sensor

# Mass1D moves along its local x axis; this rotation maps local x onto global z (up).
_X_TO_Z = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
_OUT = exu.OutputVariableType


@dataclass(frozen=True)
class VerticalMass:
    node: int
    body: int
    coordinate: int  # marker on its one coordinate (vertical displacement, m)
    point: int  # marker on its position (for 3D connectors)


def vertical_mass(
    mbs: exu.MainSystem, mass: float, position: list[float], gravity: float
) -> VerticalMass:
    """A point mass (kg) free only vertically at ``position`` (m), with its weight m g (N).

    ``ObjectMass1D`` needs a ``Node1D``: on a generic ODE2 node its position markers silently
    stay at the reference position (measured with exudyn 1.13.6).
    """
    node = mbs.AddNode(
        Node1D(referenceCoordinates=[0.0], initialCoordinates=[0.0], initialVelocities=[0.0])
    )
    body = mbs.AddObject(
        ObjectMass1D(
            mass=mass, nodeNumber=node, referencePosition=position, referenceRotation=_X_TO_Z
        )
    )
    coordinate = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    mbs.AddLoad(LoadCoordinate(markerNumber=coordinate, load=-mass * gravity))
    point = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))
    return VerticalMass(node, body, coordinate, point)


def weighted_rigid_body(
    mbs: exu.MainSystem,
    mass: float,
    centre_of_mass: np.ndarray,
    inertia: np.ndarray,
    gravity: float,
) -> tuple[int, int]:
    """A rigid body of ``mass`` (kg) with its node at ``centre_of_mass`` (m; a Tait-Bryan node:
    small rotations), ``inertia`` (3, 3) kg m^2 about it, and its weight m g down z (``gravity``
    m/s^2). Returns its node and object numbers."""
    c = np.asarray(centre_of_mass, dtype=float)
    node = mbs.AddNode(NodeRigidBodyRxyz(referenceCoordinates=list(c) + [0.0, 0.0, 0.0]))
    J = np.asarray(inertia)
    body = mbs.AddObject(
        ObjectRigidBody(
            mass=mass,
            nodeNumber=node,
            inertia=[J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]],
        )
    )
    mm = mbs.AddMarker(MarkerBodyMass(bodyNumber=body))
    mbs.AddLoad(LoadMassProportional(markerNumber=mm, loadVector=[0.0, 0.0, -gravity]))
    return node, body


def ground_coordinate(mbs: exu.MainSystem) -> int:
    """A marker on a fixed vertical ground coordinate (the road datum)."""
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=2))


def tyre(
    mbs: exu.MainSystem,
    ground: int,
    wheel: VerticalMass,
    rates: Params,
    road: StationRoad,
    preload: float,
) -> int:
    """Vertical point-contact tyre: force k (u - r(t)) + d (du/dt - dr/dt) - preload (N, tension
    positive) on the wheel, ``preload`` being its static load at the design position; k and d
    are the ``tyre_stiffness`` (N/m) and ``tyre_damping`` (N s/m) of the station's table
    ``rates``.

    The road enters here, in a force element, not as a prescribed coordinate: explicit solvers
    ignore a prescribed ground motion (docs/exudyn-notes.md), a force works with every solver. Linear
    (the tyre may pull) as the paper's linear models; the channel shows when it would lift off.
    """

    def force(mbs, t, item, u, v, k, d, offset):  # Exudyn's 8-argument signature
        return k * (u - road.z(t)) + d * (v - road.rate(t)) - preload

    def spring_only(mbs, t, item, u, v, k, d, offset):  # no tyre damping: skip dr/dt (1.4 us)
        return k * (u - road.z(t)) - preload

    stiffness = rates.quantity("tyre_stiffness", "N/m", positive=True)
    damping = rates.quantity("tyre_damping", "N s/m", nonnegative=True)
    return mbs.AddObject(
        ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[ground, wheel.coordinate],
            stiffness=stiffness,
            damping=damping,
            springForceUserFunction=force if damping else spring_only,
        )
    )


def suspension(
    mbs: exu.MainSystem,
    body_point: int,
    wheel: VerticalMass,
    stiffness: float,
    damping: float,
    length: float,
    preload: float,
) -> int:
    """Linear spring-damper between a body point and the wheel centre, ``length`` apart at the
    design position, where it carries ``preload`` (N, compression): force
    k (L - length) + d dL/dt - preload, tension positive (Exudyn's ``force`` term)."""
    return mbs.AddObject(
        ObjectConnectorSpringDamper(
            markerNumbers=[wheel.point, body_point],
            referenceLength=length,
            stiffness=stiffness,
            damping=damping,
            force=-preload,
        )
    )


@dataclass(frozen=True)
class StationSensors:
    """Sensor numbers of one wheel station, and what turns them into contract channels."""

    wheel: int
    body: int
    spring: int  # suspension ForceLocal (tension positive, spring + damper)
    spring_length: int
    tyre: int
    suspension_stiffness: float
    suspension_length: float
    suspension_preload: float


def station_sensors(
    mbs: exu.MainSystem,
    wheel: VerticalMass,
    body: int,
    body_local: list[float],
    spring: int,
    tyre_object: int,
    stiffness: float,
    length: float,
    preload: float,
) -> StationSensors:
    """Sensors (stored internally, every solver step) of one station; ``body_local`` is the body
    point above the wheel in ``body``'s frame (m)."""

    return StationSensors(
        wheel=stored_sensor(mbs, SensorNode, _OUT.Coordinates, nodeNumber=wheel.node),
        body=stored_sensor(
            mbs, SensorBody, _OUT.Position, bodyNumber=body, localPosition=body_local
        ),
        spring=stored_sensor(mbs, SensorObject, _OUT.ForceLocal, objectNumber=spring),
        spring_length=stored_sensor(mbs, SensorObject, _OUT.Distance, objectNumber=spring),
        tyre=stored_sensor(mbs, SensorObject, _OUT.Force, objectNumber=tyre_object),
        suspension_stiffness=stiffness,
        suspension_length=length,
        suspension_preload=preload,
    )


def station_channels(
    mbs: exu.MainSystem, s: StationSensors, c: str, road: StationRoad, time: np.ndarray
) -> dict[str, np.ndarray]:
    """The contract channels of station ``c`` from its recorded sensors (row 0 = equilibrium)."""

    def col(sensor: int, k: int = 1) -> np.ndarray:
        return np.asarray(mbs.GetSensorStoredData(sensor))[:, k]

    wheel = col(s.wheel)
    body = col(s.body, 3)
    total = -col(s.spring)  # compression positive, spring + damper (N)
    spring = (
        s.suspension_stiffness * (s.suspension_length - col(s.spring_length)) + s.suspension_preload
    )
    return {
        f"{c}.road_z": road.sample(time),
        f"{c}.wheel_z": wheel - wheel[0],
        f"{c}.body_z": body - body[0],
        f"{c}.spring_force": spring,
        f"{c}.damper_force": total - spring,
        f"{c}.tyre_force": -col(s.tyre),
        # a vertical point tyre has no longitudinal force (N, positive forward)
        f"{c}.tyre_force_x": np.zeros(len(time)),
        # m, jounce (spring compressed) positive, 0 at the design position
        f"{c}.suspension_travel": s.suspension_length - col(s.spring_length),
    }

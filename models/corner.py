"""The detailed double-wishbone corner (paper study 2, Fig. 1) in Exudyn.

Chrono::Vehicle's split: the geometry (hardpoints, rates, masses) lives in the vehicle's parameter
file (``models/mpv.toml``), the topology lives here. Parts and how they connect (paper Fig. 1):

- upper arm: revolute joint to the body on its pivot axis; the torsion bar is a torsional spring
  about that axis between body and upper arm (preloaded by its initial twist);
- lower arm (rigid or flexible, :mod:`models.arm_body`): its bushings as joints to the body (front
  eye spherical, rear eye held radially to the pivot axis: together a revolute joint for the rigid
  arm), spherical joint to the hub at its ball joint; the damper and the bump stop act on it at
  their own interfaces;
- hub (with wheel): spherical joints to both arms, spherical joint to the tie rod's outer end;
- tie rod: its inner end on four linear springs to the body (the rack-end rubber);
- tyre: vertical point contact at the wheel centre (compression only), carrying the road input.

Vehicle axes ISO 8855 (x forward, y left, z up), positions in m at the design position.
"""
from __future__ import annotations

from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (LoadMassProportional, MarkerBodyMass, MarkerBodyPosition,
                                  MarkerBodyRigid, NodeRigidBodyRxyz, ObjectConnectorCartesianSpringDamper,
                                  ObjectConnectorSpringDamper, ObjectConnectorTorsionalSpringDamper,
                                  ObjectJointGeneric, ObjectJointSpherical, ObjectRigidBody,
                                  SensorBody, SensorNode, SensorObject)
from exudyn.rigidBodyUtilities import HomogeneousTransformation

from models.arm_body import ArmHandles, ArmModel
from models.corner_layout import RIGID_PARTS
from models.errors import InputError
from models.params import Params
from models.road import StationRoad

_OUT = exu.OutputVariableType
G = 9.81  # m/s^2, standard gravity (the saloon models use the same value)


# -- data -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RigidPart:
    """Mass properties of a rigid part: kg, centre of mass (3,) m, inertia (3, 3) kg m^2 about
    the centre of mass in vehicle axes."""

    mass: float
    centre_of_mass: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class Hardpoints:
    """The corner's points (m, vehicle axes, design position)."""

    lower_front: np.ndarray
    lower_rear: np.ndarray
    lower_ball: np.ndarray
    damper_arm: np.ndarray
    bumpstop_pad: np.ndarray
    upper_front: np.ndarray
    upper_rear: np.ndarray
    upper_ball: np.ndarray
    wheel_centre: np.ndarray
    contact_patch: np.ndarray
    tie_outer: np.ndarray
    tie_inner: np.ndarray
    damper_body: np.ndarray
    bumpstop_body: np.ndarray

    @classmethod
    def from_params(cls, p: Params) -> "Hardpoints":
        """Read ``[hardpoints.*]`` of a vehicle file; checks the torsion bar lies on the upper
        arm's pivot axis and that no two connected points coincide."""
        def pt(field: str) -> np.ndarray:
            v = np.asarray(p.quantity(field, "m"), dtype=float)
            if v.shape != (3,):
                raise InputError(p.file, field, "a point [x, y, z] (m)", v.tolist())
            return v

        h = cls(
            lower_front=pt("hardpoints.lower_arm.front_pivot"),
            lower_rear=pt("hardpoints.lower_arm.rear_pivot"),
            lower_ball=pt("hardpoints.lower_arm.ball_joint"),
            damper_arm=pt("hardpoints.lower_arm.damper_mount"),
            bumpstop_pad=pt("hardpoints.lower_arm.bumpstop_pad"),
            upper_front=pt("hardpoints.upper_arm.front_pivot"),
            upper_rear=pt("hardpoints.upper_arm.rear_pivot"),
            upper_ball=pt("hardpoints.upper_arm.ball_joint"),
            wheel_centre=pt("hardpoints.hub.wheel_centre"),
            contact_patch=pt("hardpoints.hub.contact_patch"),
            tie_outer=pt("hardpoints.tie_rod.outer"),
            tie_inner=pt("hardpoints.tie_rod.inner"),
            damper_body=pt("hardpoints.damper.body_mount"),
            bumpstop_body=pt("hardpoints.bump_stop.body_mount"),
        )
        pairs = {"hardpoints.lower_arm.rear_pivot": (h.lower_front, h.lower_rear),
                 "hardpoints.upper_arm.rear_pivot": (h.upper_front, h.upper_rear),
                 "hardpoints.tie_rod.inner": (h.tie_outer, h.tie_inner),
                 "hardpoints.damper.body_mount": (h.damper_arm, h.damper_body),
                 "hardpoints.bump_stop.body_mount": (h.bumpstop_pad, h.bumpstop_body)}
        for field, (a, b) in pairs.items():
            if np.linalg.norm(a - b) < 0.01:
                raise InputError(p.file, field, "a point at least 10 mm from its partner", b.tolist())
        axis = unit(h.upper_rear - h.upper_front)
        for field in ("hardpoints.torsion_bar.front", "hardpoints.torsion_bar.rear_anchor"):
            q = pt(field)
            off = q - h.upper_front
            dist = np.linalg.norm(off - axis * (off @ axis))
            if dist > 1e-3:
                raise InputError(p.file, field, "a point on the upper arm's pivot axis (within 1 mm)",
                                 f"{dist * 1e3:.1f} mm off it")
        return h

    @property
    def lower_axis(self) -> np.ndarray:
        return unit(self.lower_rear - self.lower_front)

    @property
    def upper_axis(self) -> np.ndarray:
        return unit(self.upper_rear - self.upper_front)


@dataclass(frozen=True)
class CornerRates:
    """Force elements of the corner, SI."""

    torsion_rate: float          # N m/rad
    torsion_twist: float         # rad, twist at the design position
    torsion_damping: float       # N m s/rad
    damper: float                # N s/m, linear
    bump_gap: float              # m
    bump_k1: float               # N/m
    bump_k3: float               # N/m^3
    bump_damping: float          # N s/m, in contact only
    tyre_stiffness: float        # N/m
    tyre_damping: float          # N s/m
    rubber_stiffness: float      # N/m, each of the four tie-rod springs
    rubber_radius: float         # m
    rubber_length: float         # m

    @classmethod
    def from_params(cls, p: Params) -> "CornerRates":
        return cls(
            torsion_rate=p.quantity("torsion_bar.rate", "N m/rad", positive=True),
            torsion_twist=p.quantity("torsion_bar.initial_twist", "rad"),
            torsion_damping=p.quantity("torsion_bar.damping", "N m s/rad", nonnegative=True),
            damper=p.quantity("damper.damping", "N s/m", nonnegative=True),
            bump_gap=p.quantity("bump_stop.gap", "m", nonnegative=True),
            bump_k1=p.quantity("bump_stop.k1", "N/m", positive=True),
            bump_k3=p.quantity("bump_stop.k3", "N/m^3", nonnegative=True),
            bump_damping=p.quantity("bump_stop.damping", "N s/m", nonnegative=True),
            tyre_stiffness=p.quantity("tyre.stiffness", "N/m", positive=True),
            tyre_damping=p.quantity("tyre.damping", "N s/m", nonnegative=True),
            rubber_stiffness=p.quantity("tie_rod_rubber.stiffness", "N/m", positive=True),
            rubber_radius=p.quantity("tie_rod_rubber.radius", "m", positive=True),
            rubber_length=p.quantity("tie_rod_rubber.length", "m", positive=True),
        )


# -- force laws (plain functions: the tests check them directly) -------------------------------
def bump_stop_force(compression: float, rate: float, r: CornerRates) -> float:
    """Bump-stop force (N, >= 0) at ``compression`` (m, > 0 in contact) and its rate (m/s):
    k1 d + k3 d^3 + c d' in contact, zero out of contact, never tensile."""
    if compression <= 0.0:
        return 0.0
    f = r.bump_k1 * compression + r.bump_k3 * compression ** 3 + r.bump_damping * rate
    return f if f > 0.0 else 0.0


def tyre_force(deflection: float, rate: float, stiffness: float, damping: float) -> float:
    """Point-contact tyre force (N, >= 0): k d + c d' while in contact; it lifts off, never pulls."""
    f = stiffness * deflection + damping * rate
    return f if (deflection > 0.0 and f > 0.0) else 0.0


# -- geometry helpers ---------------------------------------------------------------------------
def unit(v: np.ndarray) -> np.ndarray:
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def frame_with_z(axis: np.ndarray) -> np.ndarray:
    """A rotation matrix whose third column is ``axis`` (the joint axis of Exudyn's joints)."""
    z = unit(axis)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = unit(np.cross(helper, z))
    return np.column_stack([x, np.cross(z, x), z])


@dataclass(frozen=True)
class Body:
    """A rigid body of the model: its object number and the reference point of its node (m)."""

    body: int
    reference: np.ndarray

    def point(self, mbs: exu.MainSystem, p: np.ndarray) -> int:
        return mbs.AddMarker(MarkerBodyPosition(bodyNumber=self.body,
                                                localPosition=list(p - self.reference)))

    def frame(self, mbs: exu.MainSystem, p: np.ndarray, rotation: np.ndarray = np.eye(3)) -> int:
        return mbs.AddMarker(MarkerBodyRigid(bodyNumber=self.body, localHT=HomogeneousTransformation(
            np.asarray(rotation), list(p - self.reference))))


def rigid_body(mbs: exu.MainSystem, part: RigidPart, gravity: float) -> Body:
    """A rigid body with its node at the centre of mass (Tait-Bryan node: small rotations) and
    its weight."""
    c = np.asarray(part.centre_of_mass, dtype=float)
    node = mbs.AddNode(NodeRigidBodyRxyz(referenceCoordinates=list(c) + [0.0, 0.0, 0.0]))
    J = np.asarray(part.inertia)
    body = mbs.AddObject(ObjectRigidBody(
        mass=part.mass, nodeNumber=node,
        inertia=[J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]]))
    mm = mbs.AddMarker(MarkerBodyMass(bodyNumber=body))
    mbs.AddLoad(LoadMassProportional(markerNumber=mm, loadVector=[0.0, 0.0, -gravity]))
    return Body(body, c)


# -- the corner ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class CornerHandles:
    """What the vehicle model needs after building: bodies and the sensors of the channels."""

    hub: Body
    upper_arm: Body
    tie_rod: Body
    arm: ArmHandles
    sensors: dict[str, int]
    static_tyre_load: float   # N, the QVM corner weight the tyre's free radius is set for
    rear_frame: np.ndarray    # rear-eye joint frame in chassis axes (z = the arm's pivot axis)


class DoubleWishboneCorner:
    """Front-right double-wishbone corner with torsion bar; :meth:`build` adds it to a model."""

    def __init__(self, hardpoints: Hardpoints, rates: CornerRates, parts: dict[str, RigidPart],
                 arm: ArmModel):
        self.hp = hardpoints
        self.rates = rates
        self.parts = parts
        self.arm = arm

    @classmethod
    def from_params(cls, p: Params, parts: dict[str, RigidPart], arm: ArmModel) -> "DoubleWishboneCorner":
        return cls(Hardpoints.from_params(p), CornerRates.from_params(p), parts, arm)

    @property
    def corner_mass(self) -> float:
        """Mass of every part of the corner (kg): hub, arms, tie rod."""
        return sum(self.parts[k].mass for k in RIGID_PARTS) + self.arm.mass

    def build(self, mbs: exu.MainSystem, chassis: Body, ground_point: int, road: StationRoad,
              body_share: float, gravity: float = G) -> CornerHandles:
        """Add the corner to ``mbs`` on ``chassis``; ``ground_point`` is a position marker on a
        ground node at the contact patch; ``body_share`` (kg) is the sprung mass this corner
        carries, which (with the corner's own mass) sets the tyre's static deflection."""
        hp, r = self.hp, self.rates
        hub = rigid_body(mbs, self.parts["hub"], gravity)
        upper = rigid_body(mbs, self.parts["upper_arm"], gravity)
        tie = rigid_body(mbs, self.parts["tie_rod"], gravity)
        arm = self.arm.add(mbs, gravity)
        sensors: dict[str, int] = {}

        # Upper arm: revolute joint on its pivot axis, torsion bar about the same axis.
        mid = 0.5 * (hp.upper_front + hp.upper_rear)
        A = frame_with_z(hp.upper_axis)
        m_body = chassis.frame(mbs, mid, A)
        m_upper = upper.frame(mbs, mid, A)
        mbs.AddObject(ObjectJointGeneric(markerNumbers=[m_body, m_upper],
                                         constrainedAxes=[1, 1, 1, 1, 1, 0]))
        # Exudyn's torque is k (phi - offset) with phi the rotation of the upper arm relative to
        # the body about the axis; the bar is twisted by `torsion_twist` at the design position
        # in the sense that pushes the ball joint (and the wheel) down.
        sense = self._wheel_down_sense()
        bar = mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
            markerNumbers=[m_body, m_upper], stiffness=r.torsion_rate, damping=r.torsion_damping,
            offset=sense * r.torsion_twist))
        sensors["torsion"] = mbs.AddSensor(SensorObject(objectNumber=bar, storeInternal=True,
                                                        writeToFile=False,
                                                        outputVariableType=_OUT.TorqueLocal))
        sensors["torsion_angle"] = mbs.AddSensor(SensorObject(
            objectNumber=bar, storeInternal=True, writeToFile=False,
            outputVariableType=_OUT.Rotation))

        # Ball joints and the tie rod's outer end (spherical).
        sensors["upper_ball_joint"] = mbs.AddSensor(SensorObject(
            objectNumber=mbs.AddObject(ObjectJointSpherical(
                markerNumbers=[hub.point(mbs, hp.upper_ball), upper.point(mbs, hp.upper_ball)])),
            storeInternal=True, writeToFile=False, outputVariableType=_OUT.Force))
        sensors["ball_joint"] = mbs.AddSensor(SensorObject(
            objectNumber=mbs.AddObject(ObjectJointSpherical(
                markerNumbers=[hub.point(mbs, self.arm.points["ball_joint"]),
                               arm.markers["ball_joint"]])),
            storeInternal=True, writeToFile=False, outputVariableType=_OUT.Force))
        mbs.AddObject(ObjectJointSpherical(markerNumbers=[hub.point(mbs, hp.tie_outer),
                                                          tie.point(mbs, hp.tie_outer)]))

        # Lower arm bushings: front eye spherical, rear eye radial (with the front eye: the
        # revolute joint of the paper, statically determinate for the rigid arm). The arm's own
        # interface points (weighted centres) place the joints, so nothing is prestressed.
        ap = self.arm.points
        Al = frame_with_z(unit(ap["rear_bushing"] - ap["front_bushing"]))
        front = mbs.AddObject(ObjectJointSpherical(
            markerNumbers=[chassis.point(mbs, ap["front_bushing"]), arm.markers["front_bushing"]]))
        rear = mbs.AddObject(ObjectJointGeneric(
            markerNumbers=[chassis.frame(mbs, ap["rear_bushing"], Al), arm.rear_frame],
            constrainedAxes=[1, 1, 0, 0, 0, 0]))
        sensors["front_bushing"] = mbs.AddSensor(SensorObject(
            objectNumber=front, storeInternal=True, writeToFile=False, outputVariableType=_OUT.Force))
        sensors["rear_bushing"] = mbs.AddSensor(SensorObject(
            objectNumber=rear, storeInternal=True, writeToFile=False,
            outputVariableType=_OUT.ForceLocal))

        # Damper (linear) and bump stop (progressive, contact only), both acting on the arm.
        damper = mbs.AddObject(ObjectConnectorSpringDamper(
            markerNumbers=[chassis.point(mbs, hp.damper_body), arm.markers["damper_mount"]],
            referenceLength=float(np.linalg.norm(hp.damper_body - self.arm.points["damper_mount"])),
            stiffness=0.0, damping=r.damper))
        rates = r

        def bump(mbs, t, item, dL, dL_t, k, d, f0):  # Exudyn's signature; tension positive
            return -bump_stop_force(-dL, -dL_t, rates)

        bump_length = float(np.linalg.norm(hp.bumpstop_body - self.arm.points["bumpstop_pad"]))
        if r.bump_gap >= bump_length:
            raise ValueError("bump-stop gap longer than the stop's line")
        stop = mbs.AddObject(ObjectConnectorSpringDamper(
            markerNumbers=[chassis.point(mbs, hp.bumpstop_body), arm.markers["bumpstop_pad"]],
            referenceLength=bump_length - r.bump_gap, springForceUserFunction=bump))
        for name, obj in (("damper", damper), ("bumpstop", stop)):
            sensors[name] = mbs.AddSensor(SensorObject(objectNumber=obj, storeInternal=True,
                                                       writeToFile=False,
                                                       outputVariableType=_OUT.ForceLocal))
            sensors[name + "_vector"] = mbs.AddSensor(SensorObject(
                objectNumber=obj, storeInternal=True, writeToFile=False,
                outputVariableType=_OUT.Force))
        for name, obj in (("damper_length", damper), ("bumpstop_length", stop)):
            sensors[name] = mbs.AddSensor(SensorObject(objectNumber=obj, storeInternal=True,
                                                       writeToFile=False,
                                                       outputVariableType=_OUT.Distance))

        # Tie-rod rubber: four linear springs at 45 deg to the rod (see mpv.toml).
        self._tie_rod_rubber(mbs, chassis, tie)

        # Tyre: vertical point contact at the wheel centre (the contact patch lies below it, so a
        # vertical force there has the same line of action). Its free radius makes the design
        # position the static state of the QVM corner (body share + corner parts).
        static_load = (body_share + self.corner_mass) * gravity
        deflection0 = static_load / r.tyre_stiffness
        k, c = r.tyre_stiffness, r.tyre_damping

        height0 = float(hp.wheel_centre[2] - hp.contact_patch[2])   # m, design wheel-centre height

        def tyre(mbs, t, item, u, v, stiffness, damping, offset):  # 3-vectors, u = p1 - p0
            f = tyre_force(deflection0 + road.z(t) + height0 - u[2], road.rate(t) - v[2], k, c)
            return [0.0, 0.0, -f]

        tyre_obj = mbs.AddObject(ObjectConnectorCartesianSpringDamper(
            markerNumbers=[ground_point, hub.point(mbs, hp.wheel_centre)],
            stiffness=[0.0, 0.0, k], damping=[0.0, 0.0, c], springForceUserFunction=tyre))
        sensors["tyre"] = mbs.AddSensor(SensorObject(objectNumber=tyre_obj, storeInternal=True,
                                                     writeToFile=False, outputVariableType=_OUT.Force))
        sensors["wheel"] = mbs.AddSensor(SensorBody(
            bodyNumber=hub.body, localPosition=list(hp.wheel_centre - hub.reference),
            storeInternal=True, writeToFile=False, outputVariableType=_OUT.Position))
        sensors["hub_rotation"] = mbs.AddSensor(SensorNode(
            nodeNumber=mbs.GetObject(hub.body)["nodeNumber"], storeInternal=True,
            writeToFile=False, outputVariableType=_OUT.RotationMatrix))
        return CornerHandles(hub, upper, tie, arm, sensors, static_load, Al)

    def _wheel_down_sense(self) -> float:
        """+1 or -1: the sign of a rotation of the upper arm about its pivot axis (rear minus
        front) that moves its ball joint down."""
        hp = self.hp
        lever = hp.upper_ball - hp.upper_front
        return 1.0 if np.cross(hp.upper_axis, lever)[2] < 0 else -1.0

    def _tie_rod_rubber(self, mbs: exu.MainSystem, chassis: Body, tie: Body) -> None:
        """Four linear springs between the tie rod's inner end and the body: two at the end
        point at +-45 deg to the rod in the plane of the rod and e2 (they hold the end along the
        rod and along e2), two tangential ones along e1 at +-radius along e2 from the axis (they
        hold it along e1 and hold the rod's spin). None resists the rod's swing about its inner
        end: the rubber acts as the rack end's ball joint, not as a clamp."""
        hp, r = self.hp, self.rates
        rod = unit(hp.tie_inner - hp.tie_outer)          # along the rod, towards the rack
        e1 = unit(np.cross(rod, [0.0, 0.0, 1.0]))         # horizontal, across the rod
        e2 = np.cross(rod, e1)
        end = hp.tie_inner
        springs = ((end, unit(rod + e2)), (end, unit(rod - e2)),
                   (end + r.rubber_radius * e2, e1), (end - r.rubber_radius * e2, -e1))
        for on_rod, direction in springs:
            on_body = on_rod + r.rubber_length * direction
            mbs.AddObject(ObjectConnectorSpringDamper(
                markerNumbers=[chassis.point(mbs, on_body), tie.point(mbs, on_rod)],
                referenceLength=r.rubber_length, stiffness=r.rubber_stiffness))

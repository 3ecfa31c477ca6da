"""The detailed corner's spinning wheel: its body, the spin joint on the hub carrier, the brake
and drive torques, and the one interface through which the road (or a measurement) loads it.

- The wheel (tyre, rim, brake disc, wheel hub: what spins) is its own rigid body, centred at the
  wheel centre, on a revolute joint about the hub carrier's spin axis; the hub part of the parts
  artifact (hub with wheel) is split so that carrier + wheel keep its mass, centre and inertia
  (:func:`split_hub`).
- Brake torque: between the wheel and the hub carrier (the caliper sits on the knuckle: its
  reaction goes into the knuckle and from there into the arms). Drive torque: between the wheel
  and the body (front-wheel drive: the driveshaft from the final drive on the body, through two
  constant-velocity joints that pass torque about the shaft only). Both are inputs,
  :class:`WheelTorques` (functions of time; issue 20's driver sets them).
- What acts on the wheel from outside is a :class:`WheelLoad`: one Exudyn connector between the
  ground and the wheel calls its :meth:`WheelLoad.wrench` with the wheel's state and applies the
  force and moment it returns at the wheel centre. :class:`SlipTyre` is the radial-spring
  tyre's normal load with the Magic Formula's slip forces. (Measured wheel-centre forces, the
  ``wheel_forces`` events, act on a hub that carries its wheel instead:
  :mod:`models.vehicle.wheel_force_input`, since a transducer's My reaches the hub through the
  brake.)

Slip kinematics (Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. 2012, sec. 1.2 and 4.3.2; the
TYDEX W-axis system of ISO 8855): at the effective contact point C with road normal n (the
radial-spring fan's resultant direction: the effective road plane), the wheel's spin axis a
gives the W axes x_W = a x n / |a x n| (heading in the road plane), y_W = n x x_W, and the
inclination (camber) angle gamma = asin(a . n). The velocity of C, moving with the hub carrier,
relative to the road (which moves under the body at the event's speed U):
V = v_centre + omega_perp x (C - centre) + (U, 0, 0); V_x = V . x_W, V_y = V . y_W; the spin
Omega = omega . a. Slip ratio kappa = -(V_x - Omega R_e) / |V_x|, slip angle
tan alpha = V_y / |V_x| (ISO: alpha > 0 when C moves to the wheel's left; the lateral force then
pushes right). Steer and camber enter through a; the fan itself stays in the vehicle's x-z plane.

First-order transient (Pacejka 2012, sec. 7.2, the single-contact-point relaxation of the slip,
written in the slip velocities as MF-Tyre 5.2 does):
sigma_kappa dkappa'/dt + |V_x| kappa' = -(V_x - Omega R_e) and
sigma_alpha dq'/dt + |V_x| q' = V_y with q' = tan alpha', the relaxation lengths sigma from the
property file at the last converged load; the Magic Formula is evaluated at (kappa', alpha').
Each force evaluation advances the states from the last converged step over the step being
solved with that evaluation's kinematics (the exact exponential for inputs held over the step,
which holds at standstill too: the form in -V_sx has no 1/|V_x|), and a converged step keeps
them: implicit in the slip, so Newton's Jacobian sees the spin's and the contact velocity's
effect on the force. (Advanced explicitly, once a step with the last step's kinematics, the
lightly damped spin-slip mode of a braked wheel on its compliant corner grew into a limit
cycle: 800 N m of brake at 10 m/s, slip ratio -0.36 to +0.19.) The state is the contact point's
deflection u = sigma kappa' (v = sigma_alpha tan alpha'): when the load, and with it sigma, changes
from one step to the next the deflection is kept, not the slip, and off the road it is zero (the
carcass springs back). Keeping the slip instead made deflection out of nothing: a wheel landing
after a pothole at low load (sigma 0.04 m) carried its saturated slip onto the full load
(sigma 0.9 m), and the full vehicle's wheels then spun between -38 and 56 rad/s at 3 m/s.

The effective rolling radius R_e is the property file's at the current load, shifted by the
difference between the fan's free radius and the file's UNLOADED_RADIUS: the radial-spring tyre
governs the geometry (loaded radius, normal load, vertical rate), the file the slip forces, the
moments, the relaxation lengths and the rolling radius's drop under load.

The static solve (the road gated shut) finds the corner rolling steadily at the event's speed:
the slip states held at zero, the Magic Formula at that speed, the spin held by a stiff spin
lock (:data:`SPIN_LOCK`; nothing else holds the spin coordinate); the event then starts with
the wheel spinning at U / R_e(static load) about its axis. Left out: turn slip, the tyre's own
gyroscopic couple, mirroring of the property file for the other side of the car (the file is
used as measured, whatever its TYRESIDE), a lateral extent of the contact patch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Protocol

import exudyn as exu
import numba
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction
from exudyn.itemInterface import (
    LoadMassProportional,
    MarkerBodyMass,
    MarkerBodyRigid,
    NodeGenericData,
    NodeRigidBodyRxyz,
    ObjectConnectorRigidBodySpringDamper,
    ObjectConnectorTorsionalSpringDamper,
    ObjectGround,
    ObjectJointRevoluteZ,
    ObjectRigidBody,
    SensorObject,
)
from exudyn.rigidBodyUtilities import HomogeneousTransformation, RotationMatrix2RotXYZ

from models.config.params import Params
from models.runtime.errors import InputError
from models.vehicle.magic_formula import mf_forces
from models.vehicle.sensors import stored_sensor
from models.vehicle.tyre import TyreOnProfile, fan_contact, surface_contact

_OUT = exu.OutputVariableType
# The wheel node's frame at the design position: local x forward, local z on the spin axis
# (vehicle y), so that the unbounded spin is the Tait-Bryan node's last angle (its middle angle,
# a rotation about local y, would be singular at 90 deg).
WHEEL_FRAME = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
# N m/rad: holds the spin while the road is gated shut (the static solve: nothing else holds the
# spin coordinate, the Jacobian would be singular); a 20 N m rolling-resistance torque then
# turns the wheel by 2 mrad, which the event starts from.
SPIN_LOCK = 1e4
DRIVES = ("driveshaft", "none")  # [wheel] drive
STATE = 23  # length of the slip tyre's state vector (:func:`slip_contact`)


# -- data -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WheelSpec:
    """The spinning wheel (vehicle file ``[wheel]``, SI): ``mass`` (kg) and inertias (kg m^2)
    about the spin axis and a diameter, both through the wheel centre; ``brake_lock_speed``
    (rad/s): the brake's friction torque is its command times tanh(slip speed / this) (a
    regularised Coulomb law: the command at speed, zero at rest, no reversal at lock);
    ``driven``: a driveshaft drives this wheel (``drive = "driveshaft"``: front-wheel drive;
    "none": a trailing wheel)."""

    mass: float
    spin_inertia: float
    transverse_inertia: float
    brake_lock_speed: float
    driven: bool

    @classmethod
    def from_params(cls, p: Params) -> "WheelSpec | None":
        """``[wheel]``, or None for a corner whose hub carries its wheel (no spin)."""
        if not p.has("wheel"):
            return None
        w = p.section("wheel")
        driven = w.text("drive", choices=DRIVES) == "driveshaft"
        return cls(
            w.quantity("mass", "kg", positive=True),
            w.quantity("spin_inertia", "kg m^2", positive=True),
            w.quantity("transverse_inertia", "kg m^2", positive=True),
            w.quantity("brake_lock_speed", "1/s", positive=True),
            driven,
        )

    def inertia(self) -> np.ndarray:
        """Inertia (3, 3) kg m^2 about the wheel centre in vehicle axes at design (spin on y)."""
        return np.diag([self.transverse_inertia, self.spin_inertia, self.transverse_inertia])


def split_hub(
    mass: float,
    centre_of_mass: np.ndarray,
    inertia: np.ndarray,
    wheel: WheelSpec,
    wheel_centre: np.ndarray,
    file=None,
) -> tuple[float, np.ndarray, np.ndarray]:
    """The hub carrier: the hub part (hub with wheel: ``mass`` kg, centre m, ``inertia`` (3, 3)
    kg m^2 about its centre, vehicle axes) less the wheel at ``wheel_centre``, so that carrier
    and wheel together keep the part's mass, centre and inertia (parallel-axis theorem both
    ways). Returns (mass, centre, inertia about its centre); InputError (``file``,
    ``wheel.mass``) if what is left is not a body (mass or inertia not positive)."""

    def shift(m: float, d: np.ndarray) -> np.ndarray:  # m (|d|^2 I - d d^T)
        return m * (d @ d * np.eye(3) - np.outer(d, d))

    c = np.asarray(centre_of_mass, float)
    wc = np.asarray(wheel_centre, float)
    m = mass - wheel.mass
    if m <= 0.0:
        raise InputError(file, "wheel.mass", f"less than the hub part's {mass:g} kg", wheel.mass)
    cc = (mass * c - wheel.mass * wc) / m
    J = np.asarray(inertia, float) - wheel.inertia() - shift(wheel.mass, wc - c) - shift(m, cc - c)
    if np.linalg.eigvalsh(0.5 * (J + J.T)).min() <= 0.0:
        raise InputError(
            file,
            "wheel.spin_inertia",
            "a wheel lighter than the hub part in every axis (the carrier's inertia positive)",
            f"{wheel.spin_inertia:g} kg m^2 of the part's {np.diag(inertia).round(3).tolist()}",
        )
    return m, cc, J


@dataclass(frozen=True)
class WheelTorques:
    """The torques the driver puts on the wheel, each a function of the event's time t (s) ->
    N m, or None for none. ``brake``: the brake's torque command (>= 0), acting against the
    wheel's spin relative to the hub carrier, reacting on the carrier. ``drive``: the
    driveshaft's torque about the spin axis (positive drives forward), reacting on the body.
    Both act only once the road's gate is open (not in the static solve). Either may instead be
    a named ``exudyn.symbolic.Real`` (N m) whose value its owner sets before each step, zero
    until the gate opens: the torque is then a compiled symbolic user function, no Python call
    in the solve (Exudyn's call of a Python user function costs about 2.3 us, and the brakes
    and drives were asked 41 000 times a simulated second)."""

    brake: Callable[[float], float] | exu.symbolic.Real | None = None
    drive: Callable[[float], float] | exu.symbolic.Real | None = None


class WheelLoad(Protocol):
    """What acts on the spinning wheel from outside (the road through a tyre, or measured
    wheel-centre forces). The wheel's state comes as Exudyn gives it to the connector between
    the ground point (the design contact patch) and the wheel centre, all in vehicle axes:
    ``d`` the wheel centre relative to the ground point (m), ``v`` its velocity (m/s), ``w`` the
    wheel's angular velocity (rad/s), ``rot`` its frame's Tait-Bryan angles (rad; local z the
    spin axis: the third column of Rx(a) Ry(b) Rz(c))."""

    def wrench(self, t: float, d, v, w, rot) -> list[float]:
        """Minus the force (N) and moment (N m) on the wheel at its centre, vehicle axes: the
        six floats Exudyn's connector takes from its user function (it applies minus them on
        its second marker, the wheel)."""
        ...

    def step_done(self, t: float, d, v, w, rot) -> None:
        """Called once after each converged step (and at the end of the static solve)."""
        ...

    def initial_spin(self) -> float:
        """Spin (rad/s) the wheel starts the event with."""
        ...

    def place(self, ground_point: np.ndarray) -> None:
        """The ground point (m, vehicle axes) its connector measures the wheel centre from."""
        ...

    def channels(self, time: np.ndarray) -> dict[str, np.ndarray]:
        """Its channels at ``time`` (s; row 0 the static state), keys without the station:
        ``wheel_spin`` (rad/s), ``slip_ratio``, ``slip_angle`` (rad)."""
        ...


# -- the slip tyre ------------------------------------------------------------------------------
@numba.njit(cache=True)
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@numba.njit(cache=True)
def slip_contact(
    line, kinematics, road_speed: float, fan_speed: float, fan, lock: float, out
) -> None:
    """The slip tyre's contact state, and its force and moment on the wheel but the Magic
    Formula's (:func:`slip_apply` adds those), into ``out``: 0-5 force (N) and moment (N m) at
    the wheel centre, vehicle axes; 6 normal load Fz (N, 0 out of contact); 7, 8 V_x, V_y (m/s,
    contact point relative to the road, W axes); 9 spin Omega (rad/s); 10 inclination gamma
    (rad); 11-13 the contact point from the centre (m); 14-16 x_W, 17-19 y_W, 20-22 n.

    The wheel's state (:class:`WheelLoad`) as numbers: ``line`` = (s, cz, h0, h1, x0, dx, z),
    the wheel centre's position s (m) along the road line the fan rolls on, whose direction in
    the road plane is the heading (h0, h1) (vehicle axes, unit), its height cz (m) above the
    road's datum and the line's heights z(x0 + i dx) (m) (:meth:`FanRoad.contact`);
    ``kinematics`` = (vx, vy, vz, wx, wy, wz, ra, rb, rc), the wheel centre's velocity (m/s),
    the wheel's angular velocity (rad/s) and its Tait-Bryan angles (rad); ``road_speed`` (m/s)
    the speed at which the road moves backwards (-x) under the model's frame, for the slip,
    ``fan_speed`` for the fan's damping (0 while gated shut); ``fan`` = (free radius m, rays,
    damping time s): the fan over the line as :func:`models.vehicle.tyre.fan_contact` (its Fx
    along the heading; ``rays`` (4, n): sin, cos and tan of the rays' angles, their weights),
    with Kelvin-Voigt damping (as :meth:`models.vehicle.tyre.TyreOnProfile.force`); ``lock``
    (N m/rad) the spin lock."""
    s, cz, h0, h1, x0, dx, z = line
    vx, vy, vz, wx, wy, wz, ra, rb, rc = kinematics
    free_radius, rays, damping_time = fan
    sin_t, cos_t, tan_t, weight = rays[0], rays[1], rays[2], rays[3]
    for i in range(STATE):
        out[i] = 0.0
    fx, fz, px, pz = fan_contact(s, cz, x0, dx, z, free_radius, sin_t, cos_t, tan_t, weight)
    if fz > 0.0 and damping_time > 0.0:
        eps = 1e-4  # s: forward difference of F along the motion (1 mm at 10 m/s)
        gx, gz, _, _ = fan_contact(
            s + ((fan_speed + vx) * h0 + vy * h1) * eps,
            cz + vz * eps,
            x0,
            dx,
            z,
            free_radius,
            sin_t,
            cos_t,
            tan_t,
            weight,
        )
        k = damping_time / eps
        fx += k * (gx - fx)
        fz += k * (gz - fz)
    cb = math.cos(rb)
    a0, a1, a2 = math.sin(rb), -math.sin(ra) * cb, math.cos(ra) * cb
    omega = wx * a0 + wy * a1 + wz * a2
    out[9] = omega
    out[3] = -lock * rc * a0  # the spin lock, on the wheel about its axis
    out[4] = -lock * rc * a1
    out[5] = -lock * rc * a2
    if fz <= 0.0:
        return
    fn = math.sqrt(fx * fx + fz * fz)
    # road normal: the fan's resultant direction (in the vertical plane of the heading)
    n0, n1, n2 = fx * h0 / fn, fx * h1 / fn, fz / fn
    xw0, xw1, xw2 = _cross(a0, a1, a2, n0, n1, n2)
    norm = math.sqrt(xw0 * xw0 + xw1 * xw1 + xw2 * xw2)
    xw0, xw1, xw2 = xw0 / norm, xw1 / norm, xw2 / norm
    yw0, yw1, yw2 = _cross(n0, n1, n2, xw0, xw1, xw2)
    # the contact point moving with the carrier (the wheel's rotation but its spin), relative
    # to the road
    p0, p1 = px * h0, px * h1
    c0, c1, c2 = _cross(wx - omega * a0, wy - omega * a1, wz - omega * a2, p0, p1, pz)
    V0, V1, V2 = vx + c0 + road_speed, vy + c1, vz + c2
    out[0] = fx * h0
    out[1] = fx * h1
    out[2] = fz
    out[6] = fn
    out[7] = V0 * xw0 + V1 * xw1 + V2 * xw2
    out[8] = V0 * yw0 + V1 * yw1 + V2 * yw2
    out[10] = math.asin(min(1.0, max(-1.0, a0 * n0 + a1 * n1 + a2 * n2)))
    out[11], out[12], out[13] = p0, p1, pz
    out[14], out[15], out[16] = xw0, xw1, xw2
    out[17], out[18], out[19] = yw0, yw1, yw2
    out[20], out[21], out[22] = n0, n1, n2


@numba.njit(cache=True)
def slip_apply(out, fx: float, fy: float, mz: float, mx: float, my: float) -> None:
    """Add the Magic Formula's forces (N) in the road plane at the contact point and its
    moments (N m) about the W axes (ISO 8855 / TYDEX W) to the wrench ``out[0:6]`` of
    :func:`slip_contact`'s state ``out``."""
    for i in range(3):
        f = fx * out[14 + i] + fy * out[17 + i]
        out[i] += f
        out[3 + i] += mx * out[14 + i] + my * out[17 + i] + mz * out[20 + i]
    sx = fx * out[14] + fy * out[17]
    sy = fx * out[15] + fy * out[18]
    sz = fx * out[16] + fy * out[19]
    m0, m1, m2 = _cross(out[11], out[12], out[13], sx, sy, sz)
    out[3] += m0
    out[4] += m1
    out[5] += m2


@numba.njit(cache=True)
def relax(state: float, drive: float, speed: float, length: float, step: float) -> float:
    """One step of length dq/dt + speed q = drive (speed >= 0, m/s; length m; step s) with the
    inputs frozen over the step: the exact exponential update, h / length at standstill."""
    if speed > 1e-9:
        phi = -math.expm1(-speed * step / length) / speed
    else:
        phi = step / length
    return state + phi * (drive - speed * state)


@numba.njit(cache=True)
def slip_wrench(
    line, kinematics, road_speed: float, fan_speed: float, fan, lock: float, slip, law, out
) -> tuple[float, float]:
    """The slip tyre's whole evaluation in one compiled call (one dispatch from Python instead
    of five, about 40 % less time per evaluation; docs/benchmarks.md): :func:`slip_contact`
    (its arguments, the same ``out``), the transient slip advanced over the step with this
    evaluation's kinematics (:func:`relax`), then the Magic Formula's forces and moments added
    (:func:`slip_apply`). ``slip`` = (kappa, tan alpha) at the last converged step, the step
    (s), the effective rolling radius (m) and the relaxation lengths sigma_kappa, sigma_alpha
    (m); ``law`` = (coefficients, out_of_range) of
    :func:`models.vehicle.magic_formula.mf_forces`. Returns the transient slip ratio and tan
    of the slip angle at the step's end."""
    slip_contact(line, kinematics, road_speed, fan_speed, fan, lock, out)
    kappa, tan_alpha, step, rolling_radius, sigma_kappa, sigma_alpha = slip
    coefficients, out_of_range = law
    fz = out[6]
    if fz > 0.0 and step > 0.0:  # the states at the step's end from its kinematics
        speed = abs(out[7])
        kappa = relax(kappa, out[9] * rolling_radius - out[7], speed, sigma_kappa, step)
        tan_alpha = relax(tan_alpha, out[8], speed, sigma_alpha, step)
    if fz > 0.0:
        fx, fy, mz, mx, my = mf_forces(
            coefficients, fz, kappa, math.atan(tan_alpha), out[10], out[7], out_of_range
        )
        slip_apply(out, fx, fy, mz, mx, my)
    return kappa, tan_alpha


@numba.njit(cache=True)
def surface_slip_wrench(
    z, g, tab, X, Y, cz, ra, rb, half_length, kinematics, road_speed, fan_speed, fan, lock, slip,
    law, out
) -> tuple[float, float]:  # fmt: skip
    """:func:`slip_wrench` on the line :func:`models.vehicle.tyre.surface_contact` finds on a
    road surface (its arguments first, as :meth:`~models.vehicle.tyre.FanRoad.surface_query`
    gives them), in one compiled call: one dispatch from Python instead of two and the line's
    heights never boxed into an array (about 5 us less an evaluation, docs/benchmarks.md)."""
    line = surface_contact(z, g, tab, X, Y, cz, ra, rb, half_length)
    return slip_wrench(line, kinematics, road_speed, fan_speed, fan, lock, slip, law, out)


def _keep_deflection(state: float, old: float, new: float) -> float:
    """The transient slip (-) that keeps the contact point's deflection u = sigma state (m)
    when the relaxation length changes from ``old`` to ``new`` (m) with the load: the carcass
    deflection is the physical state (Pacejka 2012, sec. 7.2: kappa' = u / sigma_kappa,
    tan alpha' = v / sigma_alpha), so a load change does not create deflection. Unchanged
    where either length is zero (no lag)."""
    return state * old / new if old > 0.0 and new > 0.0 else state


class SlipTyre:
    """The radial-spring tyre (normal load, contact point, road plane) with a Magic Formula's
    slip forces on a spinning wheel: a :class:`WheelLoad`.

    road: the profile with its fan (:class:`models.vehicle.tyre.TyreOnProfile`, sized by the
    corner); law: the property file's formula (``coefficients``, ``unloaded_radius``,
    ``relaxation_lengths(fz)``, ``effective_rolling_radius(fz)``); kernel: its compiled
    ``mf_forces``; static_load (N): the normal load the wheel's initial spin is set for."""

    def __init__(self, road: TyreOnProfile, law, kernel, static_load: float) -> None:
        if road.tyre is None:
            raise ValueError("the slip tyre needs the road's fan (TyreOnProfile.set_tyre)")
        if kernel is not mf_forces:
            raise ValueError("the slip tyre's compiled evaluation (slip_wrench) runs mf_forces")
        self.road, self.law = road, law
        fan = road.tyre
        rays = np.ascontiguousarray(np.vstack([road._sin, road._cos, road._tan, road._w]))
        self._fan = (fan.free_radius, rays, fan.damping_time)
        self.coefficients = np.ascontiguousarray(law.coefficients, dtype=np.float64)
        self.out_of_range = np.zeros(4, dtype=np.int64)
        self._law = (self.coefficients, self.out_of_range)
        self.static_load = float(static_load)
        self.kappa = 0.0  # transient slip ratio at the last converged step
        self.tan_alpha = 0.0  # tan of the transient slip angle there
        self._step_states = (0.0, 0.0)  # both at the end of the step being solved
        # the relaxation lengths (m) and the rolling radius (m) at the last converged load
        self._sigma = tuple(map(float, law.relaxation_lengths(self.static_load)))
        self._re = self.rolling_radius(self.static_load)
        self._out = np.zeros(STATE)
        self._key: tuple | None = None  # the state of the last evaluation
        self._applied: list[float] | None = None  # its connector list (:meth:`wrench`)
        self._last_t: float | None = None
        # the channels' rows by the time of their step (ns): where Newton fails, Exudyn halves
        # the step, so converged steps need not fall on the output times
        self._rows: dict[int, tuple[float, float, float]] = {}

    def rolling_radius(self, fz: float) -> float:
        """R_e (m) at normal load ``fz`` (N): the file's drop below its free radius, from the
        fan's free radius (the module's docstring)."""
        drop = self.law.unloaded_radius - float(self.law.effective_rolling_radius(fz))
        return self.road.tyre.free_radius - drop

    def initial_spin(self) -> float:
        return self.road.speed / self.rolling_radius(self.static_load)

    def place(self, ground_point: np.ndarray) -> None:
        self.road.place(ground_point)

    def _evaluate(self, t: float, d, v, w, rot) -> np.ndarray:
        gate = self.road.gate.open
        # Exudyn asks again with the same state about half the time (the post-Newton call,
        # the sensors): the last evaluation stands for its state. step_done keeps it past the
        # slip states' update, so the force sensor, asked after the step at its converged
        # state, records the force the step applied (a re-evaluation with the updated states
        # differed by the relaxation lengths' change with the load); the next step's state,
        # at a later time, is another key. Exudyn hands each as a list of 3 (not sliced: about
        # 0.5 us a call)
        key = (t, gate, *d, *v, *w, *rot)
        if key == self._key:
            return self._out
        self._key = key
        self._applied = None  # the connector's list of this evaluation, made when asked
        r = self.road
        speed = r.road_speed(t)
        h = t - (self._last_t or 0.0) if gate else 0.0
        args = (
            key[5:],  # the contact point's velocity, the wheel's angular velocity, its angles
            speed,
            speed if gate else 0.0,
            self._fan,
            0.0 if gate else SPIN_LOCK,
            (self.kappa, self.tan_alpha, h, self._re, self._sigma[0], self._sigma[1]),
            self._law,
            self._out,
        )
        query = r.surface_query(t, d, rot)
        if query is None:
            self._step_states = slip_wrench(r.contact(t, d, rot), *args)
        else:
            self._step_states = surface_slip_wrench(*query, *args)
        return self._out

    def wrench(self, t: float, d, v, w, rot) -> list[float]:
        out = self._evaluate(t, d, v, w, rot)
        if self._applied is None:  # once an evaluation (a third of the calls ask again)
            self._applied = [-f for f in out[:6].tolist()]  # as -out[:6], 0.5 us less
        return self._applied

    def step_done(self, t: float, d, v, w, rot) -> None:
        """Keep the transient slip of the step just converged (gate open), take the relaxation
        lengths and the rolling radius at its load for the next step, record the channels'
        row (row 0 while gated shut: the static state). Its evaluation at the converged state,
        with the step's slip states, stays the answer for that state (:meth:`_evaluate`)."""
        o = self._evaluate(t, d, v, w, rot)
        fz, vx, vy, omega = o[6:10].tolist()  # floats: the same arithmetic as numpy's scalars
        kappa = alpha = 0.0
        states = self._step_states
        if fz > 0.0:
            self._re = self.rolling_radius(fz)
            sigma = tuple(map(float, self.law.relaxation_lengths(fz)))
            states = tuple(map(_keep_deflection, states, self._sigma, sigma))
            self._sigma = sigma
            if abs(vx) > 1e-9:
                kappa = (omega * self._re - vx) / abs(vx)
                alpha = math.atan(vy / abs(vx))
        else:  # off the road the carcass springs back: no deflection, no transient slip
            states = (0.0, 0.0)
        if not self.road.gate.open:
            self._last_t = None
            self._rows[0] = (omega, kappa, alpha)
            return
        self._last_t = t
        self.kappa, self.tan_alpha = states
        self._rows[round(t * 1e9)] = (omega, kappa, alpha)

    def channels(self, time: np.ndarray) -> dict[str, np.ndarray]:
        """Linear between the converged steps (exact at every output time the solver stepped
        on; row 0 the static state)."""
        keys = np.array(sorted(self._rows))
        rows = np.array([self._rows[int(k)] for k in keys])
        at = np.asarray(time) * 1e9
        if at[0] < keys[0] - 0.5 or at[-1] > keys[-1] + 0.5:
            raise RuntimeError(
                f"the slip tyre recorded {keys[0] * 1e-9:g} to {keys[-1] * 1e-9:g} s, not "
                f"{time[0]:g} to {time[-1]:g} s"
            )
        out = [np.interp(at, keys, rows[:, i]) for i in range(3)]
        return {"wheel_spin": out[0], "slip_ratio": out[1], "slip_angle": out[2]}


# -- the wheel in the model -----------------------------------------------------------------------
@dataclass
class WheelHandles:
    """The wheel in a model: its node and body, the load's connector and its sensor (ForceLocal:
    minus the force on the wheel, N, vehicle axes), the load itself."""

    node: int
    body: int
    connector: int
    force_sensor: int
    load: WheelLoad
    symbolic: list = field(default_factory=list)  # its symbolic user functions, kept alive


def add_wheel(
    mbs: exu.MainSystem,
    spec: WheelSpec,
    centre: np.ndarray,
    carrier: tuple[int, np.ndarray],
    body: tuple[int, np.ndarray],
    contact_patch: np.ndarray,
    load: WheelLoad,
    torques: WheelTorques,
    gate,
    gravity: float,
    rates: tuple[float, ...] = (0.0,) * 6,
    rotation: np.ndarray | None = None,
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> WheelHandles:
    """Add the spinning wheel at ``centre`` (m) on the hub carrier and its load.

    carrier, body: (object number, node reference point m) of the hub carrier and of the car
    body; ``contact_patch`` (m): the ground point the load's connector measures from; ``gate``
    the road's gate (the torques act only while it is open); ``gravity`` m/s^2; ``rates`` the
    load's stiffness (N/m) and damping (N s/m) along x, y, z for Newton's Jacobian (Exudyn
    builds the connector's Jacobian from its matrices, not from the user function: without
    the tyre's vertical rate there, a flat-road step takes 2-3 iterations instead of 1);
    ``rotation`` the wheel's orientation at design relative to the vehicle axes (steer and
    camber; default none: the spin axis on y) with the carrier at its reference orientation;
    ``velocity`` the wheel centre's initial velocity (m/s, the carrier's)."""
    c = np.asarray(centre, float)
    frame = WHEEL_FRAME if rotation is None else np.asarray(rotation, float) @ WHEEL_FRAME
    node = mbs.AddNode(
        NodeRigidBodyRxyz(
            referenceCoordinates=list(c) + list(RotationMatrix2RotXYZ(frame)),
            # the spin as the rate of the last angle: about the spin axis wherever the static
            # solve put it (consistent with the joint)
            initialVelocities=list(velocity) + [0.0, 0.0, load.initial_spin()],
        )
    )
    J = WHEEL_FRAME.T @ spec.inertia() @ WHEEL_FRAME  # in the wheel's own frame
    wheel = mbs.AddObject(
        ObjectRigidBody(
            mass=spec.mass,
            nodeNumber=node,
            inertia=[J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]],
        )
    )
    mbs.AddLoad(
        LoadMassProportional(
            markerNumber=mbs.AddMarker(MarkerBodyMass(bodyNumber=wheel)),
            loadVector=[0.0, 0.0, -gravity],
        )
    )

    def marker(obj: int, reference: np.ndarray, rotation: np.ndarray) -> int:
        return mbs.AddMarker(
            MarkerBodyRigid(
                bodyNumber=obj, localHT=HomogeneousTransformation(rotation, list(c - reference))
            )
        )

    on_wheel = marker(wheel, c, np.eye(3))
    on_carrier = marker(carrier[0], carrier[1], frame)
    # the wheel first: the joint keeps the z axis of its first marker normal to the x and y axes
    # of its second, so its equations see the spin axis and the carrier only, not the spin angle
    # (with the carrier first the constraint Jacobian turns with the wheel, and Newton needs a
    # new Jacobian every other step)
    mbs.AddObject(ObjectJointRevoluteZ(markerNumbers=[on_wheel, on_carrier]))
    lock = spec.brake_lock_speed
    symbolic: list = []
    if torques.brake is not None:
        brake = torques.brake

        def brake_torque(mbs, t, item, rotation, omega, k, d, offset):
            # Exudyn applies minus this on the wheel (marker 1): against its relative spin
            if isinstance(brake, exu.symbolic.Real):
                return brake * exu.symbolic.tanh(omega / lock)
            return brake(t) * math.tanh(omega / lock) if gate.open else 0.0

        _torque(mbs, [on_carrier, on_wheel], brake_torque, brake, symbolic)
    if torques.drive is not None:
        if not spec.driven:
            raise ValueError("a drive torque on a wheel without a driveshaft ([wheel] drive)")
        drive = torques.drive

        def drive_torque(mbs, t, item, rotation, omega, k, d, offset):
            if isinstance(drive, exu.symbolic.Real):
                return -drive
            return -drive(t) if gate.open else 0.0

        _torque(mbs, [marker(body[0], body[1], frame), on_wheel], drive_torque, drive, symbolic)
    load.place(contact_patch)
    ground = mbs.AddObject(ObjectGround(referencePosition=list(contact_patch)))
    on_ground = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))

    def wrench(mbs, t, item, d, rot, v, w, K, D, r0, r1, offset):
        # Exudyn applies minus the returned force and moment on marker 1 (the wheel)
        return load.wrench(t, d, v, w, rot)

    def step_done(mbs, t, item, data, d, rot, v, w, K, D, r0, r1, offset):
        load.step_done(t, d, v, w, rot)
        return [0.0, -1.0, 0.0]  # no discontinuity, no step-size advice, the data unchanged

    data = mbs.AddNode(NodeGenericData(initialCoordinates=[0.0], numberOfDataCoordinates=1))
    connector = mbs.AddObject(
        ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[on_ground, on_wheel],
            nodeNumber=data,
            stiffness=np.diag(list(rates[:3]) + [0.0] * 3).tolist(),
            damping=np.diag(list(rates[3:]) + [0.0] * 3).tolist(),
            springForceTorqueUserFunction=wrench,
            postNewtonStepUserFunction=step_done,
        )
    )
    sensor = stored_sensor(mbs, SensorObject, _OUT.ForceLocal, objectNumber=connector)
    return WheelHandles(node, wheel, connector, sensor, load, symbolic)


def _torque(mbs: exu.MainSystem, markers: list[int], law, source, keep: list) -> None:
    """A torsional spring-damper between ``markers`` whose torque (N m) is ``law`` (its user
    function's signature): a Python user function, or recorded as a symbolic one when
    ``source`` is a symbolic variable (:class:`WheelTorques`; appended to ``keep``)."""
    if not isinstance(source, exu.symbolic.Real):
        mbs.AddObject(
            ObjectConnectorTorsionalSpringDamper(
                markerNumbers=markers, springTorqueUserFunction=law
            )
        )
        return
    obj = mbs.AddObject(ObjectConnectorTorsionalSpringDamper(markerNumbers=markers))
    symbolic = CreateSymbolicUserFunction(
        mbs, law, "springTorqueUserFunction", exu.ObjectIndex(obj)
    )
    mbs.SetObjectParameter(obj, "springTorqueUserFunction", symbolic)
    keep.append(symbolic)

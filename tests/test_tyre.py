"""The radial-spring tyre (models/vehicle/tyre.py) against an independent integration of the same model.

Reference: for a wheel centre (s, zc), each ray's contact distance rho(theta) is found by a root
search (scipy brentq) on the polyline road, and F = integral of k_r sqrt(R0 - rho) (-sin, cos)
d theta by adaptive quadrature (scipy quad) -- not the compiled fan's ray walk and spring sum.
The quasi-static check runs the tyre through Exudyn: a wheel-centre mass held fore-aft, loaded by
the static corner load and heavily damped vertically, rolled slowly over a 50 mm step and a
20 mm cleat; the tyre force Exudyn applies is compared with the reference at the recorded wheel
centre positions.
"""

from __future__ import annotations

import math

import exudyn as exu
import numpy as np
import pytest
from exudyn.itemInterface import (
    CoordinateConstraint,
    LoadCoordinate,
    MarkerNodeCoordinate,
    MarkerNodePosition,
    NodePoint,
    NodePointGround,
    ObjectConnectorCartesianSpringDamper,
    ObjectConnectorCoordinateSpringDamper,
    ObjectMassPoint,
    SensorNode,
    SensorObject,
)
from scipy.integrate import quad
from scipy.optimize import brentq

from models.road.events import RoadGate
from models.vehicle.solve import settings
from models.vehicle.tyre import RadialSpringTyre, TyreOnProfile

LOAD, HEIGHT, RATE = 5729.0, 0.325, 239e3  # N, m, N/m: the MPV corner's static state
TYRE = RadialSpringTyre.for_static_load(
    LOAD, HEIGHT, RATE, math.radians(60), math.radians(0.5), 0.0
)


def profile(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """A 50 mm step at x = 1 m, or a 20 mm x 25 mm cleat at x = 1 m; 1 mm samples, walls one
    sample wide (as the event builders make them)."""
    x = np.round(np.arange(0.0, 2.0 + 1e-9, 1e-3), 9)
    if kind == "step":
        z = np.where(x >= 1.0, 0.05, 0.0)
    else:
        z = np.where((x >= 1.0) & (x <= 1.025), 0.02, 0.0)
    return x, z


def reference(s: float, zc: float, x: np.ndarray, z: np.ndarray, tyre=TYRE) -> np.ndarray:
    """(Fx, Fz) of the continuous radial-spring model by root search and quadrature (N)."""
    R = tyre.free_radius

    def road(u):
        return np.interp(u, x, z)

    def rho(theta):
        """Distance along the ray to its FIRST meeting with the road (a ray can pass over an
        edge and meet the road again: scan, then refine the first sign change)."""
        g = lambda r: (zc - r * math.cos(theta)) - road(s + r * math.sin(theta))  # noqa: E731
        r = np.linspace(0.0, R, 1401)  # 0.25 mm: finer than the 1 mm samples
        below = np.flatnonzero((zc - r * math.cos(theta)) - road(s + r * math.sin(theta)) <= 0.0)
        if len(below) == 0:
            return R  # the ray does not reach the road within R
        k = below[0]
        return brentq(g, r[k - 1], r[k], xtol=1e-13) if k > 0 else 0.0

    def f(theta, comp):
        d = R - rho(theta)
        if d <= 0.0:
            return 0.0
        w = tyre.spring_density * math.sqrt(d)
        return -w * math.sin(theta) if comp == 0 else w * math.cos(theta)

    # break points: the angles of the road's corners seen from the centre
    corners = x[np.flatnonzero(np.diff(z) != 0.0)]
    pts = sorted(
        {
            math.atan2(c - s, zc - road(c) - 1e-9)
            for c in np.concatenate([corners, corners + 1e-3])
            if abs(c - s) < R
        }
    )
    a = tyre.half_angle
    pts = [p for p in pts if -a < p < a]
    return np.array(
        [quad(f, -a, a, args=(k,), points=pts or None, limit=400, epsabs=1e-6)[0] for k in (0, 1)]
    )


def test_flat_road_static_state_and_rate():
    x = np.linspace(-1, 1, 2001)
    z = np.zeros_like(x)
    fx, fz = TYRE.force(0.0, HEIGHT, x, z)
    assert fz == pytest.approx(LOAD, rel=1e-12) and abs(fx) < 1e-9 * LOAD
    ref = reference(0.0, HEIGHT, x, z)
    assert ref[1] == pytest.approx(LOAD, rel=2e-3)  # the fan = the integral
    # secant rate at the static load is the given one; the flat-road law is nearly linear
    assert TYRE.free_radius == pytest.approx(HEIGHT + LOAD / RATE, rel=1e-15)
    f_more = TYRE.force(0.0, HEIGHT - 0.01, x, z)[1]
    f_less = TYRE.force(0.0, HEIGHT + 0.01, x, z)[1]
    assert (f_more - f_less) / 0.02 == pytest.approx(RATE, rel=0.03)


def test_lift_off_and_no_pull():
    x, z = profile("step")
    assert TYRE.force(0.5, TYRE.free_radius + 1e-4, x, z) == (0.0, 0.0)
    road = TyreOnProfile(x - 0.5, z, 1.0, RoadGate(open=True))
    road.set_tyre(
        RadialSpringTyre(TYRE.free_radius, TYRE.spring_density, TYRE.half_angle, TYRE.spacing, 0.01)
    )
    # leaving the road fast: the damping would pull, the tyre gives nothing
    assert road.force(0.0, 0.0, TYRE.free_radius - 1e-4, 0.0, 5.0) == (0.0, 0.0)


def quasi_static_run(kind: str, speed: float = 0.1, duration: float = 8.0):
    """Exudyn: wheel-centre mass rolled over the profile at ``speed``; returns s, zc, Fx, Fz."""
    x, z = profile(kind)
    gate = RoadGate()
    road = TyreOnProfile(x - 0.6, z, speed, gate)  # obstacle 0.4 m ahead at t = 0
    road.set_tyre(TYRE)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    g_pos = mbs.AddMarker(MarkerNodePosition(nodeNumber=ground))
    node = mbs.AddNode(NodePoint(referenceCoordinates=[0.0, 0.0, HEIGHT]))
    mbs.AddObject(ObjectMassPoint(mass=40.0, nodeNumber=node))
    for k in (0, 1):  # held fore-aft and sideways
        mbs.AddObject(
            CoordinateConstraint(
                markerNumbers=[
                    mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=k)),
                    mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=k)),
                ]
            )
        )
    zc_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=2))
    mbs.AddLoad(LoadCoordinate(markerNumber=zc_marker, load=-LOAD))
    # a heavy vertical damper to ground keeps the roll quasi-static (no spring: the tyre alone
    # carries the load)
    mbs.AddObject(
        ObjectConnectorCoordinateSpringDamper(
            markerNumbers=[
                mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=2)),
                zc_marker,
            ],
            stiffness=0.0,
            damping=1.0e4,
        )
    )

    def tyre(mbs, t, item, u, v, k, d, offset):
        fx, fz = road.force(t, u[0], u[2], v[0], v[2])
        return [-fx, 0.0, -fz]

    obj = mbs.AddObject(
        ObjectConnectorCartesianSpringDamper(
            markerNumbers=[g_pos, mbs.AddMarker(MarkerNodePosition(nodeNumber=node))],
            stiffness=[RATE, 0.0, RATE],
            damping=[0.0, 0.0, 0.0],
            springForceUserFunction=tyre,
        )
    )
    kept = {"storeInternal": True, "writeToFile": False}  # in memory, no file
    out = exu.OutputVariableType
    f_sensor = mbs.AddSensor(SensorObject(objectNumber=obj, outputVariableType=out.Force, **kept))
    p_sensor = mbs.AddSensor(SensorNode(nodeNumber=node, outputVariableType=out.Position, **kept))
    mbs.Assemble()
    s = settings(1e-3, duration)
    mbs.SolveStatic(s, updateInitialValues=True)
    gate.open = True
    mbs.SolveDynamic(s)
    F = -np.asarray(mbs.GetSensorStoredData(f_sensor))[:, 1:]
    P = np.asarray(mbs.GetSensorStoredData(p_sensor))
    t = P[:, 0]
    return speed * t + 0.6, P[:, 3], F[:, 0], F[:, 2], x, z  # s in the profile's own x


@pytest.mark.parametrize("kind, climbs, pushed_back", [("step", 0.05, 0.1), ("cleat", 0.0, 0.03)])
def test_quasi_static_force_over_step_and_cleat_equals_integration(kind, climbs, pushed_back):
    s, zc, fx, fz, x, z = quasi_static_run(kind)
    assert zc[-1] - zc[0] == pytest.approx(climbs, abs=1e-3)  # rolled over (onto the step)
    assert fx.min() < -pushed_back * LOAD  # the obstacle pushes the wheel back
    rows = np.arange(0, len(s), 160)
    ref = np.array([reference(s[i], zc[i], x, z) for i in rows])
    peak = np.abs(ref).max()
    err = np.abs(np.column_stack([fx[rows], fz[rows]]) - ref).max()
    assert err < 0.01 * peak, (err, peak)

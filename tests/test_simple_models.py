"""The saloon's QVM and FVM in Exudyn against independent linear models built here.

The references are the textbook linear state-space models (paper Fig. 2a/2b) assembled by hand
from models/saloon.toml and integrated by scipy.signal.lsim, driven by the road input the Exudyn
run recorded (its ``<c>.road_z`` channels).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.signal as sig

from models.config.params import Params
from models.road.events import STATIONS, Event, RoadGate, station_roads
from models.vehicle.fvm import build_fvm
from models.vehicle.qvm import build_qvm
from models.vehicle.solve import settings
from stages.simulate import simulate

SALOON = Params.load(Path(__file__).resolve().parents[1] / "models" / "saloon.toml")
G = SALOON.quantity("gravity", "m/s^2")
Q = {
    k: SALOON.quantity(f"qvm.{k}", u)
    for k, u in [
        ("body_mass", "kg"),
        ("wheel_mass", "kg"),
        ("suspension_stiffness", "N/m"),
        ("suspension_damping", "N s/m"),
        ("tyre_stiffness", "N/m"),
    ]
}


def fvm_geometry() -> dict[str, tuple[float, float]]:
    a, b = SALOON.quantity("fvm.cg_to_front_axle", "m"), SALOON.quantity("fvm.cg_to_rear_axle", "m")
    w = SALOON.quantity("fvm.half_track", "m")
    return {"fl": (a, w), "fr": (a, -w), "rl": (-b, w), "rr": (-b, -w)}


def fvm_matrices() -> tuple[np.ndarray, ...]:
    """M, K, D, input B (tyre rates) and output C (body points, wheels) of the 7-DoF model in
    q = [heave z, roll phi (about x), pitch theta (about y), wheels fl, fr, rl, rr]; a body point
    at (x, y) moves z + y phi - x theta."""

    def corner(c: str, field: str, unit: str) -> float:
        return SALOON.quantity(f"fvm.{'front' if c[0] == 'f' else 'rear'}.{field}", unit)

    M = np.diag(
        [
            SALOON.quantity("fvm.body_mass", "kg"),
            SALOON.quantity("fvm.roll_inertia", "kg m^2"),
            SALOON.quantity("fvm.pitch_inertia", "kg m^2"),
        ]
        + [corner(c, "wheel_mass", "kg") for c in STATIONS]
    )
    K, D, B, C = np.zeros((7, 7)), np.zeros((7, 7)), np.zeros((7, 4)), np.zeros((8, 7))
    for i, (c, (x, y)) in enumerate(fvm_geometry().items()):
        T = np.zeros(7)
        T[:3] = [1.0, y, -x]
        T[3 + i] = -1.0
        K += corner(c, "suspension_stiffness", "N/m") * np.outer(T, T)
        D += corner(c, "suspension_damping", "N s/m") * np.outer(T, T)
        K[3 + i, 3 + i] += corner(c, "tyre_stiffness", "N/m")
        B[3 + i, i] = corner(c, "tyre_stiffness", "N/m")
        C[i, :3] = [1.0, y, -x]
        C[4 + i, 3 + i] = 1.0
    return M, K, D, B, C


def qvm_matrices() -> tuple[np.ndarray, ...]:
    k, c, kt = Q["suspension_stiffness"], Q["suspension_damping"], Q["tyre_stiffness"]
    M = np.diag([Q["body_mass"], Q["wheel_mass"]])
    K = np.array([[k, -k], [-k, k + kt]])
    D = np.array([[c, -c], [-c, c]])
    return M, K, D, np.array([[0.0], [kt]]), np.eye(2)


def lsim(M, K, D, B, C, t, u):
    n = len(M)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ D]])
    system = sig.StateSpace(
        A,
        np.vstack([np.zeros_like(B), Mi @ B]),
        np.hstack([C, np.zeros_like(C)]),
        np.zeros((len(C), B.shape[1])),
    )
    _, y, _ = sig.lsim(system, u, t)  # first-order hold: the input linear between samples
    return y.reshape(len(t), -1)


def assert_within(channels: dict, names: list[str], reference: np.ndarray, rel: float) -> None:
    for i, name in enumerate(names):
        peak = np.abs(reference[:, i]).max()
        err = np.abs(channels[name] - reference[:, i]).max()
        assert err <= rel * peak, f"{name}: error {err:.3g} m > {rel:.1%} of peak {peak:.3g} m"


@pytest.mark.parametrize("event", ["kerb", "pothole"])
def test_qvm_matches_linear_state_space(event):
    ch = simulate(SALOON, "qvm", Event.load(event))
    ref = lsim(*qvm_matrices(), ch["time"], ch["rr.road_z"])
    assert_within(ch, ["rr.body_z", "rr.wheel_z"], ref, 0.005)


@pytest.mark.parametrize("event,station", [("kerb", "rr"), ("pothole", "rr"), ("kerb", "all")])
def test_fvm_matches_linear_state_space(event, station):
    ch = simulate(SALOON, "fvm", Event.load(event), station=station)
    u = np.stack([ch[f"{c}.road_z"] for c in STATIONS], axis=1)
    ref = lsim(*fvm_matrices(), ch["time"], u)
    assert_within(
        ch, [f"{c}.body_z" for c in STATIONS] + [f"{c}.wheel_z" for c in STATIONS], ref, 0.005
    )


def _built(model: str, gate_static_open: bool = False):
    gate = RoadGate()
    stations = STATIONS if model == "fvm" else ("rr",)
    roads = station_roads(Event.load("kerb"), stations, "rr", 0.30, 2.76, gate)
    built = (build_fvm if model == "fvm" else build_qvm)(SALOON, roads, gate)
    built.mbs.Assemble()
    gate.open = gate_static_open
    built.mbs.SolveStatic(settings(1e-3, 1.0), updateInitialValues=True)
    return built


def test_fvm_linearised_system_equals_hand_built_matrices():
    built = _built("fvm")
    mbs = built.mbs
    M, K, D = mbs.ComputeLinearizedSystem(settings(1e-3, 1.0))
    body = mbs.GetNodeODE2Index(0)
    wheels = [
        mbs.GetNodeODE2Index(n)
        for n in range(1, mbs.systemData.NumberOfNodes())
        if mbs.GetNode(n)["nodeType"] == "1D"
    ]
    free = [body + 2, body + 3, body + 4] + wheels  # z, roll (rx), pitch (ry), wheels
    Mh, Kh, Dh, _, _ = fvm_matrices()
    for got, want in ((M, Mh), (K, Kh), (D, Dh)):
        sub = np.asarray(got)[np.ix_(free, free)]
        assert np.abs(sub - want).max() <= 1e-6 * np.abs(want).max()


def test_static_equilibrium_is_the_design_position_and_the_road_does_not_leak():
    # Built at the design position with the static loads as preloads, the static solve under
    # gravity must leave every coordinate where it is; the kerb (12 mm at t = 1 s, when Exudyn
    # runs the static solve's user functions) must not enter it.
    for model in ("qvm", "fvm"):
        built = _built(model)  # keep it: its SystemContainer owns the mbs
        q = built.mbs.systemData.GetODE2Coordinates()
        assert len(q) == (10 if model == "fvm" else 2) and np.abs(q).max() < 1e-9, model
    built = _built("qvm", gate_static_open=True)
    leaked = built.mbs.systemData.GetODE2Coordinates()
    assert np.abs(leaked).max() == pytest.approx(0.012, rel=1e-6)  # the trap the gate avoids


def test_qvm_force_channels():
    ch = simulate(SALOON, "qvm", Event.load("kerb"))
    m_b, m_w = Q["body_mass"], Q["wheel_mass"]
    rel = ch["rr.wheel_z"] - ch["rr.body_z"]  # compression of the spring
    spring = m_b * G + Q["suspension_stiffness"] * rel
    tyre = (m_b + m_w) * G + Q["tyre_stiffness"] * (ch["rr.road_z"] - ch["rr.wheel_z"])
    assert np.abs(ch["rr.spring_force"] - spring).max() < 1e-6 * spring.max()
    assert np.abs(ch["rr.tyre_force"] - tyre).max() < 1e-6 * tyre.max()
    damper = Q["suspension_damping"] * np.gradient(rel, ch["time"])
    late = ch["time"] > 0.52  # central differences off the step
    peak = np.abs(ch["rr.damper_force"]).max()
    assert np.abs(ch["rr.damper_force"][late] - damper[late]).max() < 0.01 * peak
    assert ch["rr.spring_force"][0] == pytest.approx(m_b * G) and ch["rr.damper_force"][0] == 0.0

"""The road module against geometry: profiles, the rolling disc's path, timing and axle delay."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from models.config.params import Params
from models.road.events import (
    PROFILE_KINDS,
    STATIONS,
    Event,
    RoadGate,
    SampledProfile,
    station_roads,
    tyre_envelope,
)
from stages.simulate import simulate

R = 0.30  # m, the saloon's rolling radius
SALOON = Params.load(Path(__file__).resolve().parents[1] / "models" / "saloon.toml")


def event_file(
    tmp_path: Path, profile: str, tyre: str = "disc", speed: float = 1.0, duration: float = 2.0
) -> Path:
    path = tmp_path / "event.toml"
    path.write_text(
        f"[profile]\n{profile}\n[traverse]\n"
        f'speed = {{ value = {speed}, unit = "m/s" }}\n'
        f'duration = {{ value = {duration}, unit = "s" }}\ntyre = "{tyre}"\n'
    )
    return path


def test_kerb_step_height_and_position():
    ev = Event.load("kerb")
    x, z = ev.profile.x, ev.profile.z
    step = x[np.argmax(z > 0)]  # the step: 0.5 s into the run at 40 km/h
    assert step / ev.speed == pytest.approx(0.5, abs=(x[1] - x[0]) / ev.speed)
    assert np.all(z[x < step - 1e-9] == 0.0)
    assert np.all(z[x >= step - 1e-9] == pytest.approx(0.012, abs=1e-15))
    assert Event.load("kerb-3mm").profile.z.max() == pytest.approx(0.003, abs=1e-15)
    # The point follower gives the step itself; the disc gives the same final height.
    env = tyre_envelope(x, z, R)
    assert env[-1] == pytest.approx(0.012, abs=1e-15)
    assert env[x <= step - math.sqrt(2 * R * 0.012 - 0.012**2) - 1e-9].max() == 0.0


def test_pothole_depth_and_length():
    ev = Event.load("pothole")
    x, z = ev.profile.x, ev.profile.z
    level = x[z == 0]
    assert z.min() == pytest.approx(-0.050, abs=1e-15)
    # The two corners of level road (the pothole's edges) are 600 mm apart, the first 0.5 s in
    # (5 m at 10 m/s).
    edges = level[np.flatnonzero(np.diff(level) > 1.5e-3)[0] + np.array([0, 1])]
    assert edges[0] == pytest.approx(0.5 * ev.speed, abs=1e-12)
    assert edges[1] - edges[0] == pytest.approx(0.600, abs=1e-12)
    # The disc reaches the bottom only between the two circular arcs, each sqrt(2 R d - d^2) long.
    path = ev.path(R).z
    d, arc = 0.050, math.sqrt(2 * R * 0.050 - 0.050**2)
    bottom = x[np.isclose(path, -d, atol=1e-12)]
    assert bottom[-1] - bottom[0] == pytest.approx(0.600 - 2 * arc, abs=2e-3)
    assert path.min() == pytest.approx(-d, abs=1e-12)
    assert np.all(path[(x < edges[0]) | (x > edges[1])] == 0.0)


def test_disc_path_at_an_edge_is_the_analytic_circle():
    x = np.arange(0, 2001) * 1e-3
    h = 0.05
    z = np.where(x >= 1.0 - 1e-12, h, 0.0)  # step up of 50 mm at x = 1 m
    env = tyre_envelope(x, z, R)
    a = math.sqrt(2 * R * h - h * h)  # contact with the corner begins
    on_arc = (x > 1.0 - a + 1e-9) & (x < 1.0 - 1e-9)
    circle = h - R + np.sqrt(R**2 - (1.0 - x[on_arc]) ** 2)
    assert np.abs(env[on_arc] - circle).max() < 1e-12
    assert np.all(env[x < 1.0 - a] == 0.0) and np.all(env[x >= 1.0] == pytest.approx(h))
    # Falling edge: the disc rolls down around the corner at x = 1 m.
    env_down = tyre_envelope(x, np.where(x <= 1.0 + 1e-12, 0.0, -h), R)
    off = (x > 1.0) & (x < 1.0 + a)
    circle_down = np.sqrt(R**2 - (x[off] - 1.0) ** 2) - R
    assert np.abs(env_down[off] - circle_down).max() < 1e-12


def test_disc_on_a_slope_and_on_any_sampled_profile():
    # A ramp of slope s: the disc rests on the segment, centre R sqrt(1 + s^2) above the line.
    x = np.linspace(0, 1, 101)
    s = 0.2
    env = tyre_envelope(x, s * x, R)
    inner = (x > 0.35) & (x < 0.65)
    assert np.abs(env[inner] - (s * x[inner] + R * (math.sqrt(1 + s * s) - 1))).max() < 1e-12
    # A random, irregularly sampled two-track profile against brute force on a dense polyline.
    rng = np.random.default_rng(3)
    xr = np.sort(rng.uniform(0, 2, 80))
    zr = rng.normal(0, 0.02, (2, 80))
    env = tyre_envelope(xr, zr, R)
    assert env.shape == (2, 80)
    dense = np.union1d(np.linspace(xr[0] - R, xr[-1] + R, 400001), xr)  # keeps the vertices
    for k in range(2):
        zd = np.interp(dense, xr, zr[k])
        for i in range(0, 80, 7):
            d = dense - xr[i]
            near = np.abs(d) <= R
            brute = np.max(zd[near] + np.sqrt(R**2 - d[near] ** 2)) - R
            assert env[k, i] == pytest.approx(brute, abs=2e-8)


def test_registry_extends_the_event_kinds(tmp_path):
    @PROFILE_KINDS.register("test-ramp")
    def ramp(p: Params, seed: int) -> SampledProfile:
        x = np.linspace(0, 3, 3001)
        return SampledProfile(x, np.clip(x - 1.0, 0, None) * p.number("slope") + seed * 0.0)

    try:
        ev = Event.load(
            event_file(
                tmp_path, 'kind = "test-ramp"\nslope = { value = 0.01, unit = "1" }', tyre="point"
            )
        )
        assert ev.profile.z[-1] == pytest.approx(0.02)
    finally:
        del PROFILE_KINDS["test-ramp"]


def test_gate_closed_reads_level_road():
    gate = RoadGate()
    road = station_roads(Event.load("kerb"), ("rr",), "rr", R, 2.76, gate)["rr"]
    assert road.z(1.0) == 0.0  # the static solve runs at t = 1 s
    gate.open = True
    assert road.z(1.0) == pytest.approx(0.012) and road.z(0.4) == 0.0


def test_no_response_before_the_event():
    ev = Event.load("pothole")
    ch = simulate(SALOON, "qvm", ev, duration=1.0)
    t = ch["time"]
    before = t <= 0.5  # the disc leaves the level road at the edge, x = 0.5 m
    for key, zero in (
        ("rr.road_z", 1e-12),
        ("rr.wheel_z", 1e-12),
        ("rr.body_z", 1e-12),
        ("rr.damper_force", 1e-9),
    ):  # m, m, m, N (round-off of 3.4 kN)
        assert np.abs(ch[key][before]).max() < zero, key
        assert np.abs(ch[key][t > 0.52]).max() > 1e-4, key


def test_axle_delay_and_tracks(tmp_path):
    # Two tracks: a 20 mm step under the left wheels, 10 mm under the right, at x = 0.2 m.
    x = ", ".join(f"{v:g}" for v in np.arange(0, 2.001, 0.01))
    zl = ", ".join("20" if v >= 0.2 - 1e-9 else "0" for v in np.arange(0, 2.001, 0.01))
    zr = ", ".join("10" if v >= 0.2 - 1e-9 else "0" for v in np.arange(0, 2.001, 0.01))
    path = event_file(
        tmp_path,
        f'kind = "sampled"\nx = {{ value = [{x}], unit = "m" }}\n'
        f'z = {{ value = [[{zl}], [{zr}]], unit = "mm" }}',
        tyre="point",
        speed=2.0,
        duration=2.0,
    )
    ev = Event.load(path)
    gate = RoadGate(open=True)
    roads = station_roads(ev, STATIONS, "all", R, 2.76, gate)
    delay = 2.76 / 2.0
    for t in (0.0, 0.05, 0.1, 0.105, 0.3, 1.0):
        assert roads["fl"].z(t) == pytest.approx(roads["rl"].z(t + delay), abs=1e-15)
        assert roads["fr"].z(t) == pytest.approx(roads["rr"].z(t + delay), abs=1e-15)
    assert roads["fl"].z(0.2) == pytest.approx(0.020) and roads["fr"].z(0.2) == pytest.approx(0.010)
    assert roads["rl"].z(delay + 0.09) == 0.0
    # The whole vehicle in Exudyn: the rear wheels answer wheelbase / speed after the front.
    ch = simulate(SALOON, "fvm", ev, station="all", duration=2.0)
    t = ch["time"]
    start = lambda key: t[np.argmax(np.abs(ch[key]) > 1e-9)]  # noqa: E731
    assert 0.095 < start("fl.road_z") <= 0.1  # the sampled edge spans x = 0.19..0.20 m
    assert start("rl.road_z") - start("fl.road_z") == pytest.approx(delay, abs=1.5e-3)
    assert (
        np.abs(ch["rl.wheel_z"][t < 0.1 + delay]).max()
        < 2e-4 * np.abs(ch["fl.wheel_z"]).max() + 0.01
    )
    # Only one station: the other three stay on level road.
    ch1 = simulate(SALOON, "fvm", ev, station="rl", duration=0.5)
    assert np.abs(ch1["fl.road_z"]).max() == 0.0 and ch1["rl.road_z"].max() == pytest.approx(0.02)

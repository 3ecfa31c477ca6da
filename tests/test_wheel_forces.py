"""Measured wheel forces driving the detailed corner (event kind ``wheel_forces``, model ``rig``).

- Constant measured forces against ``durability static``'s jounce statics (the corner's force
  balance at the design position, weightless parts, stages/static/jounce.py): the realistic
  corner on the rig with the tyre replaced by the tyre's static force W at the wheel centre
  carries the ball-joint load and the bar torque ``durability static --jounce 1`` gives. "The
  same" load case: the statics are at the design position with no parts' weights, so the
  corner's vehicle file gets gravity 1e-9 m/s^2 and the bar twist that holds W at the design
  position (rate x twist = the statics' bar torque); the measured 0.18 % comes from the rubber
  bushings' and the tie rod rubber's small deflections, which the statics do not have.
- A wheel-force history written from a simulation's own tyre, as RPC-III with Fz in kN,
  driven back into the rig, reproduces that simulation's arm loads. The simulation is the rig
  over the pave with the realistic corner whose hub carries its wheel (its vehicle file without
  the spinning wheel and the slip tyre's property file): the radial-spring tyre's force then
  acts at the wheel centre, pointing at it, so its moments there are zero and the six channels
  are the whole load the tyre puts on the hub (the slip tyre's moments are no channel).
- The same history edited by ``durability edit`` drives the rig to an arm damage at the
  critical node close to the unedited one (the measured bound, and where it stops holding).
- Bad wheel-force files (here: what needs a binary file or the corner's artifacts; the text
  cases are rows of tests/test_bad_inputs.py).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from models.config.params import PACKAGE_DATA, Params
from models.formats.csv_table import csv_text
from models.formats.rpc3 import encode_rpc3
from pipeline.artifacts import read_npz
from pipeline.cli import main

MPV = PACKAGE_DATA / "mpv.toml"
ARM_LOADS = ("front_bushing", "rear_bushing", "ball_joint", "damper_mount", "bumpstop_pad")
# measured over the pave: at most 2.0e-5 of a load's peak (the ball joint's; the bushings'
# 1.5e-6 to 3.1e-6): the history is linear between the 1 ms samples the solver stepped on, and
# the RPC-III file holds float32 samples
REPLAY_TOLERANCE = 1e-4


@pytest.fixture(scope="module")
def corner(tmp_path_factory) -> dict[str, Path]:
    """The default run's flex artifact and rigid parts, built by its own plan steps."""
    from pipeline.plan import Artifacts, default_plan, load_run
    from pipeline.runner import execute, steps_for

    build = tmp_path_factory.mktemp("build")
    run = load_run()
    a = Artifacts(build, run)
    parts = {p: a.part_mesh(p) for p in ("hub", "upper_arm", "tie_rod")}
    execute(steps_for(default_plan(run, build), [a.flex, *parts.values()]))
    return {"flex": a.flex, **parts, "folder": build}


def simulate(corner, vehicle, event, out: Path, *extra: str) -> dict[str, np.ndarray]:
    rigid = [f"--rigid={p}={corner[p]}" for p in ("hub", "upper_arm", "tie_rod")]
    argv = ["--quiet", "simulate", "--vehicle", str(vehicle), "--model", "rig"]
    argv += ["--event", str(event), "--flex", str(corner["flex"]), *rigid, *extra]
    assert main(argv + ["--out", str(out)]) == 0
    return dict(read_npz(out))


def wheel_force_event(path: Path, data: Path, duration: float, csv: bool) -> Path:
    """An event file driving the corner with the six channels of ``data`` (FX ... MZ)."""
    units = 'time_column = "time"\nforce_unit = "N"\nmoment_unit = "N m"\n' if csv else ""
    path.write_text(
        f'[profile]\nkind = "wheel_forces"\nfile = "{data.name}"\n{units}'
        'channels = { Fx = "FX", Fy = "FY", Fz = "FZ", Mx = "MX", My = "MY", Mz = "MZ" }\n'
        '[traverse]\nspeed = { value = 10, unit = "m/s", source = "test" }\n'
        f'duration = {{ value = {duration!r}, unit = "s", source = "test" }}\n'
    )
    return path


def variant(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


def hub_carries_its_wheel(folder: Path) -> Path:
    """The realistic corner's vehicle file without its spinning wheel ([wheel]) and the slip
    tyre's property file: the hub carries its wheel on the radial-spring tyre. Without spinning
    wheels it is a corner's file, not a full vehicle's: its [rear_axle] tables go too."""
    text = MPV.read_text()
    axle = re.compile(r"^\[rear_axle[.\]].*\n(?:(?!\[).*\n)*", re.M)
    assert axle.search(text)
    text = axle.sub("", text)
    wheel = re.search(r"^\[wheel\]\n(?:(?!\[).*\n)*", text, re.M)
    assert wheel and "drive =" in wheel.group(0)
    text = text.replace(wheel.group(0), "")
    text = variant(text, re.search(r"^property_file = .*\n", text, re.M).group(0), "")
    path = folder / "mpv-hub-wheel.toml"
    path.write_text(text)
    return path


def test_constant_wheel_force_reproduces_the_static_stage_jounce_statics(corner, tmp_path):
    static = tmp_path / "jounce.npz"
    argv = ["--quiet", "static", "--flex", str(corner["flex"]), "--fix", "front_bushing"]
    argv += ["--fix", "rear_bushing", "--jounce", "1", "--vehicle", str(MPV)]
    assert main(argv + ["--out", str(static)]) == 0
    ref = read_npz(static)
    W, bar = float(ref["jounce.corner_load"]), float(ref["jounce.bar_torque"])
    rate = Params.load(MPV).quantity("torsion_bar.rate", "N m/rad")
    text = variant(
        MPV.read_text(),
        'gravity = { value = 9.81, unit = "m/s^2"',
        'gravity = { value = 1e-9, unit = "m/s^2"',
    )
    text = variant(
        text,
        'initial_twist = { value = 28, unit = "deg"',
        f'initial_twist = {{ value = {bar / rate!r}, unit = "rad"',
    )
    vehicle = tmp_path / "mpv-statics.toml"
    vehicle.write_text(text)
    t = np.arange(51) * 1e-3
    z = np.zeros_like(t)
    data = tmp_path / "constant.csv"
    data.write_text(csv_text({"time": t, "FX": z, "FY": z, "FZ": z + W, "MX": z, "MY": z, "MZ": z}))
    event = wheel_force_event(tmp_path / "constant.toml", data, 0.05, csv=True)
    sim = simulate(corner, vehicle, event, tmp_path / "mpv-rig-constant.npz")
    np.testing.assert_allclose(sim["fr.tyre_force"], W, rtol=1e-12)  # the tyre's channel
    ball = sim["arm.ball_joint.force"][-1]
    expected = ref["load.ball_joint"][:3]
    assert np.linalg.norm(ball - expected) < 0.005 * np.linalg.norm(expected), (ball, expected)
    assert sim["fr.torsion_torque"][-1] == pytest.approx(bar, rel=1e-3)
    assert np.abs(sim["arm.bumpstop_pad.force"]).max() == 0.0  # out of contact, as the statics
    assert abs(sim["fr.suspension_travel"][-1]) < 1e-3  # at the design position (m)


@pytest.fixture(scope="module")
def pave(corner):
    """The rig over 2 s of the pave (the tyre on the road, the body held), its tyre's forces as
    a wheel-force RPC-III file (Fz in kN, moments in three spellings of N m), and that file
    driven back into the rig: (road simulation, replay simulation, wheel-force CSV)."""
    w = corner["folder"]
    vehicle = hub_carries_its_wheel(w)
    road = simulate(corner, vehicle, "pave", w / "mpv-rig-pave.npz", "--duration", "2")
    t = road["time"]
    zero = np.zeros_like(t)
    channels = {
        "FX": (road["fr.tyre_force_x"], "N"),
        "FY": (road["fr.tyre_force_y"], "N"),
        "FZ": (road["fr.tyre_force"] / 1e3, "kN"),  # a unit to convert
        "MX": (zero, "N*m"),
        "MY": (zero, "N m"),
        "MZ": (zero, "Nm"),
    }
    data = w / "pave-wft.rsp"
    data.write_bytes(
        encode_rpc3(
            list(channels),
            [u for _, u in channels.values()],
            np.array([v for v, _ in channels.values()]),
            float(t[1] - t[0]),
        )
    )
    event = wheel_force_event(w / "wft.toml", data, float(t[-1]), csv=False)
    replay = simulate(corner, vehicle, event, w / "mpv-rig-wft.npz")
    table = w / "pave-wft.csv"
    columns = {k: v * (1e3 if u == "kN" else 1.0) for k, (v, u) in channels.items()}
    table.write_text(csv_text({"time": t, **columns}))
    return road, replay, table


def test_replayed_tyre_forces_reproduce_the_simulation_arm_loads(pave):
    road, replay, _ = pave
    assert replay["time"].shape == road["time"].shape
    for name in ARM_LOADS:
        key = f"arm.{name}.force"
        peak = np.abs(road[key]).max()
        if peak == 0.0:  # the bump stop, out of contact on the pave: out in the replay too
            assert np.abs(replay[key]).max() == 0.0, name
            continue
        err = np.abs(replay[key] - road[key]).max() / peak
        assert err < REPLAY_TOLERANCE, (name, err)
    assert np.abs(road["arm.ball_joint.force"]).max() > 2e3  # the pave loads the arm


def arm_damage(corner, sim: Path) -> tuple[np.ndarray, np.ndarray, int]:
    """Stress-life damage of one pass of ``sim`` at every surface node (durability stress,
    rainflow and fatigue), the surface nodes and the critical node."""
    w, flex = sim.parent, str(corner["flex"])
    event = sim.stem.split("-", 2)[2]
    stress, cycles, damage = (w / f"{k}-{event}.npz" for k in ("stress", "cycles", "damage"))
    mission = w / f"mission-{event}.toml"
    mission.write_text(
        'description = "one pass"\ndistance = { value = 1, unit = "km", source = "test" }\n'
        f'[events.{event}]\ncount = {{ value = 1, unit = "1", source = "test" }}\n'
    )
    assert main(["--quiet", "stress", "--flex", flex, "--sim", str(sim), "--out", str(stress)]) == 0
    assert main(["--quiet", "rainflow", "--stress", str(stress), "--out", str(cycles)]) == 0
    argv = ["--quiet", "fatigue", "--cycles", str(cycles), "--stress", str(stress), "--sim"]
    argv += [str(sim), "--flex", flex, "--mission", str(mission), "--events-dir", str(w)]
    assert main(argv + ["--method", "stress-life", "--out", str(damage)]) == 0
    art = read_npz(damage)
    return art["damage"], art["surface_nodes"], int(art["critical_node"])


def test_edited_wheel_forces_keep_the_arm_damage(corner, pave):
    """``durability edit`` on the six wheel-force channels with a gate of 0.1 of each channel's
    range keeps 14 % of the samples and at least 0.9999 of each channel's pseudo-damage (S-N
    slope 5, as it records); the rig driven by the edited forces (straight between the kept
    reversals, at their own times) gives the arm a damage at the unedited run's critical node
    within 8 % of the unedited one (measured 0.944 on the aluminium arm, 25 Dec 2026; 0.980 on
    the H-plate). Larger gates keep the channels' damage but
    not the arm's (docs/validation.md: at the gate --keep-damage 0.9 picks, the arm's damage
    is 1.54 times the unedited)."""
    _, _, table = pave
    w = corner["folder"]
    edited = w / "pave-wft-edited.csv"
    argv = ["--quiet", "edit", "--signal", f"{table}:FX,FY,FZ,MX,MY,MZ", "--gate", "0.1"]
    assert main(argv + ["--out", str(edited)]) == 0
    record = json.loads((w / "pave-wft-edited.csv.json").read_text())
    assert record["length_kept"] < 0.2
    assert min(record["pseudo_damage_kept"].values()) >= 0.9999
    duration = float(read_npz(w / "mpv-rig-wft.npz")["time"][-1])
    event = wheel_force_event(w / "wftedit.toml", edited, duration, csv=True)
    simulate(corner, w / "mpv-hub-wheel.toml", event, w / "mpv-rig-wftedit.npz")
    full, surface, critical = arm_damage(corner, w / "mpv-rig-wft.npz")
    part, _, _ = arm_damage(corner, w / "mpv-rig-wftedit.npz")
    at = int(np.flatnonzero(surface == critical)[0])
    assert full[at] > 0
    assert abs(part[at] / full[at] - 1) < 0.08, part[at] / full[at]


@pytest.mark.parametrize(
    "names, units, values, words",
    [
        (
            ["FX", "FY", "FZ", "MX", "MY"],
            ["N"] * 5,
            None,
            ["six wheel-force channels", "5 channels"],
        ),
        (
            ["FX", "FY", "FZ", "MX", "MY", "MZ"],
            ["N", "N", "m", "N m", "N m", "N m"],
            None,
            ["FZ", "a force (N, kN) unit for Fz", "'m'"],
        ),
        (
            ["FX", "FY", "FZ", "MX", "MY", "MZ"],
            ["N"] * 3 + ["N m"] * 3,
            np.nan,
            ["channels", "finite wheel forces", "non-finite"],
        ),
    ],
    ids=["five-channels", "force-in-metres", "non-finite"],
)
def test_bad_rpc3_wheel_force_files(tmp_path, names, units, values, words):
    """An RPC-III wheel-force file with five channels, a force channel in a length unit, a
    non-finite sample: refused on loading the event, naming the file and what was expected."""
    from models.road.events import Event
    from models.runtime.errors import InputError

    data = np.ones((len(names), 10))
    if values is not None:
        data[2, 4] = values
    path = tmp_path / "wft.rsp"
    path.write_bytes(encode_rpc3(names, units, data, 1e-3))
    event = wheel_force_event(tmp_path / "wft.toml", path, 0.009, csv=False)
    with pytest.raises(InputError) as info:
        Event.load(event)
    message = str(info.value)
    assert "wft.rsp" in message and len(message.splitlines()) == 1, message
    for word in words:
        assert word in message, (word, message)


def test_wheel_forces_need_the_rig(corner, tmp_path, capsys):
    """The QVM and the FVM move the body: a wheel_forces event runs on the rig only (exit 2,
    one line naming the event file's profile.kind), nothing written."""
    t = np.arange(11) * 1e-3
    z = np.zeros_like(t)
    data = tmp_path / "w.csv"
    data.write_text(
        csv_text({"time": t, "FX": z, "FY": z, "FZ": z + 5e3, "MX": z, "MY": z, "MZ": z})
    )
    event = wheel_force_event(tmp_path / "w.toml", data, 0.01, csv=True)
    rigid = [f"--rigid={p}={corner[p]}" for p in ("hub", "upper_arm", "tie_rod")]
    out = tmp_path / "mpv-qvm-w.npz"
    argv = ["--quiet", "simulate", "--vehicle", str(MPV), "--model", "qvm", "--event", str(event)]
    assert main(argv + ["--flex", str(corner["flex"]), *rigid, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "profile.kind" in err and "--model rig" in err
    assert not out.exists()

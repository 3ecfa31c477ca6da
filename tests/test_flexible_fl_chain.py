"""The plan assesses the flexible arm at fl when the run file asks for it (``[simulate.options]
flexible_at = "fr,fl"``, models/runs/both-front-arms.toml): stress (``--station fl``), rainflow
and fatigue at fl beside fr's, from the same FVM simulations, with artifact names that say the
station; the default run's steps are those of a run without the key.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from test_corner import MPV, design_parts
from test_flexible_fl import shipped_flex_file  # noqa: F401 (the shipped arm fixture)

from models.config.params import Params
from models.config.schemas import VEHICLE
from models.road.events import Event
from models.runtime.errors import InputError
from models.vehicle.corner import Hardpoints
from pipeline.artifacts import provenance, provenance_file, read_npz, read_provenance, write_npz
from pipeline.cli import main
from pipeline.plan import Artifacts, default_plan, load_run
from pipeline.stage_artifacts.fatigue import read_fatigue
from pipeline.stage_artifacts.report_data import run_report_data
from stages.report.durability import ReportData, summary_json
from stages.report.stations import stations_section
from stages.report.verdict import verdict_summary
from stages.simulate.corner import simulate_corner

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "models" / "runs"


def _lines(run, build: Path) -> dict[str, str]:
    return {s.name: s.command_line() for s in default_plan(run, build)}


def test_both_front_arms_adds_fl_steps_and_nothing_else(tmp_path):
    """The shipped run file's plan is the default plan (its steps and command lines, but for
    the simulations' --flexible-at) plus, per FVM event, fl's stress and rainflow, and fl's
    fatigue over the mission; the QVM has fr alone."""
    default, both = load_run(RUNS / "default.toml"), load_run(RUNS / "both-front-arms.toml")
    assert default.stations("fvm") == ("fr",) and default.stations("qvm") == ("fr",)
    assert both.stations("fvm") == ("fr", "fl") and both.stations("qvm") == ("fr",)
    build = tmp_path / "build"
    a = Artifacts(build, both)
    d, b = _lines(default, build), _lines(both, build)
    added = set(b) - set(d)
    expected = {f"{k} mpv-fvm-fl-{e}" for e in both.events for k in ("stress", "rainflow")}
    assert added == expected | {"fatigue mpv-fvm-fl"}
    assert set(d) <= set(b)
    for name, line in d.items():
        if name.startswith(("simulate mpv-qvm", "simulate mpv-fvm")):  # the run's own
            flexible = " --arm flexible "
            assert b[name] == line.replace(flexible, f"{flexible}--flexible-at fr,fl ")
        elif name != "report":  # the report's command names its run file
            assert b[name] == line, name
    for e in both.events:
        stress = b[f"stress mpv-fvm-fl-{e}"]
        assert f"--sim {a.sim('fvm', e).as_posix()}" in stress  # fr's simulation
        assert stress.endswith(f"--station fl --out {a.stress('fvm', e, 'fl').as_posix()}")
        assert a.stress("fvm", e, "fl").name == f"mpv-fvm-fl-{e}.npz"
        assert f"--out {a.cycles('fvm', e, 'fl').as_posix()}" in b[f"rainflow mpv-fvm-fl-{e}"]
    fatigue = next(s for s in default_plan(both, build) if s.name == "fatigue mpv-fvm-fl")
    assert {a.cycles("fvm", e, "fl") for e in both.events} <= set(fatigue.inputs)
    assert {a.stress("fvm", e, "fl") for e in both.events} <= set(fatigue.inputs)
    assert not {a.cycles("fvm", e) for e in both.events} & set(fatigue.inputs)
    assert fatigue.outputs[0] == build / "damage" / "mpv-fvm-fl.npz"
    report = default_plan(both, build)[-1]
    assert {a.damage("fvm", "fl"), a.damage_summary("fvm", "fl")} <= set(report.inputs)


def test_fl_without_the_full_vehicle_is_refused(tmp_path):
    """fl asked for a run without the FVM would be silently ignored: refused, naming the key."""
    text = (RUNS / "both-front-arms.toml").read_text().replace('["qvm", "fvm"]', '["qvm"]')
    run_file = tmp_path / "run.toml"
    run_file.write_text(text)
    with pytest.raises(InputError, match="simulate.options.flexible_at"):
        load_run(run_file)


# -- the chain at fl, run on short events --------------------------------------------------------
# The symmetric event: both tracks the same road (the speed bumps), the first hump under the front
# axle at 0.43-0.56 s; the asymmetric one: the pothole at road speed under the right wheels only,
# the front axle in the hole at 0.36 s. Each cut short after the front axle's hit (its damage).
SHORT = {"speed-bumps": 0.8, "pothole-road-speed": 0.6}
# fl's damage against fr's on the symmetric road, of fr's (the mission's and the largest per
# node): measured 2.2e-7 for both on 2026-12-24 (the modal coordinates' mirror error, 3e-7 of
# their peak, tests/test_flexible_fl.py, through a damage parameter's slope)
SYMMETRIC_TOLERANCE = 1e-6
# fr's damage over fl's on the pothole under the right wheels: measured 4.5e7 on the aluminium
# arm (2026-12-25; the H-plate's 4.6e11, fl's arm peaking at 33 MPa and fr's at 362 MPa, on
# 2026-12-24); the bound two and a half decades below
ASYMMETRIC_RATIO = 1e5


def _run_file(tmp: Path, event: str) -> Path:
    """The shipped both-front-arms run over a one-event mission (one pass), the FVM alone and
    only the chain (no studies, no report)."""
    mission = tmp / f"{event}-mission.toml"
    mission.write_text(
        f'description = "one pass of {event}"\n'
        'distance = { value = 1, unit = "km", source = "chosen: a test\'s mission" }\n'
        f'[events.{event}]\ncount = {{ value = 1, unit = "1", source = "chosen: one pass" }}\n'
        "[target]\n"
        'distance = { value = 1000, unit = "km", source = "chosen: a test\'s target" }\n'
        'survival_probability = { value = 0.99, unit = "1", source = "chosen: as the schedule" }\n'
    )
    text = (RUNS / "both-front-arms.toml").read_text()
    text = text.replace('["qvm", "fvm"]', '["fvm"]')
    text = text.replace('mission = "models/missions/proving-ground.toml"', f'mission = "{mission}"')
    text = text.replace('vehicle = "mpv"', 'vehicle = "mpv"\nscope = "chain"')
    run_file = tmp / f"{event}-run.toml"
    run_file.write_text(text)
    return run_file


@pytest.fixture(scope="module")
def chains(shipped_flex_file, tmp_path_factory):  # noqa: F811
    """Per event: the plan's stress, rainflow and fatigue steps at fr and fl run (through the
    CLI, their command lines as planned) on the full vehicle's simulation with the flexible arm
    at both front corners, cut short (:data:`SHORT`); returns {event: (run, Artifacts)}."""
    p = Params.load(MPV, VEHICLE)
    parts = {
        name: {"mass": q.mass, "centre_of_mass": q.centre_of_mass, "inertia": q.inertia}
        for name, q in design_parts(Hardpoints.from_params(p)).items()
    }
    out = {}
    for event, duration in SHORT.items():
        tmp = tmp_path_factory.mktemp(event)
        run = load_run(_run_file(tmp, event))
        a = Artifacts(tmp / "build", run)
        a.flex.parent.mkdir(parents=True)
        for src in (shipped_flex_file, provenance_file(shipped_flex_file)):
            shutil.copyfile(src, a.flex.parent / src.name)
        channels = simulate_corner(
            p,
            "fvm",
            Event.load(event),
            duration=duration,
            step=1e-3,
            arm="flexible",
            flex=read_npz(a.flex),
            parts=parts,
            flexible_at=("fr", "fl"),
        )
        options = {"model": "fvm", "event": event, "flexible_at": "fr,fl"}
        write_npz(a.sim("fvm", event), channels, provenance("simulate", options, {"flex": a.flex}))
        steps = [s for s in default_plan(run, a.build) if s.command in CHAIN]
        assert [s.name for s in steps] == [
            f"stress mpv-fvm-{event}",
            f"rainflow mpv-fvm-{event}",
            f"stress mpv-fvm-fl-{event}",
            f"rainflow mpv-fvm-fl-{event}",
            "fatigue mpv-fvm",
            "fatigue mpv-fvm-fl",
        ]
        for s in steps:
            assert main(["--quiet", s.command, *s.argv]) == 0, s.name
        out[event] = (run, a)
    return out


CHAIN = ("stress", "rainflow", "fatigue")


def _fatigue(chains, event: str):
    run, a = chains[event]
    return {s: read_fatigue(a, "fvm", run.events, s) for s in ("fr", "fl")}


def test_fl_damage_equals_fr_on_the_symmetric_road(chains):
    """Speed bumps across both tracks: the left arm is the right one's mirror image, so fl's
    damage (at each node's mirror image) equals fr's, node by node and over the mission."""
    f = _fatigue(chains, "speed-bumps")
    d_fr, d_fl = f["fr"].summary["damage"], f["fl"].summary["damage"]
    assert d_fr > 0
    assert abs(d_fl - d_fr) < SYMMETRIC_TOLERANCE * d_fr
    assert f["fl"].summary["critical_node"] == f["fr"].summary["critical_node"]
    top = f["fr"].damage.max()
    assert np.abs(f["fl"].damage - f["fr"].damage).max() < SYMMETRIC_TOLERANCE * top


def test_fr_damage_exceeds_fl_on_the_pothole_under_the_right_wheels(chains):
    """The pothole under the right wheels only: fr's arm drops into it and strikes its exit
    edge, fl's rolls on the level road and feels only the body's roll: fr's damage is the
    larger, and fr governs."""
    f = _fatigue(chains, "pothole-road-speed")
    d_fr, d_fl = f["fr"].summary["damage"], f["fl"].summary["damage"]
    assert d_fr > ASYMMETRIC_RATIO * d_fl
    peak = {st: x.summary["critical_max_equivalent_stress_Pa"] for st, x in f.items()}
    # measured 2.47 on the aluminium arm (60.2 against 24.4 MPa, 2026-12-25; the H-plate 10.9)
    assert peak["fr"] > 2 * peak["fl"]


def _report_data(run, fatigue: dict, stations: dict) -> ReportData:
    return run_report_data(
        run,
        {"name": "test", "description": "", "distance_km": 1.0},
        fatigue,
        nodes=np.zeros((0, 3)),
        surface_triangles=np.zeros((0, 3), dtype=int),
        loads={},
        stations=stations,
    )


def test_summary_and_verdict_take_the_governing_station(chains):
    """summary.json: the FVM's keys as they are without fl (fr's), and under ``stations`` each
    station's damage and life; the verdict's life is the governing station's, the shorter life
    at P_S (fr on the pothole; with the two swapped, the other one)."""
    run, _ = chains["pothole-road-speed"]
    f = _fatigue(chains, "pothole-road-speed")
    alone = summary_json(_report_data(run, {"fvm": f["fr"]}, {}))
    both = summary_json(_report_data(run, {"fvm": f["fr"]}, {"fvm": {"fl": f["fl"]}}))
    fvm = both["fvm"]
    assert {k: v for k, v in fvm.items() if k not in ("stations", "governing_station")} == alone[
        "fvm"
    ]
    assert set(fvm) - set(alone["fvm"]) == {"stations", "governing_station"}
    for st in ("fr", "fl"):
        s = f[st].summary
        entry = fvm["stations"][st]
        assert entry["damage"] == s["damage"] and entry["life_km"] == s["life_km"]
        assert entry["life_km_at_ps"] == s["verdict"]["life_km"]
    assert fvm["governing_station"] == "fr"
    assert both["verdict"]["governing_station"] == "fr"
    assert both["verdict"]["life_km"] == f["fr"].summary["verdict"]["life_km"]
    assert both["verdict"]["life_km_by_station"]["fvm"] == {
        st: f[st].summary["verdict"]["life_km"] for st in ("fr", "fl")
    }
    assert {k: v for k, v in both["verdict"].items() if "station" not in k} == alone["verdict"]
    swapped = verdict_summary({"fvm": f["fl"]}, None, {"fvm": {"fl": f["fr"]}})
    assert swapped["governing_station"] == "fl"
    assert swapped["life_km"] == f["fr"].summary["verdict"]["life_km"]
    section = stations_section({"fvm": f["fr"]}, {"fvm": {"fl": f["fl"]}}, run.events)
    rows = section.tables[0].rows
    assert [r[:2] for r in rows] == [["FVM", "fr (governing)"], ["FVM", "fl"]]


def test_fatigue_at_fl_reads_the_fl_arm(chains):
    """fl's fatigue step takes the support factors' peak states from fl.arm.modal_q (the
    station of its stress artifacts): its damage is that of the fr chain run on a simulation
    whose arm.modal_q is fl's (the stress, rainflow and fatigue commands as planned)."""
    run, a = chains["pothole-road-speed"]
    e = "pothole-road-speed"
    sim = read_npz(a.sim("fvm", e))
    swapped = Artifacts(a.build.parent / "swapped", run)
    swapped.flex.parent.mkdir(parents=True)
    for src in (a.flex, provenance_file(a.flex)):
        shutil.copyfile(src, swapped.flex.parent / src.name)
    channels = {"time": sim["time"], "arm.modal_q": sim["fl.arm.modal_q"]}
    options = read_provenance(a.sim("fvm", e))["options"]
    write_npz(
        swapped.sim("fvm", e), channels, provenance("simulate", options, {"flex": swapped.flex})
    )
    for s in default_plan(run, swapped.build):
        if s.command in CHAIN and "-fl" not in s.name:
            assert main(["--quiet", s.command, *s.argv]) == 0, s.name
    fl = read_fatigue(a, "fvm", run.events, "fl")
    ref = read_fatigue(swapped, "fvm", run.events)
    assert np.array_equal(fl.damage, ref.damage)
    assert fl.summary["damage"] == ref.summary["damage"]


def test_a_campaign_case_summary_carries_fl(chains):
    """A campaign case of a run with the flexible arm at fl (the design loop's outputs are
    dotted keys into its summary.json): the case's summary has fl under ``fvm.stations`` and the
    verdict's governing station, as the report's summary.json does."""
    from pipeline.campaign.graph import CasePlan
    from pipeline.campaign.results import case_summary

    run, a = chains["pothole-road-speed"]
    f = _fatigue(chains, "pothole-road-speed")
    summary = case_summary(CasePlan("fl-case", {}, a.build, run))
    fvm = summary["fvm"]
    assert set(fvm["stations"]) == {"fr", "fl"}
    assert fvm["stations"]["fl"]["damage"] == f["fl"].summary["damage"]
    assert fvm["damage"] == f["fr"].summary["damage"]
    assert fvm["governing_station"] == "fr"
    assert summary["verdict"]["governing_station"] == "fr"

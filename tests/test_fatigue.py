"""S-N curve, Miner damage, mean-stress corrections and the single-channel damage contract,
against hand computations."""

from __future__ import annotations

import json

import numpy as np
import pytest

from models.config.params import PACKAGE_DATA, Params
from models.runtime.errors import InputError
from pipeline.cli import main
from stages.fatigue import (
    EventCycles,
    FatigueMaterial,
    assess,
    cycle_damage,
    equivalent_amplitude,
    fatigue_material,
    load_mission,
)

MPA = 1e6
# Round numbers so that the hand values are exact: S_D = 200 MPa at N_D = 1e6, k = 5.
ROUND = FatigueMaterial(
    name="round",
    ultimate=1000 * MPA,
    yield_strength=800 * MPA,
    fatigue_strength=400 * MPA,
    knee_cycles=1e6,
    basquin_slope=5.0,
    mean_stress_sensitivity=0.25,
    surface_factor=0.5,
    size_factor=1.0,
)


def damage(ranges_mpa, counts, miner="haibach", mean_stress="none", means_mpa=None):
    r = np.asarray(ranges_mpa, float) * MPA
    m = np.zeros_like(r) if means_mpa is None else np.asarray(means_mpa, float) * MPA
    return float(
        cycle_damage(
            r, m, np.asarray(counts, float), ROUND, miner=miner, mean_stress=mean_stress
        ).sum()
    )


@pytest.mark.parametrize("miner", ["elementary", "original", "haibach"])
def test_constant_amplitude_above_the_knee(miner):
    # amplitude 400 MPa = 2 S_D (S_D = 400 * 0.5 = 200 MPa): N = 1e6 * 2^-5 = 31 250
    assert damage([800], [1000], miner) == pytest.approx(1000 / 31250, rel=1e-13)


@pytest.mark.parametrize("miner", ["elementary", "original", "haibach"])
def test_two_blocks_sum(miner):
    # 1000 cycles at 400 MPa (N = 31 250) + 10 000 at 300 MPa (N = 1e6 / 1.5^5 = 131 687.24)
    expected = 1000 / 31250 + 10000 / (1e6 / 1.5**5)
    assert damage([800, 600], [1000, 10000], miner) == pytest.approx(expected, rel=1e-13)
    assert expected == pytest.approx(0.1079375, rel=1e-12)


@pytest.mark.parametrize(
    "miner, expected",
    [
        ("elementary", 1e6 / (1e6 * 2**5)),  # k2 = k = 5: N = 3.2e7
        ("original", 0.0),  # no damage below the knee
        ("haibach", 1e6 / (1e6 * 2**9)),  # k2 = 2k - 1 = 9: N = 5.12e8
    ],
)
def test_below_the_knee_per_miner_variant(miner, expected):
    # 1e6 cycles at amplitude 100 MPa = S_D / 2
    assert damage([200], [1e6], miner) == pytest.approx(expected, rel=1e-13, abs=0)


def test_at_the_knee_every_variant_gives_one_over_n_d():
    for miner in ("elementary", "original", "haibach"):
        assert damage([400], [1], miner) == pytest.approx(1e-6, rel=1e-13)


@pytest.mark.parametrize(
    "method, sa, sm, expected",
    [
        ("none", 100, 200, 100.0),
        ("goodman", 100, 200, 100 / (1 - 200 / 1000)),  # 125
        ("gerber", 100, 200, 100 / (1 - (200 / 1000) ** 2)),  # 104.17
        ("soderberg", 100, 200, 100 / (1 - 200 / 800)),  # 133.33
        ("swt", 100, 200, (300 * 100) ** 0.5),  # 173.21
        ("goodman", 100, -300, 100.0),  # no credit for compression
        ("gerber", 100, -300, 100.0),
        ("swt", 100, -150, 0.0),  # S_max < 0: no damage
        ("goodman", 100, 1000, np.inf),  # at R_m: failure
        ("fkm", 100, -300, 100 * (1 - 0.25)),  # R > 1
        ("fkm", 100, 50, 100 + 0.25 * 50),  # -inf <= R <= 0
        ("fkm", 100, -100, 100 - 0.25 * 100),  # R = inf boundary, both sides
        ("fkm", 100, 200, 1.25 * (100 + 0.25 * 200 / 3) / (1 + 0.25 / 3)),  # 0 < R < 0.5
        ("fkm", 100, 400, 3 * 100 * 1.25**2 / 3.25),  # R >= 0.5
    ],
)
def test_mean_stress_corrections_at_chosen_points(method, sa, sm, expected):
    got = equivalent_amplitude(
        np.array([sa * MPA]),
        np.array([sm * MPA]),
        method,
        ultimate=1000 * MPA,
        yield_strength=800 * MPA,
        sensitivity=0.25,
    )
    assert got[0] / MPA == pytest.approx(expected, rel=1e-13)


def test_fkm_is_continuous_at_its_regime_boundaries():
    sa = 100 * MPA
    for sm_boundary in (-sa, sa, 3 * sa):
        pair = equivalent_amplitude(
            np.full(2, sa),
            sm_boundary + np.array([-1e-3, 1e-3]),
            "fkm",
            ultimate=1e9,
            yield_strength=8e8,
            sensitivity=0.25,
        )
        assert pair[0] == pytest.approx(pair[1], rel=1e-9)


def test_shipped_steel_has_its_fatigue_data_and_sources():
    params = Params.load(PACKAGE_DATA / "materials.toml")
    steel = fatigue_material(params, "steel")
    assert steel.ultimate == 1000 * MPA and steel.yield_strength == 750 * MPA
    assert steel.component_fatigue_strength == pytest.approx(450 * MPA * 0.69, rel=1e-12)
    assert steel.knee_cycles == 1e6 and steel.basquin_slope == 5
    fat = params.section("steel.fatigue")
    for field in (
        "ultimate_strength",
        "yield_strength",
        "fatigue_strength",
        "knee_cycles",
        "basquin_slope",
        "mean_stress_sensitivity",
        "surface_factor",
        "size_factor",
    ):
        assert fat.source(field)
    # the elastic constants the reduce stage reads are still there
    assert params.quantity("steel.E", "Pa") == 210e9
    with pytest.raises(InputError, match="unobtainium"):
        fatigue_material(params, "unobtainium")


def test_default_mission_holds_the_default_run_events():
    mission = load_mission(Params.load(PACKAGE_DATA / "missions" / "default.toml"), "default")
    assert {"kerb", "kerb-3mm", "pothole", "pave"} <= set(mission.events)
    assert mission.distance == 1e7
    assert mission.events["pave"].passes(59.0) == pytest.approx(50e3 / 59.0)
    assert mission.events["kerb"].passes(None) == 20000


def test_assessment_sums_the_mission_and_keeps_the_worst_plane():
    # three nodes x two planes; per event one constant-amplitude block per channel
    amp = np.array([[300, 100], [100, 250], [150, 150]]) * MPA  # node x plane

    def event(scale, n):
        r = (2 * amp * scale).ravel()
        return EventCycles(
            r,
            np.zeros(6),
            np.full(6, float(n)),
            np.arange(7),
            np.repeat([7, 8, 9], 2),
            np.tile([0, 1], 3),
            r / 2,
        )

    events = {"a": event(1.0, 10), "b": event(0.5, 1000)}
    res = assess(events, {"a": 3.0, "b": 2.0}, ROUND, miner="elementary", mean_stress="none")
    per_cycle = lambda s: (s / (200 * MPA)) ** 5 / 1e6  # noqa: E731 (k2 = k, S_D = 200 MPa)
    mission = 3 * 10 * per_cycle(amp) + 2 * 1000 * per_cycle(0.5 * amp)
    assert res.nodes.tolist() == [7, 8, 9]
    assert res.plane.tolist() == np.argmax(mission, axis=1).tolist() == [0, 1, 0]
    np.testing.assert_allclose(res.damage, mission.max(axis=1), rtol=1e-13)
    np.testing.assert_allclose(res.life_missions, 1 / mission.max(axis=1), rtol=1e-13)
    assert res.critical == int(np.argmax(mission.max(axis=1))) == 0
    np.testing.assert_allclose(res.max_equivalent_stress, amp.max(axis=1), rtol=1e-13)


def _cycles_csv(path, rows):
    path.write_text("range,mean,count\n" + "".join(f"{r},{m},{c}\n" for r, m, c in rows))
    return path


def _damage_json(tmp_path, rows, *options: str) -> str:
    """The JSON text ``durability damage`` writes for the cycles ``rows`` (range, mean, count)
    with ``options``; the command must succeed."""
    cyc = _cycles_csv(tmp_path / "c.csv", rows)
    out = tmp_path / "d.json"
    assert main(["--quiet", "damage", "--cycles", str(cyc), *options, "--out", str(out)]) == 0
    return out.read_text()


def test_damage_contract_gives_damage_and_life(tmp_path):
    rows = [(800e6, 0.0, 10), (600e6, 0.0, 100), (200e6, 0, 0.5)]
    options = ["--material", "steel", "--mean-stress", "none", "--miner", "elementary"]
    res = json.loads(_damage_json(tmp_path, rows, *options))
    s_d = 450e6 * 0.69
    miner = sum(n * (a / s_d) ** 5 / 1e6 for a, n in ((400e6, 10), (300e6, 100), (100e6, 0.5)))
    assert res["miner_sum"] == pytest.approx(miner, rel=1e-12)
    expected = miner / 0.3  # FKM allowable damage sum D_M of steel
    assert res["damage"] == pytest.approx(expected, rel=1e-12)
    assert res["life"] == pytest.approx(1 / expected, rel=1e-12)
    assert res["infinite_life"] is False


def test_damage_contract_writes_no_infinity_for_no_damage(tmp_path):
    text = _damage_json(tmp_path, [(1e6, 0.0, 10)], "--material", "steel", "--miner", "original")
    assert "Infinity" not in text and "NaN" not in text
    res = json.loads(text)
    assert res["damage"] == 0.0 and res["life"] is None and res["infinite_life"] is True


@pytest.mark.parametrize(
    "rows, extra",
    [
        ([(800e6, 0.0, -1)], []),  # a negative cycle count
        ([(800e6, 0.0, 1)], ["--material", "unobtainium"]),  # an unknown material
        ([(800e6, 0.0, 1)], ["--mean-stress", "walker"]),  # an unknown method
        ([(-5.0, 0.0, 1)], []),  # a negative range
    ],
)
def test_damage_bad_input_exits_2_one_line_nothing_written(tmp_path, capsys, rows, extra):
    cyc = _cycles_csv(tmp_path / "c.csv", rows)
    out = tmp_path / "d.json"
    assert _exit_code(["--quiet", "damage", "--cycles", str(cyc), "--out", str(out)] + extra) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.csv"]


def _exit_code(argv):
    """The CLI's exit status (argparse refuses an unknown choice with SystemExit(2))."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


@pytest.mark.parametrize(
    "entry",
    [
        'count = { value = -5, unit = "1", source = "t" }',  # negative count
        'count = { value = 5, unit = "1", source = "t" }\n'
        'distance = { value = 5, unit = "km", source = "t" }',  # both
        'distance = { value = 5, unit = "kg", source = "t" }',  # wrong unit
    ],
)
def test_bad_mission_entries_are_refused(tmp_path, entry):
    path = tmp_path / "m.toml"
    path.write_text(
        'description = "t"\ndistance = { value = 1, unit = "km", source = "t" }\n'
        f"[events.kerb]\n{entry}\n"
    )
    with pytest.raises(InputError, match="events.kerb"):
        load_mission(Params.load(path), "m")

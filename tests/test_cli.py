"""``durability simulate`` on bad input: exit 2, one line naming file and field, no output."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from pipeline.artifacts import read_json, read_npz
from pipeline.cli import main

ROOT = Path(__file__).resolve().parents[1]
SALOON = (ROOT / "models" / "saloon.toml").read_text()


def run_cli(capsys, *argv: str) -> tuple[int, str]:
    code = main(["--quiet", *argv])
    return code, capsys.readouterr().err


def saloon_variant(tmp_path: Path, old: str, new: str) -> Path:
    assert SALOON.count(old) == 1, old
    path = tmp_path / "saloon-variant.toml"
    path.write_text(SALOON.replace(old, new))
    return path


def simulate_args(out: Path, vehicle: str = "saloon", model: str = "qvm", event: str = "kerb"):
    return (
        "simulate",
        "--vehicle",
        vehicle,
        "--model",
        model,
        "--event",
        event,
        "--duration",
        "0.1",
        "--out",
        str(out),
    )


def assert_refused(capsys, tmp_path: Path, args: tuple, *words: str) -> None:
    code, err = run_cli(capsys, *args)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("durability simulate: error: "), err
    for word in words:
        assert word in err, (word, err)
    out = tmp_path / "out"
    assert not out.exists() or list(out.iterdir()) == []  # not even a temporary file


@pytest.mark.parametrize(
    "flag,value", [("vehicle", "lorry"), ("model", "hvm"), ("event", "speed-bump")]
)
def test_unknown_names(capsys, tmp_path, flag, value):
    kw = {flag: value}
    assert_refused(
        capsys, tmp_path, simulate_args(tmp_path / "out" / "x.npz", **kw), f"--{flag}", repr(value)
    )


MISSING = (
    'tyre_stiffness = { value = 192, unit = "kN/m", source = "paper Table 1, k_tr" }\n'
    'tyre_damping = { value = 0, unit = "N s/m", source = "paper Table 1 lists no tyre damping" }\n\n[fvm]'
)


@pytest.mark.parametrize(
    "old,new,field",
    [
        (
            MISSING,
            'tyre_damping = { value = 0, unit = "N s/m", source = "x" }\n\n[fvm]',
            "qvm.tyre_stiffness",
        ),
        (
            'body_mass = { value = 345, unit = "kg"',
            'body_mass = { value = -345, unit = "kg"',
            "qvm.body_mass",
        ),
        (
            'wheel_mass = { value = 45.5, unit = "kg", ',
            "wheel_mass = { value = 45.5, ",
            "qvm.wheel_mass",
        ),
    ],
)
def test_bad_parameter_file(capsys, tmp_path, old, new, field):
    vehicle = saloon_variant(tmp_path, old, new)
    assert_refused(
        capsys,
        tmp_path,
        simulate_args(tmp_path / "out" / "x.npz", str(vehicle)),
        str(vehicle),
        field,
    )


def test_bad_event_file(capsys, tmp_path):
    text = (ROOT / "models" / "events" / "kerb.toml").read_text()
    event = tmp_path / "kerb-bad.toml"
    event.write_text(re.sub(r'height = \{ value = 12, unit = "mm"', "height = { value = 12", text))
    assert_refused(
        capsys,
        tmp_path,
        simulate_args(tmp_path / "out" / "x.npz", event=str(event)),
        str(event),
        "profile.height",
        "unit",
    )


def test_bad_duration_and_station(capsys, tmp_path):
    args = list(simulate_args(tmp_path / "out" / "x.npz", model="fvm"))
    assert_refused(
        capsys, tmp_path, tuple(args[:-4] + ["--duration", "0.0105"] + args[-2:]), "--duration"
    )
    assert_refused(capsys, tmp_path, tuple(args + ["--station", "rx"]), "--station")


def test_good_run_writes_the_contract_channels(capsys, tmp_path):
    out = tmp_path / "out" / "saloon-fvm-kerb.npz"
    code, err = run_cli(capsys, *simulate_args(out, model="fvm"))
    assert code == 0, err
    keys = ["time"] + [
        f"{c}.{k}"
        for c in ("fl", "fr", "rl", "rr")
        for k in (
            "road_z",
            "wheel_z",
            "body_z",
            "spring_force",
            "damper_force",
            "tyre_force",
            "tyre_force_x",
            "suspension_travel",
        )
    ]
    data = read_npz(out, required=tuple(keys))
    assert sorted(data) == sorted(keys)
    assert np.allclose(np.diff(data["time"]), 1e-3) and data["time"][-1] == pytest.approx(0.1)
    prov = read_json(out.with_suffix(".json"))
    assert prov["stage"] == "simulate" and set(prov["inputs"]) == {"vehicle", "event"}
    assert sorted(p.name for p in out.parent.iterdir()) == [out.with_suffix(".json").name, out.name]

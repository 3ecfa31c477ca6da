"""Study-1 measures against closed forms: settling time and logarithmic decrement of a damped
oscillator, and the pothole's descent ratio."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stages.study1 import event_measures, log_decrement, settling_time

ZETA, FN = 0.2, 1.3  # damping ratio, natural frequency (Hz)
WN = 2 * math.pi * FN
WD = WN * math.sqrt(1 - ZETA**2)


def step_response(t: np.ndarray, start: float, h: float) -> np.ndarray:
    """Unit-step response of a damped oscillator (Thomson, eq. 4.2-3), scaled by h."""
    s = np.clip(t - start, 0.0, None)
    phi = math.atan(ZETA / math.sqrt(1 - ZETA**2))
    y = 1 - np.exp(-ZETA * WN * s) * np.cos(WD * s - phi) / math.sqrt(1 - ZETA**2)
    return h * np.where(t >= start, y, 0.0)


def test_log_decrement_of_a_damped_oscillator():
    t = np.arange(0, 8, 1e-4)
    y = step_response(t, 0.5, 0.012)
    delta, zeta = log_decrement(t, y, 0.5)
    # y_end stands for the final value: 5e-6 of the step is still left after 7.5 s.
    assert delta == pytest.approx(2 * math.pi * ZETA / math.sqrt(1 - ZETA**2), rel=1e-4)
    assert zeta == pytest.approx(ZETA, rel=1e-4)


def test_settling_time_of_a_damped_oscillator():
    t = np.arange(0, 12, 1e-4)
    y = step_response(t, 0.5, 0.012)
    # Last time |y - 1| > 2 %: exactly where the response leaves the band for the last time.
    got = settling_time(t, y, 0.5, step=True)
    s = t - 0.5
    outside = np.abs(y / 0.012 - 1) > 0.02
    assert got == pytest.approx(s[np.flatnonzero(outside)[-1] + 1], abs=1e-12)
    # ... and close to the envelope estimate -ln(0.02 sqrt(1 - zeta^2)) / (zeta wn).
    assert got == pytest.approx(-math.log(0.02 * math.sqrt(1 - ZETA**2)) / (ZETA * WN), rel=0.1)
    assert math.isnan(settling_time(t[t < 2.0], y[t < 2.0], 0.5, step=True))


def test_pothole_descent_ratio():
    t = np.arange(0, 5, 1e-3)
    road = np.where((t > 0.5) & (t < 1.1), -0.05, 0.0)
    body = np.where(t > 0.5, -0.0125 * np.sin(np.pi * (t - 0.5) / 0.6), 0.0) * (t < 1.1)
    run = {
        "time": t,
        "rr.road_z": road,
        "rr.body_z": body,
        "rr.wheel_z": road,
        "rr.tyre_force": np.full_like(t, 3800.0),
    }
    fvm = {
        **run,
        **{f"{c}.{k}": run[f"rr.{k}"] for c in ("fl", "fr", "rl") for k in ("body_z", "wheel_z")},
    }
    m = event_measures(run, fvm, depth=0.05)
    assert m["pothole"]["qvm_sprung_descent_rel_depth"] == pytest.approx(0.25, rel=1e-4)
    assert m["input_start_s"] == pytest.approx(0.501) and m["input_end_s"] == pytest.approx(1.099)


def test_study1_pothole_at_road_speed_descends_a_quarter_of_its_depth():
    """The paper: 'the sprung mass only has time to descend by approximately one quarter of the
    pothole depth' while the input lasts: the QVM over the 50 mm x 600 mm pothole at 10 m/s."""
    from models.config.params import PACKAGE_DATA, Params
    from models.road.events import Event
    from stages.simulate import simulate
    from stages.study1 import input_window

    event = Event.load("pothole")
    assert event.speed == 10.0
    ch = simulate(Params.load(PACKAGE_DATA / "saloon.toml"), "qvm", event, duration=1.5)
    start, end = input_window(ch["time"], ch["rr.road_z"])
    assert 0.05 < end - start < 0.08  # about 0.06 s: "approximately an impulse"
    during = (ch["time"] >= start) & (ch["time"] <= end)
    descent = -ch["rr.body_z"][during].min() / 0.05
    assert 0.15 <= descent <= 0.35, descent


def test_study1_command_writes_figures_and_table(tmp_path, capsys):
    from pipeline.artifacts import read_json
    from pipeline.cli import main
    from stages.study1 import EVENTS, FIGURES

    sims, out = tmp_path / "sim", tmp_path / "study1"
    assert main(["--quiet", "study1", "--sim-dir", str(sims), "--out-dir", str(out)]) == 2
    assert "saloon-qvm-kerb.npz" in capsys.readouterr().err and not out.exists()
    for model in ("qvm", "fvm"):
        for event in EVENTS:
            run = ["--vehicle", "saloon", "--model", model, "--event", event]
            run += ["--duration", "2", "--step", "0.002"]
            out_sim = sims / f"saloon-{model}-{event}.npz"
            assert main(["--quiet", "simulate", *run, "--out", str(out_sim)]) == 0
    assert main(["--quiet", "study1", "--sim-dir", str(sims), "--out-dir", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [f"{stem}.png" for stem in FIGURES] + ["table.json", "table.md"]
    )
    table = read_json(out / "table.json")
    kerb = table["measures"]["kerb"]
    assert kerb["qvm"]["sprung_peak_m"] == pytest.approx(0.0186, abs=3e-4)  # 2 ms steps
    assert "| sprung peak (mm) | 18.5" in (out / "table.md").read_text()

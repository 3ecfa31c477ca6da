"""The design loop (``durability optimise``, pipeline/campaign/optimise.py) over several axes.

The search against problems whose optimum is known analytically (Lagrange conditions), its
reproducibility (same seed, same sequence of designs), its study settings' refusals, and the
command's whole path (cases, Dask-free execution in this process, optimise.json, history.csv,
index.html) on the saloon, whose simulations are cheap.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from input_files import saloon_study_text
from models.runtime.errors import InputError
from pipeline.campaign.constraint import parse_constraint
from pipeline.campaign.optimise import DEFAULTS, Evaluation, Settings, optimise, settings_of
from pipeline.campaign.study import load_study
from pipeline.cli import main

ROOT = Path(__file__).resolve().parent.parent


def _evaluator(objective, constrained, constraint, calls=None):
    def evaluate(points, phase):
        if calls is not None:
            calls.append((phase, [dict(p) for p in points]))
        out = []
        for x in points:
            g = constrained(x)
            out.append(Evaluation(f"case{len(out)}", x, objective(x), g, constraint.holds(g)))
        return out

    return evaluate


def test_two_axes_reach_the_lagrange_optimum_on_a_curved_boundary():
    # minimise a + 2 b subject to a b >= 8 on [0.5, 8]^2: 1 = lambda b, 2 = lambda a, so
    # a = 2 b, b = 2, a = 4, objective 8 (the optimum is on the boundary, inside the box)
    c = parse_constraint("g >= 8")
    s = Settings(
        ["a", "b"], np.array([0.5, 0.5]), np.array([8.0, 8.0]), np.array([0.05, 0.05]), 4, 1
    )
    r = optimise(_evaluator(lambda x: x["a"] + 2 * x["b"], lambda x: x["a"] * x["b"], c), s, c)
    best = r.best()
    assert r.converged and best.feasible
    a, b = best.x["a"], best.x["b"]
    assert abs(a - 4.0) <= 0.05 and abs(b - 2.0) <= 0.05  # within the tolerance of each axis
    # the last poll's step (axis units): the step halves from a quarter of the range until it
    # is below the tolerance, so the last poll was at the last step not below it (7.5 / 128)
    delta = s.step * 7.5
    while delta / 2 >= 0.05:
        delta /= 2
    # that poll's move a -> a - delta left the feasible region: a b < 8 + delta b; hence, as
    # a + 2 b = 2 sqrt(2 a b) + (sqrt(a) - sqrt(2 b))^2 and sqrt(16 + 2 e) <= 4 + e / 4 (and
    # sqrt(a) + sqrt(2 b) > sqrt(15) near the optimum), the objective exceeds 8 by at most
    # delta b / 2 + (a - 2 b)^2 / 15; no feasible design does better than 8 (Lagrange)
    assert 8.0 <= a * b < 8.0 + delta * b
    assert 8.0 <= best.objective <= 8.0 + delta * b / 2 + (a - 2 * b) ** 2 / 15
    assert len(r.evaluations) <= s.max_evaluations
    assert r.evaluations[:4] and all(e.phase == "screen" for e in r.evaluations[:4])


def test_a_steep_life_bound_ends_on_the_box_corner_it_should():
    # mass 4 + 0.9 w + 0.15 t, life 3e5 ((w/5)^0.5 (t/34)^2)^8 >= 3e5 on w 3-7 mm, t 30-38 mm:
    # Lagrange gives t = 24 w, beyond the box, so t = 38 and w = 5 (34/38)^4 = 3.2047 mm
    c = parse_constraint("life >= 3e5")
    s = Settings(
        ["w", "t"], np.array([3.0, 30.0]), np.array([7.0, 38.0]), np.array([0.5, 1.0]), 4, 1
    )
    life = lambda x: 3e5 * ((x["w"] / 5) ** 0.5 * (x["t"] / 34) ** 2) ** 8  # noqa: E731
    r = optimise(_evaluator(lambda x: 4 + 0.9 * x["w"] + 0.15 * x["t"], life, c), s, c)
    best = r.best()
    assert r.converged
    assert best.x["t"] == 38.0 and best.x["w"] == pytest.approx(5 * (34 / 38) ** 4, abs=0.25)
    assert best.constrained >= 3e5
    # each poll evaluates at most the models' step and the 2 d + d (d - 1) directions (d = 2);
    # the whole search fits in a third of the default budget (60 evaluations, about an hour of
    # 16 mm arms on two workers)
    assert len(r.evaluations) <= s.screen + r.rounds * (1 + 4 + 2)
    assert len(r.evaluations) <= DEFAULTS["max_evaluations"] // 3


def test_one_axis_and_an_upper_bound():
    # minimise (x - 1)^2 subject to x <= 0.3 on [-2, 2]: the optimum is the bound, x = 0.3
    c = parse_constraint("y <= 0.3")
    s = Settings(["x"], np.array([-2.0]), np.array([2.0]), np.array([0.01]), 2, 0)
    r = optimise(_evaluator(lambda x: (x["x"] - 1) ** 2, lambda x: x["x"], c), s, c)
    assert r.converged and r.best().x["x"] == pytest.approx(0.3, abs=0.02)
    assert r.best().constrained <= 0.3


def test_same_seed_same_sequence_and_an_infeasible_problem_says_so():
    c = parse_constraint("g >= 8")
    s = Settings(["a", "b"], np.array([0.5, 0.5]), np.array([8.0, 8.0]), np.array([0.2, 0.2]), 4, 7)
    f, g = (lambda x: x["a"] + 2 * x["b"]), (lambda x: x["a"] * x["b"])
    runs = []
    for _ in range(2):
        calls = []
        optimise(_evaluator(f, g, c, calls), s, c)
        runs.append(calls)
    assert runs[0] == runs[1]  # the same batches of designs, in the same order
    other = Settings(s.names, s.lo, s.hi, s.tolerance, 4, 8)
    calls = []
    optimise(_evaluator(f, g, c, calls), other, c)
    assert calls[0] != runs[0][0]  # another seed screens other designs
    never = parse_constraint("g >= 100")  # a b <= 64 in the box: no feasible design
    s.max_evaluations = 12
    r = optimise(_evaluator(f, g, never), s, never)
    assert r.best() is None and "no evaluated design" in r.notes[-1]
    assert len(r.evaluations) == 12  # the budget holds
    # the search walked towards the feasible region: its last incumbent is the corner (8, 8)
    assert max(e.constrained for e in r.evaluations) == 64.0


def test_nan_outputs_are_never_feasible_nor_best():
    c = parse_constraint("g >= 1")
    s = Settings(["a"], np.array([0.0]), np.array([1.0]), np.array([0.1]), 2, 0)
    r = optimise(_evaluator(lambda x: x["a"], lambda x: math.nan, c), s, c)
    assert r.best() is None and not any(e.feasible for e in r.evaluations)


SALOON_OPT = saloon_study_text(
    "saloon: the softest damper whose kerb bounce stays under a bound",
    kerb=0.6,
    pothole=0.6,
    outputs=["sim.fvm.kerb.rr.tyre_force.max", "sim.fvm.kerb.rr.body_z.max"],
    damper="range = [0.6, 1.4]",
    depth="range = [40, 50]",
    design='[design]\nkind = "lhs"\ncount = 2\nseed = 1\n',
    optimise="[optimise]\ntolerance = { damper = 0.1, depth = 2.5 }\nmax_evaluations = 5\n",
)


def test_study_settings_and_their_refusals(tmp_path):
    c = parse_constraint("sim.fvm.kerb.rr.body_z.max <= 1")
    study = tmp_path / "s.toml"
    study.write_text(SALOON_OPT)
    s = settings_of(load_study(study), "sim.fvm.kerb.rr.tyre_force.max", c)
    assert s.names == ["damper", "depth"] and s.tolerance.tolist() == [0.1, 2.5]
    assert (s.screen, s.batch, s.max_evaluations) == (2, 2, 5)
    for old, new, field in (
        ("tolerance = { damper = 0.1, depth = 2.5 }", "tolerance = 0.1", "optimise.tolerance"),
        ("depth = 2.5 }", "depth = 20 }", "optimise.tolerance.depth"),
        ("max_evaluations = 5", "step = 0.9", "optimise.step"),
        ("max_evaluations = 5", "batch = 0", "optimise.batch"),
        ("max_evaluations = 5", "screen = 1.5", "optimise.screen"),
    ):
        study.write_text(SALOON_OPT.replace(old, new))
        with pytest.raises(InputError, match=field.replace(".", r"\.")):
            settings_of(load_study(study), "sim.fvm.kerb.rr.tyre_force.max", c)
    study.write_text(SALOON_OPT)
    with pytest.raises(InputError, match="outputs.keys"):
        settings_of(load_study(study), "sim.fvm.kerb.rr.body_z.min", c)


def test_the_command_on_the_saloon_writes_its_answer_and_reruns_nothing(tmp_path, capsys):
    study = tmp_path / "saloon-opt.toml"
    study.write_text(SALOON_OPT)
    build = tmp_path / "build"
    argv = [
        "optimise",
        "--study",
        str(study),
        "--minimise",
        "sim.fvm.kerb.rr.tyre_force.max",
        "--subject-to",
        "sim.fvm.kerb.rr.body_z.max <= 1",
        "--workers",
        "0",
        "--build",
        str(build),
    ]
    assert main(argv) == 0
    folder = build / "campaigns" / "saloon-opt"
    result = json.loads((folder / "optimise.json").read_text())
    with open(folder / "history.csv", newline="") as f:
        history = list(csv.DictReader(f))
    assert len(history) == len(result["evaluations"]) == 5  # the budget
    feasible = [e for e in result["evaluations"] if e["feasible"]]
    assert feasible, "the bound of 1 m holds for every design"
    best = min(feasible, key=lambda e: e["objective"])
    assert result["best"]["x"] == best["x"] and result["best"]["margin"] > 0
    assert [h["best"] for h in history].count("True") == 1
    assert "Design loop" in (folder / "index.html").read_text()
    first = (folder / "history.csv").read_bytes()
    assert main(argv) == 0  # the same seed: the same designs, all already in the store
    assert (folder / "history.csv").read_bytes() == first
    assert json.loads((folder / "campaign.json").read_text())["steps_ran"] == 0


def test_constraint_margin_and_holds_for_every_operator():
    for text, inside, outside, margin in (
        ("k >= 3", 4.0, 2.0, 1.0),
        ("k > 3", 4.0, 3.0, 1.0),
        ("k <= 3", 2.0, 4.0, 1.0),
        ("k < 3", 2.0, 3.0, 1.0),
    ):
        c = parse_constraint(text)
        assert c.holds(inside) and not c.holds(outside)
        assert c.margin(inside) == margin and c.margin(outside) <= 0


def test_a_bad_optimise_setting_exits_2_naming_it(tmp_path, capsys):
    study = tmp_path / "bad.toml"
    study.write_text(SALOON_OPT.replace("max_evaluations = 5", "max_evaluations = 0"))
    argv = ["optimise", "--study", str(study), "--minimise", "sim.fvm.kerb.rr.tyre_force.max"]
    argv += ["--subject-to", "sim.fvm.kerb.rr.body_z.max <= 1", "--workers", "0"]
    assert main(argv + ["--build", str(tmp_path / "build")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "optimise.max_evaluations" in err[0] and "bad.toml" in err[0]
    assert not (tmp_path / "build" / "campaigns").exists()  # nothing written

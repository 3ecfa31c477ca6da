"""The shipped arm's design record (pipeline/stage_artifacts/arm_design.py): its constraints
judged on a run's summary, the one that binds found by hand, and a bad record refused naming
its field."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from models.runtime.errors import InputError
from models.runtime.paths import PROJECT_ROOT
from pipeline.stage_artifacts.arm_design import design_summary, load_design_record
from stages.report.arm_design import arm_design_section

GOOD = {
    "study": '"studies/arm-al-mount.toml"',
    "objective": '"arm.mass <= 6.0"',
    "geometry": '"meshes/lower_arm_al_best.toml"',
    "hardpoints": '"models/mpv.toml"',
    "found": '"the loop found it"',
    "constraints": '["fvm.load_factor >= 1", "strength_cases.jounce-3g.utilisation <= 1", '
    '"arm_checks.ball_joint_stiffness >= 3e6", "arm.damper_clearance >= 0.0035"]',
    "binding": '"strength_cases.jounce-3g.utilisation"',
    "why": '"the pad bends the front leg"',
}


def _record(tmp_path: Path, **change: str | None) -> Path:
    fields = GOOD | change
    path = tmp_path / "design.toml"
    path.write_text("".join(f"{k} = {v}\n" for k, v in fields.items() if v is not None))
    return path


def _summary(utilisation: float, load_factor: float, stiffness: float) -> dict:
    return {
        "fvm": {"load_factor": load_factor},
        "strength_cases": {
            "jounce-3g": {"max_von_mises": utilisation * 173e6, "allowable": 173e6},
        },
        "arm_checks": {"ball_joint_stiffness": stiffness},
    }


def test_the_binding_constraint_is_the_least_relative_margin(tmp_path):
    record = load_design_record(_record(tmp_path))
    # by hand: jounce-3g 0.9 of its allowable -> ln(1 / 0.9) = 0.1054; the life's load factor
    # 1.05 -> ln 1.05 = 0.0488 (binds); the ball joint 4.5 against 3 kN/mm -> ln 1.5 = 0.405
    d = design_summary(record, _summary(0.9, 1.05, 4.5e6), 5.9, "summary.json")
    assert d["binding"] == "fvm.load_factor >= 1"
    assert not d["binding_as_recorded"] and d["why"] is None
    margins = {r["constraint"]: r["relative_margin"] for r in d["constraints"]}
    assert margins["fvm.load_factor >= 1"] == pytest.approx(math.log(1.05), rel=1e-12)
    assert margins["strength_cases.jounce-3g.utilisation <= 1"] == pytest.approx(
        math.log(1 / 0.9), rel=1e-12
    )
    assert margins["arm_checks.ball_joint_stiffness >= 3e+06"] == pytest.approx(math.log(1.5))
    assert [r["relative_margin"] for r in d["constraints"]] == sorted(margins.values())
    assert d["passed"] and d["objective"] == {"bound": "arm.mass <= 6", "value": 5.9, "met": True}
    # with a longer life the strength case binds (0.95: ln(1 / 0.95) = 0.051, below the
    # damper clearance's ln(3.88 / 3.5) = 0.10), as the record says, and its reason is given
    d = design_summary(record, _summary(0.95, 1.25, 4.5e6), 5.9, "summary.json")
    assert d["binding"] == "strength_cases.jounce-3g.utilisation <= 1"
    assert d["binding_as_recorded"] and d["why"] == "the pad bends the front leg"
    page = arm_design_section(d)
    assert "the pad bends the front leg" in page.answer
    assert "Every design constraint is met" in page.answer


def test_a_constraint_or_the_objective_not_met_fails_the_design(tmp_path):
    record = load_design_record(_record(tmp_path))
    d = design_summary(record, _summary(1.02, 1.25, 4.5e6), 5.9, "summary.json")
    assert not d["passed"]
    assert d["constraints"][0]["constraint"].startswith("strength_cases.jounce-3g")
    assert not d["constraints"][0]["met"] and d["constraints"][0]["relative_margin"] < 0
    assert "NOT met" in arm_design_section(d).answer
    d = design_summary(record, _summary(0.9, 1.25, 4.5e6), 6.1, "summary.json")
    assert not d["passed"] and not d["objective"]["met"]


@pytest.mark.parametrize(
    "change, field",
    [
        ({"why": None}, "why"),
        ({"constraints": '["fvm.load_factor >= one"]'}, "constraints[0]"),
        ({"constraints": "[]"}, "constraints"),
        ({"objective": '"minimise the mass"'}, "objective"),
        ({"binding": '"arm.mass"'}, "binding"),
        ({"geometry": '"meshes/no_such_arm.toml"'}, "geometry"),
        ({"study": "3"}, "study"),
        ({"extra": '"x"'}, "extra"),
    ],
)
def test_a_bad_record_is_refused_naming_its_field(tmp_path, change, field):
    with pytest.raises(InputError) as exc:
        load_design_record(_record(tmp_path, **change))
    assert exc.value.field == field
    assert str(tmp_path / "design.toml") in str(exc.value)


def test_the_shipped_record_loads():
    record = load_design_record(PROJECT_ROOT / "meshes" / "arm_design.toml")
    assert record["geometry"] == PROJECT_ROOT / "meshes" / "lower_arm.toml"
    assert "DRAFT" not in record["found"] + record["why"]

"""The H-plate arm kept as a named variant (the 12.44 kg H-section forging shipped until 24 Dec
2026): its run file (models/runs/h-plate-arm.toml) is the default run on the variant's mesh
(meshes/lower_arm_h_plate.msh), so the variant's rows differ from the default run's by the arm
alone, and the studies that vary the H-plate's sections generate it from its geometry file
(meshes/lower_arm_h_plate.toml). Its mesh's own numbers: tests/test_mesh_import.py."""

from __future__ import annotations

from pathlib import Path

from meshes.arm_checks import family
from models.config import schemas
from models.config.params import Params
from models.runtime.paths import PROJECT_ROOT
from pipeline.campaign.study import load_study
from pipeline.plan import default_plan, load_run

RUNS = PROJECT_ROOT / "models" / "runs"
H_PLATE = PROJECT_ROOT / "meshes" / "lower_arm_h_plate"


def _lines(run_file: Path, build: Path) -> dict[str, str]:
    return {s.name: s.command_line() for s in default_plan(load_run(run_file), build)}


def test_the_variants_run_is_the_default_run_on_the_h_plate_mesh(tmp_path):
    """The same steps with the same command lines, but the mesh step's input, the arm's
    material (the H-plate's steel; reduce's --material, which the flex artifact carries on to
    the static and fatigue steps) and the report's run file (nothing run)."""
    run = load_run(RUNS / "h-plate-arm.toml")
    assert run.mesh_file == H_PLATE.with_suffix(".msh") and run.arm_generator is None
    default = _lines(RUNS / "default.toml", tmp_path)
    variant = _lines(RUNS / "h-plate-arm.toml", tmp_path)
    assert list(variant) == list(default)
    shipped = "--input meshes/lower_arm.msh "
    assert default["mesh"].count(shipped) == 1
    variant_mesh = "--input meshes/lower_arm_h_plate.msh "
    assert variant["mesh"] == default["mesh"].replace(shipped, variant_mesh)
    report = default.pop("report").replace("default.toml", "h-plate-arm.toml")
    assert variant.pop("report") == report
    del variant["mesh"], default["mesh"]
    shipped_material = (
        f"--material {load_run(RUNS / 'default.toml').options['reduce']['material']} "
    )
    assert default["reduce"].count(shipped_material) == 1
    assert variant.pop("reduce") == default.pop("reduce").replace(
        shipped_material, "--material steel "
    )
    # an option of the default run's (models/runs/default.toml) belongs in the variant's too
    assert variant == default


def test_the_h_plate_studies_generate_the_variant():
    """studies/arm-web.toml and arm-sections.toml vary section.web and section.thickness, keys
    of the H-plate family (the generator's default family): their runs generate the variant,
    whichever arm meshes/lower_arm.toml is."""
    geometry = H_PLATE.with_suffix(".toml")
    assert family(Params.load(geometry, schemas.LOWER_ARM_GEOMETRY)) == "h_plate"
    for name in ("arm-web", "arm-sections"):
        study = load_study(PROJECT_ROOT / "studies" / f"{name}.toml")
        assert study.run.arm_generator.resolve() == geometry, name
        assert {k for a in study.axes if a.file == "arm" for k in a.keys} >= {"section.web"}, name

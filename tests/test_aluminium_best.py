"""The aluminium arm with the deep damper mount (``meshes/lower_arm_al_best.toml``) and the
candidate to ship (``meshes/lower_arm_al_ship.toml``), each generated here at its own mesh
settings: two generations byte-identical (the generator is deterministic), its mass at most the
issue's 6.0 kg (Tet10 volume x 2700 kg/m^3), and the shipped arm's mesh checks
(tests/test_mesh_import.py): the bores' nodes on their cylinders within 20 um, at most 0.5 %
slivers (quality below 0.05) and none below 0.004. The meshes' node counts are recorded, not
bounded here: the shipped arm's node budget is the swap's (docs/validation.md "The aluminium
arm" has the counts)."""

from __future__ import annotations

import numpy as np
import pytest

from models.config import schemas
from models.config.params import Params
from models.fe.tet10 import tet10_volumes
from models.runtime.paths import PROJECT_ROOT
from pipeline.artifacts import read_npz
from pipeline.cli import main
from tests import test_mesh_import as mesh_import_tests

RHO = 2700.0  # kg/m^3, EN AW-6082-T6 (EN 1999-1-1:2007, 3.2.5; models/materials.toml)


# the design loop's o2, and the candidate to ship (o2 with the damper bore relieved,
# docs/validation.md "The aluminium arm's damper boss relieved")
@pytest.fixture(scope="module", params=["lower_arm_al_best", "lower_arm_al_ship"])
def generated(request, tmp_path_factory):
    """The arm generated twice and imported once (``durability mesh``): (bytes, bytes, mesh,
    geometry file)."""
    from meshes.generate import generate_arm

    geometry = PROJECT_ROOT / "meshes" / f"{request.param}.toml"
    folder = tmp_path_factory.mktemp(request.param)
    out = []
    for name in ("a.msh", "b.msh"):
        generate_arm(folder / name, None, arm_file=geometry)
        out.append((folder / name).read_bytes())
    npz = folder / "arm.npz"
    assert main(["--quiet", "mesh", "--input", str(folder / "a.msh"), "--out", str(npz)]) == 0
    return out[0], out[1], read_npz(npz), geometry


def test_two_generations_are_byte_identical(generated):
    a, b, _, _ = generated
    assert a == b


def test_the_arm_weighs_at_most_six_kilograms(generated):
    """Tet10 volume (models/fe/tet10.tet10_volumes) x 2700 kg/m^3."""
    mesh = generated[2]
    mass = RHO * float(np.sum(tet10_volumes(mesh["nodes"], mesh["elements"])))
    assert 5.0 < mass <= 6.0


def test_the_shipped_arms_bore_and_sliver_checks_pass(generated):
    mesh = generated[2]
    mine = Params.load(generated[3], schemas.LOWER_ARM_GEOMETRY)
    shipped = Params.load(mesh_import_tests.ARM_GEOMETRY)
    for name in ("front_bushing", "rear_bushing", "ball_joint"):
        assert mine.quantity(f"{name}.bore", "m") == shipped.quantity(f"{name}.bore", "m")
    mesh_import_tests.test_shipped_arm_bores_on_their_hardpoints(mesh)
    mesh_import_tests.test_shipped_arm_has_no_bad_slivers(mesh)

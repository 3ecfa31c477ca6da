"""Parameter files: units converted to SI, dimensions checked, bad fields named."""

import math

import pytest

from models.config.params import Params
from models.runtime.errors import InputError


def _params(tmp_path, text):
    path = tmp_path / "p.toml"
    path.write_text(text)
    return Params.load(path)


def test_units_convert_to_si(tmp_path):
    p = _params(
        tmp_path,
        """
[corner]
k = { value = 239, unit = "N/mm", source = "paper" }
c = { value = 0.1, unit = "N s/mm", source = "paper" }
tor = { value = 46.74, unit = "N m/deg", source = "paper" }
pts = { value = [1, 2, 3], unit = "mm", source = "chosen" }
""",
    )
    c = p.section("corner")
    assert c.quantity("k", "N/m") == pytest.approx(239e3, rel=1e-15)
    assert c.quantity("c", "N s/m") == pytest.approx(100.0, rel=1e-15)
    assert c.quantity("tor", "N m/rad") == pytest.approx(46.74 * 180 / math.pi, rel=1e-15)
    assert c.quantity("pts", "m").tolist() == pytest.approx([1e-3, 2e-3, 3e-3])


@pytest.mark.parametrize(
    "text, field, expected",
    [
        ("m = 345\n", "m", "expected a table"),
        ("m = { value = 345 }\n", "m", "a value without its unit"),
        ('m = { value = 345, unit = "N" }\n', "m", "a unit convertible to kg"),
        ('m = { value = -1, unit = "kg" }\n', "m", "a positive value"),
        ("x = 1\n", "m", "missing"),
    ],
)
def test_bad_fields_are_named(tmp_path, text, field, expected):
    p = _params(tmp_path, text)
    with pytest.raises(InputError) as err:
        p.quantity(field, "kg", positive=True)
    assert str(err.value).startswith(f"{tmp_path / 'p.toml'}: {field}: ")
    assert expected in str(err.value)


def test_bad_toml_names_the_file(tmp_path):
    with pytest.raises(InputError, match="valid TOML"):
        _params(tmp_path, "m = = 1\n")


# -- strict files: schemas (models/config/schemas.py) --------------------------------------------------
import glob  # noqa: E402

from models.config import schemas  # noqa: E402
from models.config.params import OneOf, check_table  # noqa: E402

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
SHIPPED = {
    "models/events/*.toml": schemas.EVENT,
    "models/iso8608.toml": schemas.ISO8608,
    "models/missions/*.toml": schemas.MISSION,
    "models/materials.toml": schemas.MATERIALS,
    "models/load_cases.toml": schemas.LOAD_CASES,
    "models/runs/*.toml": schemas.RUN,
    "meshes/parts.toml": schemas.PARTS,
    "models/saloon.toml": schemas.VEHICLE,
    "models/mpv.toml": schemas.VEHICLE,
    "meshes/lower_arm*.toml": schemas.LOWER_ARM_GEOMETRY,  # the shipped arm and its variants
    "meshes/rigid_parts.toml": schemas.RIGID_PARTS_GEOMETRY,
    "meshes/arm_design.toml": schemas.ARM_DESIGN,  # the shipped arm's design record
}


@pytest.mark.parametrize("pattern", sorted(SHIPPED))
def test_every_shipped_file_passes_its_schema(pattern):
    files = sorted(glob.glob(str(ROOT / pattern)))
    assert files, pattern
    for f in files:
        Params.load(f, SHIPPED[pattern])


def test_stress_units_are_one_dimension(tmp_path):
    p = _params(
        tmp_path,
        'a = { value = 450, unit = "N/mm^2" }\nb = { value = 450, unit = "MPa" }\n'
        'c = { value = 4.5e8, unit = "N/m^2" }\n',
    )
    assert p.quantity("a", "Pa") == p.quantity("b", "Pa") == p.quantity("c", "Pa") == 450e6


@pytest.mark.parametrize(
    "text, words",
    [
        ('[t]\nheigth = { value = 1, unit = "m" }\n', ["t.heigth", "did you mean 'height'"]),
        ('[t]\nheight = { value = "1", unit = "m" }\n', ["t.height.value", "'1'"]),
        ('[t]\nheight = { value = true, unit = "m" }\n', ["t.height.value", "True"]),
        ('[t]\nheight = { value = [1, 2], unit = "m" }\n', ["t.height.value", "a single number"]),
        ('[t]\nheight = { value = 1, unit = "kg" }\n', ["t.height.unit", "convertible to m"]),
        ('[t]\nheight = { value = 1, units = "m" }\n', ["t.height.units", "did you mean 'unit'"]),
        ('[t]\nheight = { value = 1, unit = "m", uncertain = "yes" }\n', ["t.height.uncertain"]),
        ("[t]\nheight = 1\n", ["t.height", "a table { value"]),
        ('[t]\npoint = { value = [1, 2], unit = "m" }\n', ["t.point.value", "a list of 3 numbers"]),
        ("[t]\nname = 3\n", ["t.name", "a string"]),
        ('[t]\nmode = "fsat"\n', ["t.mode", "did you mean 'fast'"]),
        ("[u]\n", ["u", "a key known at the top level"]),
        ('[t.named.x]\nk = { value = 1, unit = "m" }\n', ["t.named.x.k", "did you mean 'kk'"]),
    ],
)
def test_schema_refusals_name_the_field(tmp_path, text, words):
    schema = {
        "t": {
            "height": "Q:m",
            "point": "Q:m:3",
            "name": "str",
            "mode": "str:fast|slow",
            "named": {"*": {"kk": "Q:m"}},
        }
    }
    with pytest.raises(InputError) as err:
        _params(tmp_path, text).check(schema)
    for w in words:
        assert w in str(err.value), (w, str(err.value))
    assert "\n" not in str(err.value)


def test_one_of_chooses_keys_by_kind_and_leaves_unknown_kinds_to_their_loader(tmp_path):
    schema = {"p": OneOf("kind", {"a": {"x": "Q:m"}, "b": {"y": "Q:s"}})}
    _params(tmp_path, '[p]\nkind = "a"\nx = { value = 1, unit = "mm" }\n').check(schema)
    with pytest.raises(InputError, match="p.y"):
        _params(tmp_path, '[p]\nkind = "a"\ny = { value = 1, unit = "s" }\n').check(schema)
    # a kind registered elsewhere (not in the schema yet): generic checks only
    _params(tmp_path, '[p]\nkind = "new"\nz = { value = 1, unit = "s" }\n').check(schema)
    with pytest.raises(InputError, match="p.z.value"):
        _params(tmp_path, '[p]\nkind = "new"\nz = { value = "1", unit = "s" }\n')


def test_quantity_form_is_checked_for_every_file_on_load(tmp_path):
    """Even a file read without a schema: quoted numbers and unknown units are refused."""
    with pytest.raises(InputError, match="a.value"):
        _params(tmp_path, 'a = { value = "239", unit = "N/mm" }\n')
    with pytest.raises(InputError, match="did you mean 'kN/m'"):
        _params(tmp_path, 'a = { value = 239, unit = "kN/mn" }\n')


def test_schema_grammar_errors_are_defects_not_input_errors():
    with pytest.raises(ValueError, match="unknown schema entry"):
        check_table({"a": 1}, {"a": "number"}, ROOT / "x.toml")

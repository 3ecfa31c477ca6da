"""The aluminium arm's damper mount and rear run-out parameters (meshes/i_section.py): each
optional length moves the solid where and as its geometry file says, probed with OpenCASCADE's
point-in-solid test at points placed by hand from the parameters; absent, the solid is the one
the file without it gives (the same volume to the last digit).

- ``i_section.mount_drop``: the bridge's part lower than the legs and the damper mount's land
  reach this far below the mount's height, the face under the boss unmoved: 1 mm below the
  bottom face it is solid under the boss with a 10 mm drop (down to the 58 mm legs' bottom
  face) and not without; 1 mm below the dropped face it is not.
- ``damper_mount.land_margin``: the land stands this far round the boss's plan; 1 mm inside
  its side, 24 mm from the damper's axis, it is solid for 8 mm (17 + 8 = 25 mm), beyond the
  44 mm bridge (22 mm) it is not for the default 3 mm.
- ``i_section.bridge_groove_clearance``: the rear leg's groove towards the rear eye ends this
  much earlier at the bridge (the land round the bridge's node, radius bridge / 2 + flange / 2 +
  clearance + this, blocks a groove band from the web's face, ``free_intervals``), so a point
  inside the old groove's mouth becomes solid.
- ``i_section.rear_groove_taper``: the rear leg's grooves run out over their own length: the
  floor at 1 mm from the web's face is reached later along the sloped end.
- ``damper_mount.relief``: the damper's bore cut along the boss alone and a sphere of this
  radius at each end, centred on the axis in the end face (points inside and outside it placed
  by hand); without it, o2's solid to the last digit; bad radii refused (exit 2, one line).
- ``bumpstop_pad.land_fillet``: the pad's land meets the front leg's side in a fillet of this
  radius (the boss fillet's 3 mm without it): a point in that corner's crevice air at 3 mm and
  solid at 15 mm, the volume added within the hand area of one and of both corners times the
  legs' height; bad radii refused (exit 2, one line).
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from models.runtime.gmsh_start import start_gmsh

BASE = "meshes/lower_arm_al.toml"


def _solid(data: dict, probes_of):
    """Build the arm of geometry ``data`` (a geometry file's table); returns (volume m^3, the
    point-in-solid answers of ``probes_of(arm, frame)``'s local points)."""
    import gmsh

    from meshes.arm import ArmFrame
    from meshes.i_section import build_i_section_arm
    from models.config import schemas
    from models.config.params import Params

    vehicle = Params.load("models/mpv.toml", schemas.VEHICLE)
    arm = Params(data, BASE)
    arm.check(schemas.LOWER_ARM_GEOMETRY)
    hp = vehicle.section("hardpoints.lower_arm")
    frame = ArmFrame(*(hp.quantity(k, "m") for k in ("front_pivot", "rear_pivot", "ball_joint")))
    start_gmsh(gmsh)
    gmsh.option.setNumber("General.Terminal", 0)
    try:
        body, _, _ = build_i_section_arm(gmsh, vehicle, arm)
        gmsh.model.occ.synchronize()
        volume = gmsh.model.occ.getMass(3, body)
        inside = [
            gmsh.model.isInside(3, body, list(frame.origin + frame.rot @ p))
            for p in probes_of(arm, hp, frame)
        ]
    finally:
        gmsh.finalize()
    return volume, inside


def _base() -> dict:
    with open(BASE, "rb") as f:
        return tomllib.load(f)


def _with(table: str, **mm) -> dict:
    data = _base()
    for key, value in mm.items():
        data[table][key] = {"value": value, "unit": "mm", "source": "chosen: test"}
    return data


def _mount_probes(arm, hp, frame):
    """Local points (m): under the boss, 1 mm and 11 mm below the mount's bottom face and 1 mm
    below its top face (the boss's foot); 1 mm inside an 8 mm land's side, 1 mm below its top."""
    d = frame.local(hp.quantity("damper_mount", "m"))
    r = arm.quantity("damper_mount.outer", "m") / 2
    face = arm.quantity("i_section.height", "m") / 2
    return [
        np.array([d[0], d[1], -face - 0.001]),
        np.array([d[0], d[1], -face - 0.011]),
        np.array([d[0], d[1] + r, face - 0.001]),
        np.array([d[0], d[1] - (r + 0.008 - 0.001), face - 0.001]),
    ]


def test_the_mounts_drop_and_land_margin_move_the_solid_as_stated():
    assert _base()["i_section"]["bridge_flange"]["value"] / 2 < 17 + 8 - 1  # beyond the bridge
    v0, inside0 = _solid(_base(), _mount_probes)
    v_default, same = _solid(_with("damper_mount", land_margin=3), _mount_probes)
    assert v_default == v0 and same == inside0  # the default: the arm's boss clearance, 3 mm
    assert inside0 == [0, 0, 1, 0]
    v1, inside1 = _solid(_with("i_section", mount_drop=10), _mount_probes)
    assert inside1 == [1, 0, 1, 0]
    # by hand: at least the land's 46 x 40 mm (less its rounded corners, (4 - pi) 3^2 mm^2)
    # x 10 mm, at most that plus the whole low bridge (44 mm wide, at most 0.1 m long) x 10 mm
    land = 0.046 * 0.040 - (4 - math.pi) * 0.003**2
    assert land * 0.010 < v1 - v0 < (land + 0.044 * 0.1) * 0.010
    v2, inside2 = _solid(_with("damper_mount", land_margin=8), _mount_probes)
    assert inside2 == [0, 0, 1, 1]
    # the land's strips outside the 44 mm bridge: 2 x 3 mm x at most the land's 56 mm x 38 mm
    assert 0 < v2 - v0 < 2 * 0.003 * 0.056 * 0.038


def _rear_groove_probes(gap_mm: float, taper_mm: float):
    """Local points (m) in the rear leg's groove next to the bridge, towards the rear eye, at
    mid-height: (a) in its mouth, 1 mm inside the flange's edge, 2 mm past where the sloped end
    meets that line; (b) 1 mm off the web's face, 3 mm past where a 20 mm run-out's floor
    starts. ``gap_mm`` and ``taper_mm``: the clearance and run-out the points are placed for."""

    def probes(arm, hp, frame):
        q = lambda k: arm.quantity(f"i_section.{k}", "m")  # noqa: E731
        r_l = frame.local(hp.quantity("rear_pivot", "m"))[:2]
        b_l = frame.local(hp.quantity("ball_joint", "m"))[:2]
        d_l = frame.local(hp.quantity("damper_mount", "m"))
        a = (b_l - r_l) / np.linalg.norm(b_l - r_l)
        n = np.array([-a[1], a[0]])  # the left band's side (free_intervals' positive offset)
        br = r_l + (b_l - r_l) * (d_l[1] - r_l[1]) / (b_l[1] - r_l[1])  # the bridge's node
        t_br = float((br - r_l) @ a)
        w, web = q("rear_flange"), q("web")
        radius = q("bridge_flange") / 2 + w / 2 + arm.quantity("section.boss_clearance", "m")
        radius += gap_mm * 1e-3
        end = t_br - math.sqrt(radius**2 - (web / 2) ** 2)  # the groove's mouth ends here
        inner, outer = web / 2, w / 2 + 0.003  # the groove tool's floor and mouth
        taper = taper_mm * 1e-3
        y_mouth = w / 2 - 0.001
        t_mouth = end - taper * (outer - y_mouth) / (outer - inner) - 0.002
        t_floor = end - 0.020 - 0.003
        return [
            np.array([*(r_l + t_mouth * a + y_mouth * n), 0.0]),
            np.array([*(r_l + t_floor * a + (inner + 0.001) * n), 0.0]),
        ]

    return probes


def test_the_rear_legs_run_out_moves_with_its_clearance_and_taper():
    data = _base()
    taper = data["i_section"]["groove_taper"]["value"]
    assert taper == 20  # the probes' placing assumes the file's 20 mm run-out
    v0, inside0 = _solid(data, _rear_groove_probes(0.0, taper))
    assert inside0 == [0, 0]  # both points in the groove
    v1, (mouth1, _) = _solid(
        _with("i_section", bridge_groove_clearance=10), _rear_groove_probes(0.0, taper)
    )
    assert mouth1 == 1 and v1 > v0  # the leg runs solid 10 mm further
    v2, (_, floor2) = _solid(_with("i_section", rear_groove_taper=30), _rear_groove_probes(0, 20))
    # the floor 1 mm off the web is reached 30 x 14/15 = 28 mm from the mouth's end, past the point
    assert floor2 == 1 and v2 > v0


@pytest.mark.parametrize(
    "key",
    [
        "damper_mount.land_margin",
        "i_section.bridge_groove_clearance",
        "i_section.rear_groove_taper",
        "i_section.mount_drop",
    ],
)
def test_the_new_lengths_are_refused_unless_positive(key):
    from meshes.arm_checks import check_arm_geometry
    from models.config.params import Params
    from models.runtime.errors import InputError

    table, name = key.split(".")
    data = _with(table, **{name: -1})
    with pytest.raises(InputError, match=key):
        check_arm_geometry(Params(data, BASE))


def test_a_drop_below_the_legs_bottom_is_refused():
    """The bridge's bottom no lower than the legs' (58 - 38) / 2 = 10 mm."""
    from meshes.arm_checks import check_arm_geometry
    from models.config.params import Params
    from models.runtime.errors import InputError

    check_arm_geometry(Params(_with("i_section", mount_drop=10), BASE))
    with pytest.raises(InputError, match="i_section.mount_drop"):
        check_arm_geometry(Params(_with("i_section", mount_drop=10.5), BASE))


def _relief_probes(arm, hp, frame):
    """Local points (m) near the damper boss's end (x = +half), in the plane of the bore's axis,
    for a 9 mm relief centred there: (a) 4 mm past the end, 7 mm below the axis (3.1 mm below
    the land's face), 8.06 mm from the centre; (b) 4 mm past, 8.5 mm below: 9.39 mm from it;
    (c) 2 mm inside the boss, 8 mm below the axis (1 mm into the bore's wall): 8.25 mm."""
    d = frame.local(hp.quantity("damper_mount", "m"))
    end = d[0] + arm.quantity("damper_mount.length", "m") / 2
    return [
        np.array([end + 0.004, d[1], d[2] - 0.007]),
        np.array([end + 0.004, d[1], d[2] - 0.0085]),
        np.array([end - 0.002, d[1], d[2] - 0.008]),
    ]


def _relief(mm: float) -> dict:
    data = _with("damper_mount", relief=mm)
    del data["damper_mount"]["overrun"]
    return data


def test_the_damper_bores_relief_is_a_sphere_where_stated():
    """damper_mount.relief: at each end of the bore (cut along the boss alone) a sphere of that
    radius centred on the axis in the end face; the 1 mm overrun's channel ends square."""
    data = _base()
    assert data["damper_mount"]["overrun"]["value"] == 1  # the square 1 mm channel
    assert data["damper_mount"]["bore"]["value"] == 14
    v0, inside0 = _solid(data, _relief_probes)
    assert inside0 == [1, 1, 1]
    v1, inside1 = _solid(_relief(9), _relief_probes)
    assert inside1 == [0, 1, 0]
    # by hand, per end: at least the sphere's cap below the land's face beyond the end face
    # (the axis 3.88 mm above the face: cap height h = 9 - 3.88 mm, half of pi h^2 (3 R - h) / 3)
    # less the 1 mm channel's segment under the face (7 mm circle, chord 3.88 mm below the
    # axis: 49 acos(3.88 / 7) - 3.88 sqrt(49 - 3.88^2) mm^2 x 1 mm); at most the whole sphere
    R, h, d = 9.0, 9.0 - 3.88, 3.88
    cap = math.pi * h**2 * (3 * R - h) / 6
    channel = 49 * math.acos(d / 7) - d * math.sqrt(49 - d**2)
    assert 2 * (cap - channel) * 1e-9 < v0 - v1 < 2 * (4 / 3) * math.pi * R**3 * 1e-9


def test_without_a_relief_the_solid_is_unchanged_to_the_last_digit():
    """The shipped aluminium candidate o2's solid without the key, as recorded at commit
    66a859b (before damper_mount.relief existed): 2199.0503226369588 cm^3."""
    with open("meshes/lower_arm_al_best.toml", "rb") as f:
        data = tomllib.load(f)
    assert "relief" not in data["damper_mount"]
    volume, _ = _solid(data, lambda arm, hp, frame: [])
    assert volume == 0.0021990503226369588


@pytest.mark.parametrize(
    "line, words",
    [
        ("relief = { value = -1,", ["damper_mount.relief", "positive"]),
        ("relief = { value = 6,", ["damper_mount.relief", "between the bore's 7", "got '6 mm'"]),
        ("relief = { value = 17,", ["damper_mount.relief", "the boss's 17 mm", "got '17 mm'"]),
        ("relief = { value = 9,", ["damper_mount.relief", "no damper_mount.overrun"]),
    ],
)
def test_a_bad_relief_is_refused_with_one_line_and_exit_2(tmp_path, capfd, line, words):
    lines = open(BASE).read().splitlines()
    if "overrun" not in words[1]:  # the overrun dropped unless the refusal is about it
        lines = [ln for ln in lines if not ln.startswith("overrun = ")]
    text = "\n".join(lines) + "\n"
    add = f'[damper_mount]\n{line} unit = "mm", source = "chosen: test" }}\n'
    assert_generate_refuses(tmp_path, capfd, text.replace("[damper_mount]\n", add), words)


def assert_generate_refuses(tmp_path, capfd, arm_text: str, words: list[str]) -> None:
    """``durability generate`` on the geometry file ``arm_text``: exit 2, one line on stderr
    with each of ``words``, no mesh written."""
    from pipeline.cli import main

    (tmp_path / "arm.toml").write_text(arm_text)
    out = tmp_path / "a.msh"
    args = ["generate", "--config", str(tmp_path / "arm.toml"), "--hardpoints", "models/mpv.toml"]
    try:
        code = main(["--quiet", *args, "--out", str(out)])
    except SystemExit as exc:
        code = int(exc.code)
    err = capfd.readouterr().err
    assert code == 2 and err.count("\n") == 1 and not out.exists(), err
    for word in words:
        assert word in err, (word, err)


SHIP = "meshes/lower_arm_al_ship.toml"


def _ship(land_fillet_mm: float | None) -> dict:
    """The shipping candidate's geometry with ``bumpstop_pad.land_fillet`` set (None: absent)."""
    with open(SHIP, "rb") as f:
        data = tomllib.load(f)
    data["bumpstop_pad"].pop("land_fillet", None)
    if land_fillet_mm is not None:
        data["bumpstop_pad"]["land_fillet"] = {"value": land_fillet_mm, "unit": "mm", "source": "x"}
    return data


def _land_corner(arm, hp, frame):
    """The pad's land's corner towards the front eye, by hand, in the plane: (the foot of the
    pad's axis on the front leg's side, the unit vector along the side towards the front eye,
    the unit normal out of the leg, how far the axis stands outside the side (m), the land's
    radius: the pad's radius + section.boss_clearance + section.boss_fillet)."""
    f, b = (
        frame.local(hp.quantity("front_pivot", "m"))[:2],
        frame.local(hp.quantity("ball_joint", "m"))[:2],
    )
    p = frame.local(hp.quantity("bumpstop_pad", "m"))[:2]
    a = (b - f) / np.linalg.norm(b - f)
    perp = np.array([-a[1], a[0]])
    s = float(perp @ (p - f))  # the pad's axis off the leg's axis
    half = arm.quantity("i_section.flange", "m") / 2
    out = math.copysign(1.0, s) * perp
    r = sum(arm.quantity(k, "m") for k in ("section.boss_clearance", "section.boss_fillet"))
    r += arm.quantity("bumpstop_pad.diameter", "m") / 2
    delta = abs(s) - half
    return p - delta * out, -a, out, delta, r


def _fillet_centre(r: float, delta: float, R: float) -> np.ndarray:
    """The centre (along, out; m) of a fillet of radius R touching the side (out = 0) and,
    outside it, the land's circle (radius r about (0, delta))."""
    return np.array([math.sqrt((r + R) ** 2 - (R - delta) ** 2), R])


def _fillet_area(r: float, delta: float, R: float) -> float:
    """The plan area (m^2) a fillet of radius R adds in the land's corner: the quadrilateral
    (land's centre, where the land's circle crosses the side, the fillet's tangent point on
    the side, the fillet's centre) less the land's sector and the fillet's sector in it."""
    centre, c = np.array([0.0, delta]), _fillet_centre(r, delta, R)
    cross = np.array([math.sqrt(r**2 - delta**2), 0.0])
    touch = np.array([c[0], 0.0])
    quad = [centre, cross, touch, c]
    area = 0.5 * abs(sum(np.cross(quad[i], quad[(i + 1) % 4]) for i in range(4)))
    angle = lambda u, v: math.acos(u @ v / np.linalg.norm(u) / np.linalg.norm(v))  # noqa: E731
    land = 0.5 * r**2 * angle(cross - centre, c - centre)
    fillet = 0.5 * R**2 * angle(touch - c, centre - c)
    return area - land - fillet


def _land_probes(arm, hp, frame):
    """Local points (m) at mid-height: 1 mm out of the front leg's side and 1 mm along it
    beyond where the pad's land's circle crosses 1 mm out (in the crevice of the land's
    corner), and beside the side beyond a 15 mm fillet's tangent point."""
    foot, along, out, delta, r = _land_corner(arm, hp, frame)
    x = math.sqrt(r**2 - (0.001 - delta) ** 2) + 0.001
    beyond = _fillet_centre(r, delta, 0.015)[0] + 0.001
    return [
        np.array([*(foot + x * along + 0.001 * out), 0.0]),
        np.array([*(foot + beyond * along + 0.001 * out), 0.0]),
    ]


def test_the_pad_lands_own_fillet_fills_its_corner_as_stated():
    """bumpstop_pad.land_fillet: the pad's land meets the front leg's side in a fillet of
    that radius instead of the boss fillet's 3 mm: the crevice point is air at 3 mm (by hand:
    within 3 mm of that fillet's centre) and solid at 15 mm (beyond 15 mm of its centre);
    past the 15 mm fillet's tangent point air in both. The volume added: the plan area each
    corner gains (by hand, :func:`_fillet_area`) times the legs' height, for at least the corner
    towards the front eye and at most both (the other stands partly in the bridge)."""
    from meshes.arm import ArmFrame
    from models.config import schemas
    from models.config.params import Params

    arm = Params(_ship(None), SHIP)
    hp = Params.load("models/mpv.toml", schemas.VEHICLE).section("hardpoints.lower_arm")
    frame = ArmFrame(*(hp.quantity(k, "m") for k in ("front_pivot", "rear_pivot", "ball_joint")))
    _, _, _, delta, r = _land_corner(arm, hp, frame)
    p = np.array([math.sqrt(r**2 - (0.001 - delta) ** 2) + 0.001, 0.001])
    assert np.linalg.norm(p - _fillet_centre(r, delta, 0.003)) < 0.003
    assert np.linalg.norm(p - _fillet_centre(r, delta, 0.015)) > 0.015
    v0, inside0 = _solid(_ship(None), _land_probes)
    v1, inside1 = _solid(_ship(15), _land_probes)
    assert inside0 == [0, 0] and inside1 == [1, 0]
    added = (_fillet_area(r, delta, 0.015) - _fillet_area(r, delta, 0.003)) * 0.058
    assert 0.058 == arm.quantity("i_section.leg_height", "m")
    assert added < v1 - v0 < 2 * added


@pytest.mark.parametrize(
    "value, words",
    [
        (-1, ["bumpstop_pad.land_fillet", "positive"]),
        (2, ["bumpstop_pad.land_fillet", "from section.boss_fillet's 3 mm", "got '2 mm'"]),
        (19, ["bumpstop_pad.land_fillet", "pad_groove_clearance's 18.6546 mm", "got '19 mm'"]),
    ],
)
def test_a_bad_land_fillet_is_refused_with_one_line_and_exit_2(tmp_path, capfd, value, words):
    text = open(SHIP).read()
    lines = [ln for ln in text.splitlines() if not ln.startswith("land_fillet = ")]
    add = f'[bumpstop_pad]\nland_fillet = {{ value = {value}, unit = "mm", source = "chosen: test" }}\n'
    assert_generate_refuses(
        tmp_path, capfd, "\n".join(lines).replace("[bumpstop_pad]\n", add) + "\n", words
    )


def test_a_land_fillet_on_the_h_plate_is_refused(tmp_path, capfd):
    text = open("meshes/lower_arm_h_plate.toml").read()
    add = '[bumpstop_pad]\nland_fillet = { value = 10, unit = "mm", source = "chosen: test" }\n'
    assert "[bumpstop_pad]\n" in text
    words = ["bumpstop_pad.land_fillet", "I-section only"]
    assert_generate_refuses(tmp_path, capfd, text.replace("[bumpstop_pad]\n", add), words)

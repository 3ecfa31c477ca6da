"""durability static: the full FE model under interface loads, against beam theory (a cantilever)
and a handbook stress concentration (Heywood's net-section Kt of a plate with a central hole,
meshed by the project's own gmsh generator); equilibrium of the reactions; bad input exits 2.

References are independent of the code under test: Euler-Bernoulli/Timoshenko formulas
(Timoshenko & Gere, Mechanics of Materials; shear correction 5/6 for a rectangle), and Heywood
(Designing by Photoelasticity, 1952; quoted in Peterson's Stress Concentration Factors, 3rd ed.,
Pilkey & Pilkey 2008, eq. 4.4 and Chart 4.1).
"""

from __future__ import annotations

import numpy as np
import pytest

from fe_meshes import beam_mesh_artifact
from models.fe.assembly import Material
from pipeline.artifacts import read_npz, write_npz
from pipeline.cli import main
from stages.reduce import reduce_body
from stages.static import interface_stiffness, solve_static

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)
L, B, H = 0.4, 0.02, 0.02  # m: a slender square cantilever (L / H = 20)
E, NU = STEEL.E, STEEL.nu
G_SHEAR = E / (2 * (1 + NU))
I_AREA = B * H**3 / 12
AREA = B * H


@pytest.fixture(scope="module")
def beam():
    mesh = beam_mesh_artifact(L, B, H, 20, 2, 2, element_type="tet10")
    mesh["interface_names"] = np.array(["root", "tip"])
    return reduce_body(mesh, STEEL, 1, solver="superlu")


def _mid_span_top(beam, x):
    nodes = beam["nodes"]
    return np.flatnonzero(
        (np.abs(nodes[:, 0] - x) < 1e-9)
        & (np.abs(nodes[:, 2] - H) < 1e-9)
        & (np.abs(nodes[:, 1] - B / 2) < 1e-9)
    )  # the top face's centre line


def test_cantilever_tip_force_matches_beam_theory(beam):
    P = 1000.0
    res = solve_static(beam, ["root"], [{"tip": np.array([0, 0, P, 0, 0, 0])}])
    tip = res.interface_motion["tip"][0]
    # Timoshenko: bending + shear deflection (kappa = 5/6)
    expected = P * L**3 / (3 * E * I_AREA) + P * L / (5 / 6 * G_SHEAR * AREA)
    assert tip[2] == pytest.approx(expected, rel=0.01)
    # slope at the tip: P L^2 / (2 E I) about -y (a +z force tilts the tip's x axis up)
    assert -tip[4] == pytest.approx(P * L**2 / (2 * E * I_AREA), rel=0.01)
    # bending stress on the top face at mid-span: sigma_xx = -M c / I with M = P (L - x)
    x = L / 2
    top = _mid_span_top(beam, x)
    sxx = res.stress[0, top, 0]
    np.testing.assert_allclose(sxx, -P * (L - x) * (H / 2) / I_AREA, rtol=0.01)
    np.testing.assert_allclose(res.von_mises[0, top], np.abs(sxx), rtol=0.02)
    # the root's reaction balances the load: force and moment about the root's centre
    R = res.reaction["root"][0]
    np.testing.assert_allclose(R[:3], [0, 0, -P], atol=1e-6 * P)
    np.testing.assert_allclose(R[3:], [0, P * L, 0], atol=1e-6 * P * L)


def test_cantilever_tip_moment_and_axial_force(beam):
    M, N = 50.0, 20e3
    res = solve_static(
        beam, ["root"], [{"tip": np.array([0, 0, 0, 0, -M, 0])}, {"tip": np.array([N, 0, 0])}]
    )
    tip_m, tip_n = res.interface_motion["tip"]
    # a moment -M about y bends the tip up: w = M L^2 / (2 E I), rotation M L / (E I)
    assert tip_m[2] == pytest.approx(M * L**2 / (2 * E * I_AREA), rel=0.01)
    assert -tip_m[4] == pytest.approx(M * L / (E * I_AREA), rel=0.01)
    top = _mid_span_top(beam, L / 2)
    np.testing.assert_allclose(res.stress[0, top, 0], -M * (H / 2) / I_AREA, rtol=0.01)
    # axial: u = N L / (E A) (the clamped ends' Poisson restraint is local), sigma = N / A
    assert tip_n[0] == pytest.approx(N * L / (E * AREA), rel=0.01)
    np.testing.assert_allclose(res.stress[1, top, 0], N / AREA, rtol=0.01)


def test_interface_stiffness_is_the_inverse_compliance(beam):
    k = interface_stiffness(beam, ["root"], "tip", np.array([0, 0, 1.0]))
    compliance = L**3 / (3 * E * I_AREA) + L / (5 / 6 * G_SHEAR * AREA)
    assert k == pytest.approx(1 / compliance, rel=0.01)


def _static(flex, load: str, out) -> int:
    """The exit status of ``durability static`` on ``flex`` clamped at its root, ``load`` (the
    --load option) applied, the result written to ``out``."""
    return main(
        ["--quiet", "static", "--flex", str(flex), "--fix", "root", "--load", load]
        + ["--out", str(out)]
    )


def test_cli_writes_the_contract_keys(tmp_path, beam):
    flex = tmp_path / "beam.npz"
    write_npz(flex, beam, {"stage": "test"})
    out = tmp_path / "static.npz"
    assert _static(flex, "tip:0,0,1000", out) == 0
    art = read_npz(out)
    n = len(beam["nodes"])
    assert art["displacement"].shape == (n, 3) and art["stress"].shape == (n, 6)
    assert art["von_mises"].shape == (n,)
    assert np.all(np.isfinite(art["von_mises"]))
    direct = solve_static(beam, ["root"], [{"tip": np.array([0, 0, 1000.0])}])
    np.testing.assert_allclose(art["stress"], direct.stress[0], rtol=1e-10, atol=1e-3)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--fix", "nowhere", "--load", "tip:0,0,1"], ["--fix", "nowhere"]),
        (["--fix", "root", "--load", "tip:0,0"], ["--load", "FX,FY,FZ"]),
        (["--fix", "root", "--load", "tip:0,0,nan"], ["--load"]),
        (["--fix", "root", "--load", "root:0,0,1"], ["--load", "root"]),
    ],
)
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, beam, argv, words):
    flex = tmp_path / "beam.npz"
    write_npz(flex, beam, {"stage": "test"})
    out = tmp_path / "out" / "static.npz"
    assert main(["--quiet", "static", "--flex", str(flex), *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    for w in words:
        assert w in err, err
    assert not out.exists()


# -- a stress concentration through the whole chain: gmsh -> mesh -> reduce -> static ----------
W, D, T_PLATE, L_PLATE = 0.040, 0.008, 0.004, 0.160  # m; d / W = 0.2, t / d = 0.5


def test_plate_with_hole_kt_matches_heywood(tmp_path):
    """Net-section Kt of a finite-width plate with a central hole in tension: Heywood's
    2 + (1 - d/W)^3 = 2.512 for d/W = 0.2 (Peterson, 3rd ed., eq. 4.4; Howland's exact plane-
    stress value 2.51). The plate is meshed by the project's generator code (meshes/specimens.py,
    the arm's hot-spot refinement: 1/3 of the hole radius on its wall), imported by durability
    mesh, assembled by durability reduce and solved by durability static; the peak sigma_xx on
    the hole's wall over the net-section stress F / ((W - d) t) is within 5 % (3-D plate with
    t/d = 0.5: the mid-plane peak lies above the plane-stress value; measured 2.602, +3.6 %)."""
    from meshes.specimens import plate_with_hole

    msh = tmp_path / "plate.msh"
    plate_with_hole(msh, L_PLATE, W, T_PLATE, D, size=0.004, hole_size=D / 6)
    mesh, flex, static = tmp_path / "plate.npz", tmp_path / "flex.npz", tmp_path / "static.npz"
    assert main(["--quiet", "mesh", "--input", str(msh), "--out", str(mesh)]) == 0
    assert (
        main(
            [
                "--quiet",
                "reduce",
                "--mesh",
                str(mesh),
                "--material",
                "steel",
                "--modes",
                "1",
                "--frame",
                "root",
                "--out",
                str(flex),
            ]
        )
        == 0
    )
    force = 10e3
    assert _static(flex, f"tip:{force},0,0", static) == 0
    art = read_npz(static)
    nodes = art["nodes"]
    wall = np.flatnonzero(np.abs(np.hypot(nodes[:, 0], nodes[:, 1]) - D / 2) < 1e-6)
    assert len(wall) > 50
    kt = art["stress"][wall, 0].max() / (force / ((W - D) * T_PLATE))
    heywood = 2 + (1 - D / W) ** 3
    assert abs(kt / heywood - 1) < 0.05, (kt, heywood)
    # the reaction at the clamped end balances the pull
    np.testing.assert_allclose(art["reaction.root"][:3], [-force, 0, 0], atol=1e-6 * force)

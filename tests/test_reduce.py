"""The reduce stage: Craig-Bampton basis, stress modes, the Exudyn body and the CLI.

References: a full (unreduced) FE solve of the same mesh with the same rigid interfaces;
Exudyn's own ComputeHurtyCraigBamptonModes and ComputePostProcessingModes on the same matrices.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from fe_meshes import beam_mesh_artifact, rigid_interface_basis
from models.fe.assembly import Material
from models.fe.rbe2 import interface_weights, make_interface
from models.fe.spd_factor import pardiso_available
from models.fe.stress_modes import stress_modes
from models.vehicle.flexible_body import csr_from_arrays, fem_from_arrays, interface_centres
from pipeline.artifacts import read_npz
from stages.reduce import reduce_body
from stages.reduce.craig_bampton import hcb_modes, hcb_modes_exudyn

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)
LENGTH, WIDTH, HEIGHT = 0.4, 0.04, 0.03
N_MODES = 6


def _beam(kind: str, n=(12, 2, 2)) -> dict[str, np.ndarray]:
    mesh = beam_mesh_artifact(LENGTH, WIDTH, HEIGHT, *n, element_type=kind)
    # a third interface in the middle of the top face (a pad), so that there are two
    # non-frame interfaces and 12 static modes
    nodes = mesh["nodes"]
    pad = np.flatnonzero(
        (np.abs(nodes[:, 2] - HEIGHT) < 1e-12)
        & (np.abs(nodes[:, 0] - LENGTH / 2) < LENGTH / 12 + 1e-12)
    )
    mesh["interface.pad"] = pad
    mesh["interface_names"] = np.array(["root", "tip", "pad"])
    return mesh


@pytest.fixture(scope="module")
def flex10():
    return reduce_body(_beam("tet10"), STEEL, N_MODES, solver="superlu")


def _full_static_solve(flex, load_iface: str, load6: np.ndarray) -> np.ndarray:
    """Unreduced FE solution with every interface rigid (RBE2 master-slave), the frame interface
    held, and the generalized force ``load6`` on the rigid coordinates of ``load_iface``."""
    n = 3 * len(flex["nodes"])
    K = csr_from_arrays(flex, "stiffness_matrix", n)
    P = rigid_interface_basis(flex)
    others = [str(s) for s in flex["interface_names"]][1:]
    # load6 is the generalized force on the interface's six rigid coordinates (T^T f): a force F
    # spread as w_i F over its nodes gives (F, 0), the rotation slots are (minus) a moment.
    rhs = [np.zeros(P.shape[1] - 6 * len(others))]
    rhs += [load6 if name == load_iface else np.zeros(6) for name in others]
    x = sla.spsolve((P.T @ K @ P).tocsc(), np.concatenate(rhs))
    return P @ x


def test_interface_weights_tet10_mid_nodes_and_centre():
    mesh = _beam("tet10")
    nodes, tris = mesh["nodes"], mesh["surface_triangles"]
    tip = mesh["interface.tip"]
    w = interface_weights(nodes, tris, tip)
    assert abs(w.sum() - 1) < 1e-14 and np.all(w > 0)  # mid-edge nodes carry area too
    centre = w @ nodes[tip]
    assert np.allclose(centre, [LENGTH, WIDTH / 2, HEIGHT / 2], atol=1e-14)
    # a set that covers no whole triangle gets equal weights
    line = tip[np.abs(nodes[tip, 2]) < 1e-12]
    assert np.allclose(interface_weights(nodes, tris, line), 1 / len(line))


def test_flex_arrays_contract(flex10):
    n = len(flex10["nodes"])
    m = flex10["mode_basis"].shape[1]
    assert m == 12 + N_MODES and int(flex10["n_static_modes"]) == 12
    assert flex10["stress_modes"].shape == (n, 6, m)
    hz = flex10["fixed_interface_hz"]
    assert hz.shape == (N_MODES,) and np.all(np.diff(hz) > 0) and hz[0] > 0
    assert abs(flex10["mass"] / (STEEL.rho * LENGTH * WIDTH * HEIGHT) - 1) < 1e-12
    assert list(flex10["interface_names"]) == ["root", "tip", "pad"]
    for name, c in interface_centres(flex10).items():
        w = flex10[f"interface_weight.{name}"]
        assert np.allclose(c, w @ flex10["nodes"][flex10[f"interface.{name}"]])
    # every mode is zero on the floating-frame interface
    root = flex10["interface.root"]
    assert np.abs(flex10["mode_basis"].reshape(n, 3, m)[root]).max() == 0.0


@pytest.mark.parametrize("load", ["force", "moment"])
def test_reduced_body_exact_for_interface_loads(flex10, load):
    """A load through an interface: the reduced solution (modal stiffness) gives the same
    displacements and stresses as the full FE solve of the same mesh (1e-6 relative)."""
    load6 = (
        np.array([0, 0, -2000.0, 0, 0, 0])
        if load == "force"
        else np.array([0, 0, 0, 30.0, 50.0, -20.0])
    )
    u_full = _full_static_solve(flex10, "tip", load6)
    psi = flex10["mode_basis"]
    n = 3 * len(flex10["nodes"])
    K = csr_from_arrays(flex10, "stiffness_matrix", n)
    tip_cols = slice(0, 6)  # tip is the second interface: static columns 0-5
    f_modal = np.zeros(psi.shape[1])
    f_modal[tip_cols] = load6
    q = np.linalg.solve(psi.T @ (K @ psi), f_modal)
    u_red = psi @ q
    assert np.abs(u_red - u_full).max() < 1e-6 * np.abs(u_full).max()
    s_full = stress_modes(flex10["nodes"], flex10["elements"], "tet10", STEEL, u_full[:, None])
    s_red = np.einsum("ncm,m->nc", flex10["stress_modes"], q)
    assert np.abs(s_red - s_full[:, :, 0]).max() < 1e-6 * np.abs(s_full).max()


def test_exudyn_ffrf_body_from_arrays_static_load_and_stress_sensor(flex10):
    """ffrf_interface_from_arrays -> ObjectFFRFreducedOrder with interface markers at the weighted
    centres; frame held at the root, a force on the tip marker: Exudyn's static solution and its
    StressLocal sensor equal the full FE solve (1e-6)."""
    import exudyn as exu
    from exudyn.itemInterface import (
        LoadForceVector,
        MarkerBodyRigid,
        ObjectGround,
        ObjectJointGeneric,
        SensorSuperElement,
    )

    from models.vehicle.flexible_body import add_interface_markers, ffrf_interface_from_arrays

    cms = ffrf_interface_from_arrays(flex10)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    body = cms.AddObjectFFRFreducedOrder(mbs, positionRef=[0, 0, 0])
    obj = body["oFFRFreducedOrder"]
    markers = add_interface_markers(mbs, obj, flex10)
    ground = mbs.AddObject(ObjectGround())
    root_centre = interface_centres(flex10)["root"]
    m_ground = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=root_centre))
    mbs.AddObject(
        ObjectJointGeneric(markerNumbers=[m_ground, markers["root"]], constrainedAxes=[1] * 6)
    )
    force = np.array([0.0, 0.0, -2000.0])
    mbs.AddLoad(LoadForceVector(markerNumber=markers["tip"], loadVector=force))
    probe = int(
        np.flatnonzero(
            (np.abs(flex10["nodes"][:, 0] - LENGTH / 4) < 1e-9)
            & (np.abs(flex10["nodes"][:, 2] - HEIGHT) < 1e-9)
        )[0]
    )
    sensor = mbs.AddSensor(
        SensorSuperElement(
            bodyNumber=obj,
            meshNodeNumber=probe,
            outputVariableType=exu.OutputVariableType.StressLocal,
            storeInternal=True,
        )
    )
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.solution.file.write = False
    settings.staticSolver.newton.relativeTolerance = 1e-12
    mbs.SolveStatic(settings)
    q = np.asarray(mbs.GetNodeOutput(body["nGenericODE2"], exu.OutputVariableType.Coordinates))
    u_full = _full_static_solve(flex10, "tip", np.concatenate([force, np.zeros(3)]))
    u_red = flex10["mode_basis"] @ q
    assert np.abs(u_red - u_full).max() < 1e-6 * np.abs(u_full).max()
    s_full = stress_modes(flex10["nodes"], flex10["elements"], "tet10", STEEL, u_full[:, None])
    s_exu = np.asarray(mbs.GetSensorValues(sensor))
    assert np.abs(s_exu - s_full[probe, :, 0]).max() < 1e-6 * np.abs(s_full[probe]).max()


def test_ffrf_interface_from_arrays_equals_exudyn(flex10):
    """The vectorised FFRF reduced-order quantities equal Exudyn's ObjectFFRFreducedOrderInterface
    built from the same FEMinterface (1e-12 relative, entry by entry)."""
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    from models.vehicle.flexible_body import ffrf_interface_from_arrays

    ref = ObjectFFRFreducedOrderInterface(fem_from_arrays(flex10)).GetDictionary()
    ours = ffrf_interface_from_arrays(flex10).GetDictionary()
    assert set(ref) == set(ours)
    for key, r in ref.items():
        if key in ("postProcessingModes", "rigidBodyNodeType"):
            assert (
                str(ours[key]) == str(r)
                if key == "rigidBodyNodeType"
                else np.array_equal(ours[key]["matrix"], r["matrix"])
            )
            continue
        r, o = np.asarray(r, float), np.asarray(ours[key], float)
        assert r.shape == o.shape, key
        assert np.abs(o - r).max() <= 1e-12 * max(np.abs(r).max(), 1e-300), key


def test_stress_modes_tet4_equal_exudyn_postprocessing_modes():
    from exudyn.FEM import KirchhoffMaterial

    mesh = _beam("tet4", n=(8, 2, 2))
    flex = reduce_body(mesh, STEEL, 4, solver="superlu")
    fem = fem_from_arrays(flex)
    fem.ComputePostProcessingModes(
        material=KirchhoffMaterial(STEEL.E, STEEL.nu, STEEL.rho),
        outputVariableType="OutputVariableType.StressLocal",
    )
    ref = np.asarray(fem.postProcessingModes["matrix"])
    ours = np.asarray(fem_from_arrays(flex).postProcessingModes["matrix"])
    assert ref.shape == ours.shape
    assert np.abs(ours - ref).max() < 1e-10 * np.abs(ref).max()


@pytest.mark.parametrize("solver", ["superlu", "pardiso"])
def test_basis_equals_exudyn_hurty_craig_bampton(flex10, solver):
    if solver == "pardiso" and not pardiso_available():
        pytest.skip("pypardiso not installed (a dependency on x86_64 only)")
    fem = fem_from_arrays(flex10)
    nodes = flex10["nodes"]
    interfaces = [
        make_interface(n, nodes, flex10["surface_triangles"], flex10[f"interface.{n}"])
        for n in flex10["interface_names"]
    ]
    ref = hcb_modes_exudyn(fem, interfaces, N_MODES)
    ours = hcb_modes(fem.stiffnessMatrix, fem.massMatrix, nodes, interfaces, N_MODES, solver)
    assert ours.solver == solver
    assert np.abs(ours.eigenvalues / ref.eigenvalues - 1).max() < 1e-9
    assert np.abs(ours.basis - ref.basis).max() < 1e-8 * np.abs(ref.basis).max()


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "pipeline", "reduce", *args], capture_output=True, text=True
    )


@pytest.fixture(scope="module")
def mesh_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("mesh") / "beam.npz"
    np.savez(path, **_beam("tet10", n=(6, 1, 1)))
    return path


@pytest.mark.parametrize(
    "case", ["unknown material", "modes < 1", "missing mesh", "empty interface"]
)
def test_cli_bad_input_exits_2_one_line_nothing_written(tmp_path, mesh_file, case):
    out = tmp_path / "flex" / "x.npz"
    args = {"--mesh": str(mesh_file), "--material": "steel", "--modes": "4", "--out": str(out)}
    if case == "unknown material":
        args["--material"] = "unobtainium"
    elif case == "modes < 1":
        args["--modes"] = "0"
    elif case == "missing mesh":
        args["--mesh"] = str(tmp_path / "nope.npz")
    else:
        bad = dict(np.load(mesh_file))
        bad["interface.tip"] = np.array([], dtype=np.int64)
        args["--mesh"] = str(tmp_path / "bad.npz")
        np.savez(args["--mesh"], **bad)
    r = _cli(*[x for kv in args.items() for x in kv])
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "error" in r.stderr
    assert "unrecognized arguments" not in r.stderr and "usage" not in r.stderr
    assert not out.exists() and not out.with_suffix(".json").exists()


def test_cli_writes_flex_artifact_and_its_picture(tmp_path, mesh_file):
    out = tmp_path / "flex.npz"
    png = tmp_path / "flex.png"
    r = _cli(
        "--mesh",
        str(mesh_file),
        "--material",
        "steel",
        "--modes",
        "3",
        "--out",
        str(out),
        "--solver",
        "superlu",
    )
    assert r.returncode == 0, r.stderr
    flex = read_npz(out, required=("mass", "fixed_interface_hz", "stress_modes", "mode_basis"))
    assert abs(float(flex["mass"]) / (STEEL.rho * LENGTH * WIDTH * HEIGHT) - 1) < 1e-12
    # the picture is the report's own step (durability render), not a side output of reduce
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pipeline",
            "--quiet",
            "render",
            "--flex",
            str(out),
            "--out",
            str(png),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.with_suffix(".json").exists()


def test_interface_order_from_mesh_names_or_frame_option():
    from models.runtime.errors import InputError
    from stages.reduce import interface_order

    mesh = _beam("tet10", n=(4, 1, 1))
    assert interface_order(mesh) == ["root", "tip", "pad"]
    assert interface_order(mesh, frame="pad") == ["pad", "root", "tip"]
    del mesh["interface_names"]
    assert interface_order(mesh) == ["pad", "root", "tip"]  # alphabetical
    with pytest.raises(InputError):
        interface_order(mesh, frame="hub")


def test_one_interface_cantilever_every_solver_same_frequencies():
    """A clamped cantilever (one interface, no static modes): every solver reduces it and gives
    the same fixed-interface frequencies; the first two bending modes match Euler-Bernoulli
    (f = (beta L)^2 / (2 pi L^2) sqrt(E I / (rho A)), beta L = 1.8751, Rao, Mechanical
    Vibrations, table 8.4) about both axes."""
    mesh = beam_mesh_artifact(LENGTH, WIDTH, HEIGHT, 12, 2, 2, element_type="tet10")
    mesh = {k: v for k, v in mesh.items() if k != "interface.tip"}
    mesh["interface_names"] = np.array(["root"])
    solvers = ["superlu"] + (["pardiso", "auto"] if pardiso_available() else [])
    hz = {s: reduce_body(mesh, STEEL, 4, solver=s) for s in solvers}
    ref = hz["superlu"]
    assert int(ref["n_static_modes"]) == 0 and ref["mode_basis"].shape[1] == 4
    for s in solvers:
        assert np.abs(hz[s]["fixed_interface_hz"] / ref["fixed_interface_hz"] - 1).max() < 1e-9
    area = WIDTH * HEIGHT
    for k, inertia in enumerate(sorted([WIDTH * HEIGHT**3 / 12, HEIGHT * WIDTH**3 / 12])):
        f = 1.8751**2 / (2 * np.pi * LENGTH**2) * np.sqrt(STEEL.E * inertia / (STEEL.rho * area))
        assert abs(ref["fixed_interface_hz"][k] / f - 1) < 0.03, (k, ref["fixed_interface_hz"], f)


def test_traction_residual_flags_stress_that_loads_a_free_surface(capsys, monkeypatch):
    """|sigma n| / max |sigma_i|: 0 for a stress along the surface (sigma_xx on the top face
    z = H of the beam), 1 for the same stress acting across it (on the end face's normal x);
    the reduce stage's warning names a hot-spot node whose residual exceeds 10 %."""
    from models.fe.rbe2 import make_interface
    from models.fe.stress_tensor import traction_residual
    from stages.reduce import warn_unconverged_hot_spots

    monkeypatch.setattr("models.runtime.progress._quiet", False)  # an earlier --quiet CLI call
    along = traction_residual(np.array([[100e6, 0, 0, 0, 0, 0]]), np.array([[0, 0, 1.0]]))
    across = traction_residual(np.array([[100e6, 0, 0, 0, 0, 0]]), np.array([[1.0, 0, 0]]))
    np.testing.assert_allclose([along[0], across[0]], [0.0, 1.0], atol=1e-12)
    mesh = _beam("tet10")
    nodes = mesh["nodes"]
    ifaces = [
        make_interface(n, nodes, mesh["surface_triangles"], mesh[f"interface.{n}"])
        for n in ("root", "tip")
    ]
    S = np.zeros((len(nodes), 6, 1))
    top = np.flatnonzero(np.abs(nodes[:, 2] - HEIGHT) < 1e-12)
    S[top, 0, 0] = 100e6  # bending stress along the top face: no traction
    warn_unconverged_hot_spots(nodes, mesh, ifaces, S)
    assert "warning" not in capsys.readouterr().err
    S[top, 2, 0] = 30e6  # a 30 % normal stress on the free top face
    warn_unconverged_hot_spots(nodes, mesh, ifaces, S)
    err = capsys.readouterr().err
    assert "warning" in err and "traction" in err, err

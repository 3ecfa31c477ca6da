"""The default run's arm basis in the full vehicle against the former one.

The default run reduces the shipped arm to 15 static columns (no rotation columns at the ball
joint, damper mount and bump-stop pad, which the corner loads by forces alone), six
inertia-relief vectors and two normal modes (``durability reduce --basis mta --modes 8``,
models/runs/default.toml);
the former basis, 24 static columns and 20 fixed-interface normal modes (``--basis normal
--modes 20``), is the reference: an independent reduction of the same mesh, converged at the
solver's level (docs/benchmarks.md "The full vehicle's solve": 6.7e-5 of range from a 50-column
basis). The FVM with the flexible arm at fr on the Belgian block (both tracks), 1 ms: every
channel and the von Mises stress at every surface node of the arm.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_corner import MPV

from models.config.params import Params
from models.road.events import Event
from models.vehicle.corner_layout import RIGID_PARTS
from pipeline.artifacts import read_npz
from pipeline.cli import main
from stages.simulate.corner import simulate_corner

ROOT = Path(__file__).resolve().parents[1]
DURATION = 0.5  # s of the Belgian block (its largest channel differences lie at 0.40-0.51 s)


def _von_mises(s: np.ndarray) -> np.ndarray:
    """von Mises stress of (..., 6) Voigt stresses xx, yy, zz, yz, xz, xy."""
    a, b, c = s[..., 0], s[..., 1], s[..., 2]
    shear = (s[..., 3:] ** 2).sum(axis=-1)
    return np.sqrt(0.5 * ((a - b) ** 2 + (b - c) ** 2 + (c - a) ** 2) + 3.0 * shear)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The shipped arm meshed as the default run does, reduced both ways, and the FVM's
    channels with each: {basis: (flex arrays, channels)}."""
    d = tmp_path_factory.mktemp("basis")
    parts = ["--parts", str(ROOT / "meshes" / "parts.toml")]
    mesh = ["--input", str(ROOT / "meshes" / "lower_arm.msh"), "--units", "m", *parts]
    assert main(["--quiet", "mesh", *mesh, "--part", "lower_arm", "--out", str(d / "m.npz")]) == 0
    for part in RIGID_PARTS:
        stl = ["--input", str(ROOT / "meshes" / f"{part}.stl"), *parts]
        assert main(["--quiet", "mesh", *stl, "--part", part, "--out", str(d / f"{part}.npz")]) == 0
    rigid = {p: read_npz(d / f"{p}.npz") for p in RIGID_PARTS}
    vehicle = Params.load(MPV)
    out = {}
    for basis, modes in (("normal", "20"), ("mta", "8")):
        flex_file = d / f"{basis}.npz"
        cmd = ["--mesh", str(d / "m.npz"), "--material", "steel", "--basis", basis]
        assert main(["--quiet", "reduce", *cmd, "--modes", modes, "--out", str(flex_file)]) == 0
        flex = read_npz(flex_file)
        channels = simulate_corner(
            vehicle,
            "fvm",
            Event.load("belgian-block"),
            duration=DURATION,
            arm="flexible",
            flex=flex,
            parts=rigid,
        )
        out[basis] = (flex, channels)
    return out


def test_the_default_basis_has_23_columns_and_the_former_44(runs):
    assert runs["normal"][0]["mode_basis"].shape[1] == 44
    flex = runs["mta"][0]
    assert flex["mode_basis"].shape[1] == 23 and int(flex["n_static_modes"]) == 15
    assert sorted(flex["force_only_interfaces"]) == ["ball_joint", "bumpstop_pad", "damper_mount"]


def test_channels_within_4e_4_of_their_range(runs):
    ref, new = runs["normal"][1], runs["mta"][1]
    worst = (0.0, "")
    for key, a in ref.items():
        if key in ("time", "arm.modal_q") or np.ptp(a) == 0.0:
            continue
        e = float(np.abs(new[key] - a).max() / np.ptp(a))
        worst = max(worst, (e, key))
    assert worst[0] < 4e-4, worst  # measured 2.5e-4 (arm.ball_joint.force); over 1 s 2.0e-4


def test_surface_stress_within_8e_3_of_the_peak_range(runs):
    """sigma(node, t) = S[node] q(t) with each basis's own stress modes (Exudyn's recovery)."""
    (f0, c0), (f1, c1) = runs["normal"], runs["mta"]
    surface = np.asarray(f0["surface_nodes"])
    worst, peak_range = 0.0, 0.0
    for block in np.array_split(surface, 8):
        s0 = np.einsum("nkm,tm->tnk", f0["stress_modes"][block], c0["arm.modal_q"])
        s1 = np.einsum("nkm,tm->tnk", f1["stress_modes"][block], c1["arm.modal_q"])
        v0 = _von_mises(s0)
        worst = max(worst, float(np.abs(_von_mises(s1) - v0).max()))
        peak_range = max(peak_range, float(np.ptp(v0, axis=0).max()))
    # the block loads the arm: measured 34.8 MPa on the aluminium arm (25 Dec 2026; the H-plate
    # 190 MPa, 224 MPa over 1 s)
    assert peak_range > 20e6
    # measured 5.4e-3 of 34.8 MPa (0.19 MPa) on the aluminium arm; the H-plate's 1.3e-3 of
    # 190 MPa (0.25 MPa) was the same difference in MPa over a larger range
    assert worst < 8e-3 * peak_range, (worst, peak_range)

"""The hot-spot convergence study (tools/mesh_convergence.py, meshes/convergence.json): its
measurements against independent references.

* the hot-spot table and the critical point's value and traction residual, on a beam held by
  two springs under a mid-span force, against beam theory (the end springs' moment of
  tests/test_load_cases.py's beam: Timoshenko & Gere, Mechanics of Materials) and against the
  free surface's zero traction;
* the peak state (the default run's load at its fatigue-critical node) on a made-up build
  folder, against a brute-force search written here with the von Mises formula spelled out;
* the recorded study: at the shipped mesh's critical node, the full FE solution under the
  simulation's interface forces at the peak against the simulation's own stress there (the
  Craig-Bampton modes' recovery: a different model and solver of the same instant).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from test_load_cases import I_AREA, STEEL, B, H, L, beam  # noqa: F401 (the beam fixture)

from models.runtime.paths import PROJECT_ROOT
from stages.static import solve_static
from tools.mesh_convergence import critical_point, hot_spot_table, peak_state


def test_hot_spot_table_and_critical_point_against_beam_theory(beam):  # noqa: F811
    """A mid-span force P, the ends on springs (k_s, k_r): the bending moment at x from the
    root M(x) = P x / 2 - M_e, M_e = k_r theta_P / (1 + k_r L / (2 E I)), theta_P =
    P L^2 / (16 E I); the top face's stress M c / I. A spot at the quarter span's top face with
    radius r: the peak at x = L / 4 + r (the moment grows towards the force)."""
    P, k_s, k_r = 1000.0, 4.0e6, 40.0 * 180.0 / np.pi
    spring = np.diag([k_s] * 3 + [k_r] * 3)
    res = solve_static(
        beam, [], [{"mid": np.array([0, 0, P, 0, 0, 0])}], springs={"root": spring, "tip": spring}
    )
    EI = STEEL.E * I_AREA
    m_end = k_r * (P * L**2 / (16 * EI)) / (1 + k_r * L / (2 * EI))

    def sigma(x):
        return abs(P * x / 2 - m_end) * (H / 2) / I_AREA

    r = 0.011  # just over half an element (20 mm long): the ball holds top-face nodes
    spot = np.array([[L / 4, B / 2, H]])
    (row,) = hot_spot_table(beam, res.von_mises[0], res.stress[0], spot, r)
    x_peak = beam["nodes"][row["node"], 0]
    assert L / 4 < x_peak <= L / 4 + r
    # measured 0.2 % (the peak) and 1.9 % (the point) below beam theory on this 2 x 2 Tet10
    # section, the traction residual 0.9 % and 0.6 %
    assert row["peak_von_mises"] == pytest.approx(sigma(x_peak), rel=0.025)
    assert row["traction_residual"] < 0.02  # a plane free face, the stress along it
    point = critical_point(beam, res.von_mises[0], res.stress[0], spot[0] + [0.001, 0, 0])
    assert point["distance_mm"] == pytest.approx(1.0)
    assert point["von_mises"] == pytest.approx(sigma(L / 4), rel=0.025)
    assert point["traction_residual"] < 0.02


def _von_mises(s):
    xx, yy, zz, yz, xz, xy = s.T
    return np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (yz**2 + xz**2 + xy**2)
    )


def test_peak_state_is_the_critical_nodes_largest_stress_over_the_runs_simulations(tmp_path):
    rng = np.random.default_rng(7)
    n_nodes, n_modes, node = 12, 4, 5
    modes = rng.normal(size=(n_nodes, 6, n_modes)) * 1e8
    nodes = rng.normal(size=(n_nodes, 3))
    (tmp_path / "damage").mkdir()
    (tmp_path / "flex").mkdir()
    (tmp_path / "sim").mkdir()
    summary = {
        "qvm": {"damage": 2e-5, "critical_node": node},
        "fvm": {"damage": 1e-5, "critical_node": 3},
    }
    (tmp_path / "damage" / "summary.json").write_text(json.dumps(summary))
    np.savez(tmp_path / "flex" / "lower_arm.npz", stress_modes=modes, nodes=nodes)
    best = (0.0, None)
    for model in ("qvm", "fvm"):
        for event in ("kerb", "belgian-block"):
            t = np.linspace(0, 1, 50)
            q = rng.normal(size=(50, n_modes))
            forces = {n: rng.normal(size=(50, 3)) for n in ("ball_joint", "damper_mount")}
            arrays = {f"arm.{n}.force": f for n, f in forces.items()}
            np.savez(
                tmp_path / "sim" / f"mpv-{model}-{event}.npz",
                time=t,
                **{"arm.modal_q": q},
                **arrays,
            )
            vm = _von_mises(np.einsum("sm,tm->ts", modes[node], q))
            k = int(np.argmax(vm))
            if vm[k] > best[0]:
                best = (vm[k], (model, event, t[k], {n: f[k] for n, f in forces.items()}))
    state = peak_state(tmp_path)
    model, event, time, forces = best[1]
    assert state["node"] == node  # the governing (larger-damage) model's critical node
    assert (state["model"], state["event"]) == (model, event)
    assert state["time_s"] == time
    assert state["von_mises_sim"] == pytest.approx(best[0], rel=1e-12)
    for n, f in forces.items():
        np.testing.assert_allclose(state["forces_N"][n], f)


def test_recorded_peak_state_full_fe_against_the_simulations_modal_stress():
    study = json.loads((PROJECT_ROOT / "meshes" / "convergence.json").read_text())
    state = study["peak_state"]
    shipped = next(m for m in study["meshes"] if m["mesh"] == "shipped")
    point = shipped["peak_state"]["critical_point"]
    assert point["node"] == state["node"] and point["distance_mm"] < 0.01
    # measured 25 Dec 2026 on the aluminium arm: 83.05 MPa static against 81.11 from the modes
    # (+2.4 %; the arm's inertia and weight, left out of the static solve, unbalance the five
    # interface forces by 1.2 % of the largest at that instant); the H-plate's 223.39 both
    assert point["von_mises"] == pytest.approx(state["von_mises_sim"], rel=0.03)

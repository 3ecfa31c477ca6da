"""The strain-life route against pyLife 2.3.1 (an independent implementation, test-only), the
FKM non-linear guideline's worked examples as pyLife reproduces them, and hand solutions of
Neuber + Masing + SWT written out here (explicit equations solved by scipy's brentq)."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from fe_meshes import beam_mesh_artifact, box_tet10, surface_triangles
from models.config.materials import load_strain_life, uniform_material_law
from models.config.params import PACKAGE_DATA, Params
from models.runtime.errors import InputError
from pipeline.cli import main
from pylife_reference import pylife_p_ram
from stages.fatigue import fkm_nonlinear
from stages.fatigue.damage_parameter import SWT
from stages.fatigue.hcm import run_sequence
from stages.fatigue.notch import local_stress, ro_strain
from stages.fatigue.strain_life import mission_plan
from stages.fatigue.support import fkm_support_factor, nodal_gradient, related_gradient

warnings.filterwarnings("ignore", category=FutureWarning)
MPA = 1e6


# --- cyclic curve and notch rules ------------------------------------------------------------
def test_ramberg_osgood_against_pylife():
    from pylife.materiallaws.rambgood import RambergOsgood

    ref = RambergOsgood(210.5e3, 1078, 0.133).strain(700.0)
    ours = ro_strain(700 * MPA, 210.5e9, 1078 * MPA, 0.133)
    assert ref == pytest.approx(0.042236, abs=5e-7)
    assert ours == pytest.approx(ref, rel=1e-12)


def test_extended_neuber_against_pylife():
    from pylife.materiallaws.notch_approximation_law import ExtendedNeuber

    loads = np.array([150.0, 175.0, 200.0])
    ref = ExtendedNeuber(206e3, 1184, 0.187, 3.5).stress(loads)
    ours = local_stress(loads * MPA, 206e9, 1184 * MPA, 0.187, "neuber", 3.5) / MPA
    np.testing.assert_allclose(ours, [148.46, 171.67, 193.70], atol=5e-3)
    np.testing.assert_allclose(ours, ref, rtol=1e-6)  # pyLife's Newton stops at 1e-4


def test_seeger_beste_against_pylife():
    from pylife.materiallaws.notch_approximation_law_seegerbeste import SeegerBeste

    from stages.fatigue.notch import branch

    loads = np.array([150.0, 175.0, 200.0, 400.0, 800.0])
    sb = SeegerBeste(206e3, 1184, 0.187, 3.5)
    ours = local_stress(loads * MPA, 206e9, 1184 * MPA, 0.187, "seeger-beste", 3.5) / MPA
    np.testing.assert_allclose(ours, sb.stress(loads), rtol=1e-8)
    ours2 = [branch(2 * x * MPA, 206e9, 1184 * MPA, 0.187, 2, 3.5)[0] / MPA for x in loads]
    np.testing.assert_allclose(ours2, sb.stress_secondary_branch(2 * loads), rtol=1e-8)


@pytest.mark.parametrize("rule", ["neuber", "glinka"])
def test_notch_rules_solve_their_equations(rule):
    E, K, n = 206e9, 1184 * MPA, 0.187
    eps = lambda s: s / E + (s / K) ** (1 / n)  # noqa: E731
    for L in (100 * MPA, 400 * MPA, 900 * MPA, 1500 * MPA):
        if rule == "neuber":
            f = lambda s, L=L: s * eps(s) - L * L / E  # noqa: E731
        else:
            f = lambda s, L=L: (  # noqa: E731
                s * s / (2 * E) + s / (1 + n) * (s / K) ** (1 / n) - L * L / (2 * E)
            )
        hand = brentq(f, 1.0, L, xtol=1e-9, rtol=1e-15)
        ours = local_stress(np.array([L, -L]), E, K, n, rule)
        assert ours[0] == pytest.approx(hand, rel=1e-12)
        assert ours[1] == pytest.approx(-hand, rel=1e-12)


# --- FKM non-linear worked examples and a long random sequence ------------------------------
EXAMPLE_271 = dict(
    R_m=600,
    R_z=250,
    P_A=7.2e-5,
    P_L=2.5,
    c=1.4,
    A_sigma=339.4,
    A_ref=500,
    G=2 / 15,
    K_p=3.5,
    s_L=10,
)
LOADS_271 = [100, -200, 100, -250, 200, 0, 200, -200]
EXAMPLE_272 = dict(
    R_m=1251, R_z=200, P_A=7.2e-5, P_L=50, c=1.0, A_sigma=4.71, A_ref=500, G=2 / 0.5, K_p=3.5
)
LOADS_272 = 1266.25 * np.array(
    [
        0.3,
        -0.3,
        0.5,
        -0.5,
        0.6,
        -0.6,
        0.3,
        -0.3,
        0.7,
        -0.7,
        0.2,
        -0.2,
        0.6,
        -0.6,
        0.8,
        -0.8,
        0.8,
        -0.8,
    ]
)


def _pylife_fkm(params: dict, loads) -> dict:
    from pylife.strength.fkm_nonlinear.assessment_nonlinear_standard import (
        perform_fkm_nonlinear_assessment,
    )

    ap = pd.Series(
        {"MatGroupFKM": "Steel", "FinishingFKM": "none", "x_Einsatz": 1, "r": 1, **params}
    )
    return perform_fkm_nonlinear_assessment(
        ap, pd.Series(np.asarray(loads, float)), calculate_P_RAM=True, calculate_P_RAJ=False
    )


def test_fkm_nonlinear_example_2_7_1_p_ram():
    ours = fkm_nonlinear.assess(LOADS_271, **EXAMPLE_271)
    ref = _pylife_fkm(EXAMPLE_271, LOADS_271)
    assert ours.life_cycles == pytest.approx(13935, rel=0.01)
    assert ours.life_cycles == pytest.approx(float(ref["P_RAM_lifetime_n_cycles"]), rel=0.01)
    assert ours.life_sequences == pytest.approx(3483, rel=0.01)
    assert not ours.infinite and not bool(ref["P_RAM_is_life_infinite"])
    # the component curve of the guideline's example (pyLife's test values)
    assert ours.curve.K_prime == pytest.approx(1184.470952, rel=1e-6)
    assert ours.curve.P_RAM_Z == pytest.approx(432.9077, rel=1e-4)
    assert ours.curve.P_RAM_D == pytest.approx(149.3838, rel=1e-4)


def test_fkm_nonlinear_example_2_7_1_p_raj():
    """P_RAJ (Seeger-Beste rule, crack-opening memory, falling fatigue limit) against pyLife's
    life (54,868 in its tests) and its damage parameter per hysteresis."""
    from pylife.strength.fkm_nonlinear.assessment_nonlinear_standard import (
        perform_fkm_nonlinear_assessment,
    )

    from stages.fatigue import p_raj

    ours = fkm_nonlinear.assess(LOADS_271, **EXAMPLE_271, parameter="p-raj")
    ap = pd.Series(
        {"MatGroupFKM": "Steel", "FinishingFKM": "none", "x_Einsatz": 1, "r": 1, **EXAMPLE_271}
    )
    ref = perform_fkm_nonlinear_assessment(
        ap, pd.Series(np.asarray(LOADS_271, float)), calculate_P_RAM=False, calculate_P_RAJ=True
    )
    assert ours.life_cycles == pytest.approx(54868, rel=0.01)
    assert ours.life_cycles == pytest.approx(float(ref["P_RAJ_lifetime_n_cycles"]), rel=0.01)
    assert not ours.infinite and not bool(ref["P_RAJ_is_life_infinite"])
    c = ours.curve
    assert c.P_RAJ_Z == pytest.approx(float(ref["assessment_parameters"]["P_RAJ_Z"]), rel=1e-9)
    assert c.P_RAJ_D_0 == pytest.approx(float(ref["assessment_parameters"]["P_RAJ_D_0"]), rel=1e-9)
    P, _, _ = p_raj.sequence_damage(
        ours.records, c.E, c.K_prime, c.n_prime, c.M, c.S_F, c.P_RAJ_Z, c.P_RAJ_D_0, c.d,
        c.a_0, c.a_end, c.dJ_th,
    )  # fmt: skip
    coll = ref["P_RAJ_damage_parameter"].collective
    # pyLife's Seeger-Beste Newton stops at 1e-4 (MPa): P_RAJ agree to ~1e-4 relative
    np.testing.assert_allclose(P, coll["P_RAJ"].to_numpy(), rtol=1e-3, atol=1e-6)


def test_fkm_nonlinear_example_2_7_2_p_ram():
    ours = fkm_nonlinear.assess(LOADS_272, **EXAMPLE_272)
    ref = _pylife_fkm(EXAMPLE_272, LOADS_272)
    assert ours.life_cycles == pytest.approx(624.65, rel=0.01)
    assert ours.life_cycles == pytest.approx(float(ref["P_RAM_lifetime_n_cycles"]), rel=0.01)


def test_fkm_nonlinear_infinite_life_of_a_low_load():
    params = dict(EXAMPLE_271, R_m=1000, R_z=50)
    assert fkm_nonlinear.assess(0.5 * np.array(LOADS_271), **params).infinite


def _random_history(n: int, seed: int, peak: float) -> np.ndarray:
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.normal(0.0, 1.0, n))
    x -= x.mean()
    return peak * x / np.abs(x).max()


def test_hcm_and_p_ram_against_pylife_on_a_long_random_sequence():
    """2000 samples, two HCM runs, extended Neuber: pyLife's detector without its load binning
    (exact notch solutions), its P_RAM and its damage calculator, against ours."""
    loads = _random_history(2000, 7, 400.0)
    curve = fkm_nonlinear.component_curve(600, P_A=7.2e-5, n_P=1.013, K_RP=0.8531)
    collective, ref = pylife_p_ram(loads, curve, 3.5, 600.0)
    samples = np.concatenate([[0.0], loads, loads])
    seg = np.concatenate([[0], np.zeros(loads.size, np.int64), np.ones(loads.size, np.int64)])
    d, hyst = run_sequence(samples, seg, 2, True, 1, curve.vector(0, 3.5), 1.0, True)
    assert hyst.shape[0] == len(collective)
    n2 = int((hyst[:, 5] == 1).sum())
    life = (1.0 + (1.0 - d[0]) / d[1]) * n2
    assert life == pytest.approx(float(ref.lifetime_n_cycles), rel=1e-6)
    np.testing.assert_allclose(
        np.sort(hyst[:, 0]), np.sort(collective["S_max"]), rtol=1e-6, atol=1e-5
    )  # MPa; pyLife's Newton stops at 1e-4
    np.testing.assert_allclose(
        np.sort(hyst[:, 3]), np.sort(collective["epsilon_min"]), rtol=1e-6, atol=1e-9
    )


# --- the mission's sequence of passes ---------------------------------------------------------
MP_SWT = np.array([210e9, 1650e6, 0.15, 1500e6, 0.46, -0.087, -0.58, 1, 1, -0.3, -0.2, 0, 0, 0.0])


def test_compressed_mission_equals_literal_repetition():
    """Blocks of n passes as pass 1 + (n - 1) x pass 2, rounds as round 1 + (R - 1) x round 2:
    the steady mission damage equals that of the literally repeated passes."""
    rng = np.random.default_rng(1)
    ev = {e: rng.normal(0, 300e6, rng.integers(5, 40)) + rng.normal(0, 100e6) for e in "abc"}
    counts = {"a": 6, "b": 9, "c": 3}
    plan = mission_plan(list("abc"), counts)
    assert plan.rounds == 3
    xs, segs = [np.zeros(1)], [np.zeros(1, np.int64)]
    for m in range(3):
        for _ in range(plan.rounds):
            for e in "abc":
                for _ in range(counts[e] // plan.rounds):
                    xs.append(ev[e])
                    segs.append(np.full(ev[e].size, m))
    xs.append(ev["a"])
    segs.append(np.full(ev["a"].size, 3))
    literal, _ = run_sequence(
        np.concatenate(xs), np.concatenate(segs), 4, False, SWT, MP_SWT, 1.0, False
    )
    xs, segs = [np.zeros(1)], [np.zeros(1, np.int64)]
    for k, e in enumerate(plan.seg_event):
        xs.append(ev[plan.order[e]])
        segs.append(np.full(ev[plan.order[e]].size, k))
    comp, _ = run_sequence(
        np.concatenate(xs),
        np.concatenate(segs),
        plan.seg_event.size,
        False,
        SWT,
        MP_SWT,
        1.0,
        False,
    )
    assert literal[1] == pytest.approx(literal[2], rel=1e-12)  # missions repeat
    assert float(comp @ plan.weight) == pytest.approx(literal[1], rel=1e-12)


# --- hand solutions through the damage contract -------------------------------------------------
def _steel():
    d = load_strain_life(Params.load(PACKAGE_DATA / "materials.toml"), "steel")
    return d


def _hand_neuber(L, d):
    """Local stress for elastic notch stress L on the cyclic curve (Neuber, primary)."""
    eps = lambda s: s / d.E + (s / d.K_prime) ** (1 / d.n_prime)  # noqa: E731
    return brentq(lambda s: s * eps(s) - L * L / d.E, 1.0, L, xtol=1e-12, rtol=1e-15), eps


def _hand_branch(dL, d):
    """(delta_sigma, delta_eps) of a Masing branch for the elastic range dL (Neuber)."""
    deps = lambda ds: ds / d.E + 2 * (ds / (2 * d.K_prime)) ** (1 / d.n_prime)  # noqa: E731
    ds = brentq(lambda ds: ds * deps(ds) - dL * dL / d.E, 1.0, dL, xtol=1e-12, rtol=1e-15)
    return ds, deps(ds)


def _hand_swt_life(smax, ea, d):
    """N from sigma_max eps_a = sigma_f'^2 / E (2N)^2b + sigma_f' eps_f' (2N)^(b+c)."""

    def f(y):
        return (
            d.sigma_f_prime**2 / d.E * math.exp(2 * d.b * y)
            + d.sigma_f_prime * d.epsilon_f_prime * math.exp((d.b + d.c) * y)
            - smax * ea
        )

    return 0.5 * math.exp(brentq(f, -5.0, 200.0, xtol=1e-14, rtol=1e-15))


def _run_damage(tmp_path, values, *extra):
    sig = tmp_path / "s.csv"
    sig.write_text("stress\n" + "".join(f"{v!r}\n" for v in values))
    out = tmp_path / "d.json"
    assert (
        main(
            [
                "--quiet",
                "damage",
                "--signal",
                f"{sig}:stress",
                "--material",
                "steel",
                "--method",
                "strain-life",
                "--parameter",
                "swt",
                *extra,
                "--out",
                str(out),
            ]
        )
        == 0
    )
    return json.loads(out.read_text())


def test_constant_amplitude_equals_neuber_masing_swt_by_hand(tmp_path):
    d = _steel()
    S, n = 600 * MPA, 50
    res = _run_damage(tmp_path, [0.0] + [S, -S] * n)
    # hand: the loop tip on the cyclic curve, its range on the doubled curve (Masing)
    s1, eps = _hand_neuber(S, d)
    ds, de = _hand_branch(2 * S, d)
    assert ds == pytest.approx(2 * s1, rel=1e-12)  # Masing: the loop is symmetric
    # the surface factor K_R divides P_SWT = sqrt(sigma_max eps_a E); D_M = 1 (strain-life)
    N = _hand_swt_life(s1 * de / 2 / d.surface_factor**2, 1.0, d)
    damage = n / N / d.allowable_damage_sum
    assert res["damage"] == pytest.approx(damage, rel=1e-6)
    assert res["life"] == pytest.approx(1 / damage, rel=1e-6)
    assert res["hystereses_per_pass"] == n


def test_damage_p_raj_of_a_signal_against_pylife(tmp_path):
    """``durability damage --parameter p-raj --notch-rule seeger-beste``: the life in passes
    (1 / (damage D_M)) is pyLife's P_RAJ life in repetitions of the sequence, without the
    statistics (P_A 50 %, P_L 50 %), n_P = 1 and the material's surface factor as K_R,P."""
    from pylife.strength.fkm_nonlinear.assessment_nonlinear_standard import (
        perform_fkm_nonlinear_assessment,
    )

    loads = 3.0 * np.array(LOADS_271, float)  # MPa
    res = _run_damage(
        tmp_path, list(loads * MPA), "--parameter", "p-raj", "--notch-rule", "seeger-beste",
        "--k-p", "3.5",
    )  # fmt: skip
    d = _steel()
    ap = pd.Series(
        {
            "MatGroupFKM": "Steel", "FinishingFKM": "none", "R_m": 1000.0, "K_RP":
            d.surface_factor, "P_A": 0.5, "P_L": 50, "c": 1.0, "A_sigma": 500.0, "A_ref": 500.0,
            "G": 0.0, "K_p": 3.5, "x_Einsatz": 1, "r": 1,
        }
    )  # fmt: skip
    ref = perform_fkm_nonlinear_assessment(
        ap, pd.Series(loads), calculate_P_RAM=False, calculate_P_RAJ=True
    )
    life = 1.0 / (res["damage"] * res["allowable_damage_sum"])
    assert life == pytest.approx(float(ref["P_RAJ_lifetime_n_times_load_sequence"]), rel=0.01)


def test_mission_p_raj_equals_the_signal_route_for_one_event():
    """The mission route's P_RAJ (rounds of passes, per channel) of a one-event mission is its
    passes times the signal route's damage per pass (the same two guideline runs)."""
    from stages.fatigue.strain_life import mission_damage, signal_damage, strain_life_model

    fat = _fatigue_steel()
    model = strain_life_model(_steel(), fat, "p-raj", "seeger-beste", 3.5)
    base = 3.0 * MPA * np.array(LOADS_271, float)
    chans = [base, 0.8 * base, 1.2 * base]
    tp = (np.concatenate(chans), np.array([0, 8, 16, 24]))
    total, per_pass, _ = mission_damage({"a": tp}, {"a": 50.0}, ["a"], model, np.ones(3))
    for c, x in enumerate(chans):
        d, _, _ = signal_damage(x, model)
        assert total[c] == pytest.approx(50.0 * d, rel=1e-9)
        assert per_pass["a"][c] == pytest.approx(d, rel=1e-9)
    assert total[2] > total[0] > total[1] > 0.0


def _fatigue_steel():
    from models.config.materials import load_fatigue

    return load_fatigue(Params.load(PACKAGE_DATA / "materials.toml"), "steel")


def test_two_blocks_equal_neuber_masing_swt_by_hand(tmp_path):
    d = _steel()
    S1, n1, S2, n2 = 700 * MPA, 20, 250 * MPA, 300
    res = _run_damage(tmp_path, [0.0] + [S1, -S1] * n1 + [S2, -S2] * n2)
    s1, _ = _hand_neuber(S1, d)
    ds1, de1 = _hand_branch(2 * S1, d)
    e1 = s1 / d.E + (s1 / d.K_prime) ** (1 / d.n_prime)
    N1 = _hand_swt_life(s1 * de1 / 2 / d.surface_factor**2, 1.0, d)
    # the small loops hang on the rising branch from the big loop's bottom (-s1, -e1)
    dsu, deu = _hand_branch(S1 + S2, d)
    top_s = -s1 + dsu
    ds2, de2 = _hand_branch(2 * S2, d)
    N2 = _hand_swt_life(top_s * de2 / 2 / d.surface_factor**2, 1.0, d)
    damage = n1 / N1 + n2 / N2
    assert e1 > 0 and top_s > 0
    assert res["damage"] == pytest.approx(damage, rel=1e-6)
    assert res["hystereses_per_pass"] == n1 + n2


@pytest.mark.parametrize(
    "argv, field",
    [
        (["--cycles", "{c}", "--method", "strain-life"], "--method"),
        (["--signal", "{s}:nothere", "--method", "strain-life"], "column"),
        (["--signal", "{s}:stress", "--method", "strain-life", "--k-p", "0.5"], "--k-p"),
    ],
)
def test_damage_strain_life_bad_input_exits_2(tmp_path, capsys, argv, field):
    sig = tmp_path / "s.csv"
    sig.write_text("stress\n0\n1e8\n-1e8\n")
    cyc = tmp_path / "c.csv"
    cyc.write_text("range,mean,count\n1e8,0,1\n")
    out = tmp_path / "d.json"
    args = [a.format(s=sig, c=cyc) for a in argv]
    assert main(["--quiet", "damage", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0]
    assert not out.exists()


# --- materials ------------------------------------------------------------------------------
def test_strain_life_table_and_its_estimate_from_R_m(tmp_path):
    d = _steel()
    assert (d.K_prime, d.n_prime, d.sigma_f_prime) == (1650 * MPA, 0.15, 1500 * MPA)
    est = uniform_material_law(1000 * MPA, 210e9, 0.816)
    psi = 1.375 - 125 * 1000 / 210000
    assert est.epsilon_f_prime == pytest.approx(0.59 * psi, rel=1e-12)
    assert d.epsilon_f_prime == pytest.approx(est.epsilon_f_prime, abs=1e-4)
    for f in ("K_prime", "sigma_f_prime", "b", "c", "n_prime"):
        assert getattr(d, f) == pytest.approx(getattr(est, f), rel=1e-12)
    # without the table: estimated, and said so
    text = (PACKAGE_DATA / "materials.toml").read_text()
    cut = text[: text.index("[steel.strain_life]")]
    path = tmp_path / "m.toml"
    path.write_text(cut)
    got = load_strain_life(Params.load(path), "steel")
    assert "uniform material law" in got.estimated and got.K_prime == pytest.approx(1650 * MPA)
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("b = { value = -0.087", "b = { value = 0.087"))
    with pytest.raises(InputError, match="strain_life.b"):
        load_strain_life(Params.load(bad), "steel")


# --- support factor and stress gradient --------------------------------------------------------
def test_fkm_support_factor_is_continuous_and_one_without_gradient():
    g = np.array([0.0, 0.1e3 - 1e-9, 0.1e3 + 1e-9, 1e3 - 1e-9, 1e3 + 1e-9])
    n = fkm_support_factor(g, 1000 * MPA, 0.5, 2700 * MPA)
    assert n[0] == 1.0
    assert n[1] == pytest.approx(n[2], rel=1e-9) and n[3] == pytest.approx(n[4], rel=1e-9)
    assert n[4] == pytest.approx(1 + 10 ** -(0.5 + 1000 / 2700), rel=1e-9)


def test_related_gradient_of_a_linear_field_on_a_box():

    nodes, elements = box_tet10(0.2, 0.1, 0.05, 4, 2, 2)
    tris = surface_triangles(elements)
    # uniaxial sigma_xx = s0 (1 + z / h): quadratic Tet10 fields reproduce it exactly
    s0, h = 100 * MPA, 0.02
    stress = np.zeros((nodes.shape[0], 6))
    stress[:, 0] = s0 * (1 + nodes[:, 2] / h)
    grad = nodal_gradient(nodes, elements, stress[:, 0])
    np.testing.assert_allclose(grad[:, 2], s0 / h, rtol=1e-9)
    np.testing.assert_allclose(grad[:, :2], 0.0, atol=1e-6 * s0 / h)
    top = np.flatnonzero(
        np.isclose(nodes[:, 2], 0.05)
        & (nodes[:, 0] > 0.01)
        & (nodes[:, 0] < 0.19)
        & (nodes[:, 1] > 0.01)
        & (nodes[:, 1] < 0.09)
    )
    G, vm = related_gradient(nodes, elements, tris, stress, top)
    np.testing.assert_allclose(vm, s0 * (1 + 0.05 / h), rtol=1e-12)
    np.testing.assert_allclose(G, (s0 / h) / (s0 * (1 + 0.05 / h)), rtol=1e-9)


# --- the fatigue command: both routes, provenance refusals ------------------------------------
def _tiny_chain(d, *, stress_flex=None, models=("fvm", "fvm")):
    """Hand-made artifacts of two events on a small beam: flex, sims' provenance, stress
    turning points (CSR) and rainflow cycles of each surface node."""
    from pipeline.artifacts import provenance, write_npz

    flex = beam_mesh_artifact(0.2, 0.04, 0.03, 3, 1, 1, element_type="tet10")
    write_npz(d / "flex.npz", flex, provenance("test", {}, {}))
    other = dict(flex, volume=np.array(1.0))
    write_npz(d / "other-flex.npz", other, provenance("test", {}, {}))
    surf = flex["surface_nodes"]
    n = surf.size
    rng = np.random.default_rng(5)
    for (event, amp), model in zip((("kerb", 300e6), ("pothole", 600e6)), models):
        write_npz(
            d / f"sim-{event}.npz",
            {"time": np.zeros(2)},
            provenance("simulate", {"model": model, "event": event}, {}),
        )
        peaks = amp * rng.uniform(0.2, 1.0, n)
        tp = np.stack([np.zeros(n), peaks, -0.5 * peaks, 0.1 * peaks], axis=1).ravel()
        offsets = np.arange(n + 1, dtype=np.int64) * 4
        write_npz(
            d / f"stress-{event}.npz",
            {"turning_points": tp, "offsets": offsets, "event": np.array(event)},
            provenance(
                "stress", {}, {"flex": stress_flex or d / "flex.npz", "sim": d / f"sim-{event}.npz"}
            ),
        )
        write_npz(
            d / f"cycles-{event}.npz",
            {
                "range": 1.5 * peaks,
                "mean": 0.25 * peaks,
                "count": np.full(n, 0.5),
                "offsets": np.arange(n + 1, dtype=np.int64),
                "channel_node": surf,
                "channel_plane": np.zeros(n, np.int64),
                "max_abs_equivalent": peaks,
                "event": np.array(event),
                "duration": np.array(1.0),
                "equivalent": np.array("abs-max-principal"),
                "residue": np.array("half"),
            },
            provenance("rainflow", {}, {"stress": d / f"stress-{event}.npz"}),
        )
    mission = d / "mission.toml"
    mission.write_text(
        'description = "t"\ndistance = { value = 100, unit = "km", source = "t" }\n'
        '[events.kerb]\ncount = { value = 50, unit = "1", source = "t" }\n'
        '[events.pothole]\ncount = { value = 5, unit = "1", source = "t" }\n'
    )
    return [
        "--quiet",
        "fatigue",
        "--cycles",
        str(d / "cycles-kerb.npz"),
        str(d / "cycles-pothole.npz"),
        "--stress",
        str(d / "stress-kerb.npz"),
        str(d / "stress-pothole.npz"),
        "--flex",
        str(d / "flex.npz"),
        "--mission",
        str(mission),
        "--out",
        str(d / "out" / "dmg.npz"),
    ]


def test_fatigue_both_routes_on_a_small_chain(tmp_path):
    argv = _tiny_chain(tmp_path)
    assert main(argv) == 0
    text = (tmp_path / "out" / "dmg.summary.json").read_text()
    assert "Infinity" not in text and "NaN" not in text
    s = json.loads(text)
    assert s["method"]["name"] == "strain-life" and s["method"]["parameter"] == "swt"
    assert s["alternative"]["method"]["name"] == "stress-life"
    from pipeline.artifacts import read_npz

    a = read_npz(tmp_path / "out" / "dmg.npz")
    mission = 50 * a["damage.kerb"] + 5 * a["damage.pothole"]
    np.testing.assert_allclose(a["damage"], mission, rtol=1e-12)
    assert s["damage"] == pytest.approx(float(a["damage"].max()), rel=1e-12)
    assert s["min_static_safety"] == pytest.approx(750e6 / float(a["max_equivalent_stress"].max()))
    assert np.all(a["support_factor"] == 1.0)  # no --sim: no gradient
    assert main(argv[:-1] + [str(tmp_path / "out" / "s.npz"), "--method", "stress-life"]) == 0
    s2 = json.loads((tmp_path / "out" / "s.summary.json").read_text())
    assert s2["alternative"]["at_its_critical_node"]["damage"] == pytest.approx(s["damage"])


@pytest.mark.parametrize(
    "case, field", [("stress", "inputs.stress"), ("flex", "inputs.flex"), ("models", "inputs.sim")]
)
def test_fatigue_refuses_artifacts_of_other_inputs(tmp_path, capsys, case, field):
    kw = {
        "flex": {"stress_flex": tmp_path / "other-flex.npz"},
        "models": {"models": ("qvm", "fvm")},
    }.get(case, {})
    argv = _tiny_chain(tmp_path, **kw)
    if case == "stress":  # the kerb's stress recomputed after its cycles were counted
        from pipeline.artifacts import provenance, read_npz, write_npz

        a = read_npz(tmp_path / "stress-kerb.npz")
        a["turning_points"] = 2.0 * a["turning_points"]
        write_npz(tmp_path / "stress-kerb.npz", a, provenance("stress", {}, {}))
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and field in err[0]
    assert not (tmp_path / "out").exists()


def test_report_reads_the_convergence_table_or_says_it_is_missing(tmp_path):
    from pipeline.stage_artifacts.report_inputs import convergence_table
    from stages.report.durability import _convergence_section
    from stages.report.page import _section

    class Data:
        convergence = None

    assert "not present" in _section(_convergence_section(Data()), 2)
    path = tmp_path / "convergence.json"
    path.write_text(
        json.dumps(
            {
                "columns": ["mesh", "peak (MPa)"],
                "rows": [["coarse", 700], ["fine", 731]],
                "caption": "three meshes",
            }
        )
    )
    Data.convergence = convergence_table(path)
    html = _section(_convergence_section(Data()), 2)
    assert "<td>731</td>" in html and "three meshes" in html
    path.write_text(json.dumps({"columns": ["a", "b"], "rows": [["only one"]]}))
    with pytest.raises(InputError, match="columns, rows"):
        convergence_table(path)

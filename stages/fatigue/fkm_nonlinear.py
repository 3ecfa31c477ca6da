"""The FKM non-linear guideline's assessment with the damage parameters P_RAM and P_RAJ (FKM guideline
"Rechnerischer Festigkeitsnachweis unter expliziter Erfassung nichtlinearen
Werkstoffverformungsverhaltens", 1st ed. 2019, chapter 2): material data estimated from R_m, the
component P_RAM Woehler curve with its safety and support factors, the extended Neuber rule,
HCM counting over two runs of the load sequence and the life; for P_RAJ (2.8) the component
P_RAJ Woehler curve, the Seeger-Beste rule and the crack-opening damage of
:mod:`stages.fatigue.p_raj`.

Constants: ``models/strain_life_estimates.toml [fkm_nonlinear.steel]`` (R_m in MPa in the
fits). Every function takes and returns MPa, mm and the guideline's symbols, so that the
guideline's worked examples read directly; :func:`component_curve` is also what the pipeline's
``p-ram`` route uses (the mean curve, P_A = 0.5, at each node's support factor).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Phi^-1, the standard normal quantile, from scipy.special (scipy.stats takes 0.7 s to import)
from scipy.special import ndtri

import stages.fatigue.p_raj as p_raj
from models.config.params import PACKAGE_DATA, Params
from stages.fatigue.damage_parameter import N_MATERIAL, P_RAJ, P_RAM
from stages.fatigue.hcm import run_sequence
from stages.fatigue.notch import ro_strain, rule_code

ESTIMATES = PACKAGE_DATA / "strain_life_estimates.toml"
# beta of the guideline's failure probabilities P_A (FKM non-linear 2019, Table 2.3)
_BETA_TABLE = (
    (1e-7, 5.20),
    (1e-6, 4.75),
    (1e-5, 4.27),
    (7.2e-5, 3.8),
    (1e-3, 3.09),
    (2.3e-1, 0.739),
    (0.5, 0.0),
)


def constants(group: str = "steel") -> dict[str, float]:
    """The guideline's constants of a material group (steel: wrought steel)."""
    p = Params.load(ESTIMATES).section(f"fkm_nonlinear.{group}")
    out = {k: p.number(k) for k in p.keys() if k != "description" and k != "E"}
    out["E"] = p.quantity("E", "Pa") / 1e6
    return out


@dataclass(frozen=True)
class Curve:
    """Cyclic curve and component P_RAM Woehler curve, MPa."""

    E: float
    K_prime: float
    n_prime: float
    P_RAM_Z: float
    P_RAM_D: float
    d_1: float
    d_2: float
    M: float

    def vector(self, rule: int = 0, k_p: float = 0.0, scale: float = 1.0) -> np.ndarray:
        """The material vector of :mod:`stages.fatigue.damage_parameter` (stresses x
        ``scale``, e.g. 1e6 for Pa)."""
        mp = np.zeros(N_MATERIAL)
        mp[0], mp[1], mp[2] = self.E * scale, self.K_prime * scale, self.n_prime
        mp[3], mp[4], mp[5], mp[6] = 1.0, 1.0, -0.1, -0.5  # unused by P_RAM
        mp[7], mp[8], mp[9], mp[10] = self.P_RAM_Z * scale, self.P_RAM_D * scale, self.d_1, self.d_2
        mp[11], mp[12], mp[13] = self.M, rule, k_p
        return mp


def cyclic_K_prime(R_m: float, c: dict) -> float:
    """K' (MPa) from R_m (MPa): guideline eq. (2.5-13), Table 2.8."""
    return (
        c["a_sigma"]
        * R_m ** c["b_sigma"]
        / min(c["epsilon_grenz"], c["a_epsilon"] * R_m ** c["b_epsilon"]) ** c["n_prime"]
    )


def support_factor_bm(R_m: float, G, n_st: float = 1.0, c: dict | None = None):
    """Fracture-mechanics support factor n_bm from the related stress gradient G (1/mm, a
    number or an array), guideline eq. (2.5-33): n_bm = max(1, (5 + sqrt G) / (5 n_st + R_m /
    R_m,bm sqrt((7.5 + sqrt G) / (1 + 0.2 sqrt G))))."""
    c = c or constants()
    g = np.sqrt(np.maximum(np.asarray(G, dtype=float), 0.0))
    k = 5.0 * n_st + R_m / c["R_m_bm"] * np.sqrt((7.5 + g) / (1.0 + 0.2 * g))
    n = np.maximum(1.0, (5.0 + g) / k)
    return float(n) if n.ndim == 0 else n


def roughness_factor(R_m: float, R_z: float, c: dict | None = None) -> float:
    """K_R,P, guideline eq. (2.5-35), R_z in um."""
    c = c or constants()
    if R_z <= 1.0:
        return 1.0
    return (1.0 - c["a_RP"] * math.log10(R_z) * math.log10(2.0 * R_m / c["R_m_N_min"])) ** c["b_RP"]


def _safety_factor(P_A: float, exponent: float, least: float) -> float:
    """max(10^((0.8 beta - 2) exponent), least), beta = -Phi^-1(P_A); 1 for P_A = 0.5 (no
    statistical assessment): the guideline's material safety factors."""
    if math.isclose(P_A, 0.5):
        return 1.0
    beta = -float(ndtri(P_A))
    return max(10.0 ** ((0.8 * beta - 2.0) * exponent), least)


def gamma_M(P_A: float) -> float:
    """Material safety factor of P_RAM, guideline eq. (2.5-38): max(10^((0.8 beta - 2) 0.08),
    1.1), beta = -Phi^-1(P_A); 1 for P_A = 0.5 (no statistical assessment)."""
    return _safety_factor(P_A, 0.08, 1.1)


def component_curve(
    R_m: float, *, P_A: float = 0.5, n_P: float = 1.0, K_RP: float = 1.0, group: str = "steel"
) -> Curve:
    """Cyclic curve and component P_RAM Woehler curve from R_m (MPa), guideline 2.5.3-2.5.5."""
    c = constants(group)
    z, d = c["a_PZ_RAM"] * R_m ** c["b_PZ_RAM"], c["a_PD_RAM"] * R_m ** c["b_PD_RAM"]
    if not math.isclose(P_A, 0.5):
        z, d = z * c["f_2_5_percent"], d * c["f_2_5_percent"]
    f_ram = gamma_M(P_A) / (n_P * K_RP)
    return Curve(
        E=c["E"],
        K_prime=cyclic_K_prime(R_m, c),
        n_prime=c["n_prime"],
        P_RAM_Z=z / f_ram,
        P_RAM_D=d / f_ram,
        d_1=c["d_1"],
        d_2=c["d_2"],
        M=c["a_M"] * 1e-3 * R_m + c["b_M"],
    )


@dataclass(frozen=True)
class CurveRAJ:
    """Cyclic curve, component P_RAJ Woehler curve (N = (P_RAJ / P_RAJ,Z)^(1/d), P_RAJ,Z at
    N = 1) and the crack-opening constants, MPa and mm."""

    E: float
    K_prime: float
    n_prime: float
    P_RAJ_Z: float
    P_RAJ_D_0: float
    d: float
    M: float  # mean-stress sensitivity M_sigma (Table 2.14)
    S_F: float  # flow stress (R_p0.2 + R_m) / 2, eq. (2.8-64)
    a_0: float  # initial crack length, eq. (2.9-120)
    a_end: float  # technical crack length
    dJ_th: float  # Delta J_eff,th, eq. (2.9-118), MPa mm
    n_classes: int


def gamma_M_RAJ(P_A: float) -> float:
    """Material safety factor of P_RAJ, guideline eq. (2.8-38): max(10^((0.8 beta - 2) 0.155),
    1.2), beta = -Phi^-1(P_A); 1 for P_A = 0.5."""
    return _safety_factor(P_A, 0.155, 1.2)


def component_curve_raj(
    R_m: float, *, P_A: float = 0.5, n_P: float = 1.0, K_RP: float = 1.0, group: str = "steel"
) -> CurveRAJ:
    """Cyclic curve and component P_RAJ Woehler curve from R_m (MPa), guideline 2.8.5-2.8.6:
    P_RAJ,Z,WS = a R_m^b, P_RAJ,D,WS = a' R_m^b' (x f_2.5% unless P_A = 0.5, eqs. 2.8-20/21),
    f_RAJ = gamma_M / (n_P^2 K_R,P^2) (eq. 2.8-22), component values = material / f_RAJ
    (eqs. 2.8-23/24)."""
    c = constants(group)
    z = c["a_PZ_RAJ"] * R_m ** c["b_PZ_RAJ"]
    d0 = c["a_PD_RAJ"] * R_m ** c["b_PD_RAJ"]
    if not math.isclose(P_A, 0.5):
        z, d0 = z * c["f_2_5_percent_RAJ"], d0 * c["f_2_5_percent_RAJ"]
    f_raj = gamma_M_RAJ(P_A) / (n_P**2 * K_RP**2)
    K = cyclic_K_prime(R_m, c)
    z, d0 = z / f_raj, d0 / f_raj
    a_0, dJ = p_raj.crack_constants(c["E"], z, c["d_RAJ"], c["a_end_RAJ"])
    return CurveRAJ(
        E=c["E"],
        K_prime=K,
        n_prime=c["n_prime"],
        P_RAJ_Z=z,
        P_RAJ_D_0=d0,
        d=c["d_RAJ"],
        M=c["a_M"] * 1e-3 * R_m + c["b_M"],
        S_F=0.5 * (K * 0.002 ** c["n_prime"] + R_m),
        a_0=a_0,
        a_end=c["a_end_RAJ"],
        dJ_th=dJ,
        n_classes=int(c["n_classes_RAJ"]),
    )


def load_factor(loads: np.ndarray, P_A: float, P_L: float, s_L: float | None) -> float:
    """gamma_L, guideline 2.3: normal load distribution with standard deviation s_L (MPa),
    alpha_L = (0.7 beta - 2) s_L for P_L = 2.5 % (0.7 beta s_L for 50 %), gamma_L =
    (L_max + alpha_L) / L_max; without s_L the blanket 1.1 (P_L = 2.5 %) or 1.0 (50 %)."""
    if s_L is None:
        if math.isclose(P_L, 2.5):
            return 1.1
        if math.isclose(P_L, 50.0):
            return 1.0
        raise ValueError("P_L must be 2.5 or 50 (%) without s_L")
    beta = next((b for p, b in _BETA_TABLE if math.isclose(P_A, p)), None)
    if beta is None:
        raise ValueError(f"P_A must be one of {[p for p, _ in _BETA_TABLE]}")
    alpha = (0.7 * beta - 2.0) * s_L if math.isclose(P_L, 2.5) else 0.7 * beta * s_L
    l_max = float(np.max(np.abs(loads)))
    return (l_max + alpha) / l_max


def raj_life(
    rec: np.ndarray, curve: CurveRAJ, weights: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, float, float, bool]:
    """P_RAJ damage of the hystereses of two HCM runs (``rec``: hcm records in MPa, column 5
    the run 0 / 1) and the life, guideline 2.9.8-2.9.9. Returns (P_RAJ per hysteresis, damage
    per hysteresis, life in repetitions of the sequence, in hystereses, whether the second run's
    largest P_RAJ <= P_RAJ,D,0 (infinite life)). Where the running damage sum reaches 1 within
    the two runs, the life is the hystereses up to there (0 repetitions); otherwise x = 2 +
    (x - 2) of :func:`stages.fatigue.p_raj.repetitions_after_two_runs` repetitions of the
    second run's H_0 hystereses (eq. 2.9-141). ``weights`` (one per record): how many times
    each second-run hysteresis stands in one repetition (a compressed sequence of passes);
    then the running-sum check is skipped (the life is at least the two runs)."""
    c = curve
    P, dh, p_d = p_raj.sequence_damage(
        rec, c.E, c.K_prime, c.n_prime, c.M, c.S_F, c.P_RAJ_Z, c.P_RAJ_D_0, c.d, c.a_0,
        c.a_end, c.dJ_th,
    )  # fmt: skip
    run2 = rec[:, 5] == 1
    w = np.ones(rec.shape[0]) if weights is None else np.asarray(weights, dtype=float)
    n2 = float(w[run2].sum())
    infinite = bool(P[run2].max() <= c.P_RAJ_D_0) if run2.any() else True
    if infinite:
        return P, dh, math.inf, math.inf, True
    reached = int(np.searchsorted(np.cumsum(dh), 1.0))
    if weights is None and reached < rec.shape[0]:
        return P, dh, 0.0, float(reached), infinite
    s_big = float(np.abs(rec[:, :2]).max())  # eq. (2.9-125): the largest stress range
    ds = 2.0 * s_big
    p_max = float(
        p_raj.p_raj_value(ds, 2.0 * ro_strain(s_big, c.E, c.K_prime, c.n_prime), c.E, c.n_prime)
    )
    rest = p_raj.repetitions_after_two_runs(
        P[run2],
        float(p_d[-1]),
        P_Z=c.P_RAJ_Z,
        P_D0=c.P_RAJ_D_0,
        d=c.d,
        a_0=c.a_0,
        a_end=c.a_end,
        dJ_th=c.dJ_th,
        p_klass_max=p_max,
        n_classes=c.n_classes,
        weights=w[run2],
    )
    x = 2.0 + rest
    return P, dh, x, x * n2, infinite


@dataclass(frozen=True)
class Result:
    curve: Curve | CurveRAJ
    gamma_L: float
    n_P: float
    K_RP: float
    damage_first_run: float
    damage_second_run: float
    hystereses_second_run: int
    life_sequences: float  # repeats of the load sequence to crack initiation
    life_cycles: float  # hystereses to crack initiation
    infinite: bool  # the largest P_RAM (P_RAJ) of the second run <= P_RAM,D (P_RAJ,D,0)
    records: np.ndarray  # hystereses of both runs (stages.fatigue.hcm record layout)


def assess(
    loads,
    *,
    R_m: float,
    R_z: float,
    P_A: float,
    P_L: float,
    c: float,
    A_sigma: float,
    A_ref: float,
    G: float,
    K_p: float,
    s_L: float | None = None,
    group: str = "steel",
    parameter: str = "p-ram",
) -> Result:
    """The guideline's P_RAM (``parameter`` "p-ram", extended Neuber rule) or P_RAJ ("p-raj",
    Seeger-Beste rule, :func:`raj_life`) assessment of one point: ``loads`` the load sequence
    (N), ``c`` (MPa/N) the transfer to elastic notch stress, G (1/mm), areas mm^2, R_z um, R_m
    MPa.

    Two HCM runs over the sequence (the first from the unloaded state, the second carrying
    its memory, guideline 2.9.4); damage sums D_1, D_2 (closed hystereses 1/N, memory-3 half
    cycles 0.5/N); life x = 1 + (1 - D_1) / D_2 sequences (1 / D_2 + 1 when D_1 = 0), in
    hystereses x times those of the second run (or where the running sum first reaches 1)."""
    loads = np.asarray(loads, dtype=float)
    cst = constants(group)
    g_l = load_factor(loads, P_A, P_L, s_L)
    local = loads * g_l * c
    n_st = (A_ref / A_sigma) ** (1.0 / cst["k_st"])
    n_bm = support_factor_bm(R_m, G, n_st, cst)
    n_P = n_bm * n_st
    k_rp = roughness_factor(R_m, R_z, cst)
    samples = np.concatenate([[0.0], local, local])
    segment = np.concatenate([[0], np.zeros(local.size, np.int64), np.ones(local.size, np.int64)])
    if parameter == "p-raj":
        if not K_p > 1.0:
            raise ValueError(f"P_RAJ (Seeger-Beste rule) needs K_p > 1, got {K_p}")
        cr = component_curve_raj(R_m, P_A=P_A, n_P=n_P, K_RP=k_rp, group=group)
        mp = np.zeros(N_MATERIAL)
        mp[0], mp[1], mp[2] = cr.E, cr.K_prime, cr.n_prime
        mp[12], mp[13] = rule_code("seeger-beste"), K_p
        _, rec = run_sequence(samples, segment, 2, True, P_RAJ, mp, 1.0, True)
        _, dh, life_seq, life_cyc, infinite = raj_life(rec, cr)
        run2 = rec[:, 5] == 1
        return Result(
            curve=cr,
            gamma_L=g_l,
            n_P=n_P,
            K_RP=k_rp,
            damage_first_run=float(dh[~run2].sum()),
            damage_second_run=float(dh[run2].sum()),
            hystereses_second_run=int(run2.sum()),
            life_sequences=life_seq,
            life_cycles=life_cyc,
            infinite=infinite,
            records=rec,
        )
    if parameter != "p-ram":
        raise ValueError(
            f"FKM non-linear damage parameter must be p-ram or p-raj, got {parameter!r}"
        )
    curve = component_curve(R_m, P_A=P_A, n_P=n_P, K_RP=k_rp, group=group)
    _, rec = run_sequence(samples, segment, 2, True, P_RAM, curve.vector(0, K_p), 1.0, True)
    from stages.fatigue.damage_parameter import hysteresis_damage, parameter_value

    mp = curve.vector(0, K_p)
    d = np.array(
        [
            hysteresis_damage(P_RAM, r[0], r[1], r[2], r[3], r[4] == 0.0, mp, 1.0)
            * (1.0 if r[4] else 0.5)
            for r in rec
        ]
    )
    p = np.array(
        [parameter_value(P_RAM, r[0], r[1], r[2], r[3], r[4] == 0.0, mp, 1.0) for r in rec]
    )
    run2 = rec[:, 5] == 1
    d1, d2 = float(d[~run2].sum()), float(d[run2].sum())
    n2 = int(run2.sum())
    cum = np.cumsum(d)
    reached = int(np.searchsorted(cum, 1.0))
    if reached < rec.shape[0]:
        life_seq, life_cyc = 0.0, float(reached)
    else:
        x = 1.0 / d2 if d1 == 0.0 else (1.0 - d1) / d2
        life_seq = x + 1.0
        life_cyc = life_seq * n2
    infinite = bool(p[run2].max() <= curve.P_RAM_D) if n2 else True
    return Result(
        curve=curve,
        gamma_L=g_l,
        n_P=n_P,
        K_RP=k_rp,
        damage_first_run=d1,
        damage_second_run=d2,
        hystereses_second_run=n2,
        life_sequences=life_seq,
        life_cycles=life_cyc,
        infinite=infinite,
        records=rec,
    )

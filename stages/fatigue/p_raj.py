"""The FKM non-linear guideline's damage parameter P_RAJ (Vormwald's crack-opening, J-integral
based parameter; FKM guideline "Rechnerischer Festigkeitsnachweis unter expliziter Erfassung
nichtlinearen Werkstoffverformungsverhaltens", 1st ed. 2019, 2.8 and 2.9.7-2.9.9), compiled.

Unlike P_RAM, P_RAJ is not a function of one hysteresis: the crack-opening strain carries a
memory from hysteresis to hysteresis and the fatigue limit P_RAJ,D falls as the (short) crack
grows, i.e. with the damage sum. So the hystereses of the HCM count (Seeger-Beste notch rule,
:mod:`stages.fatigue.hcm` records) are taken in the order they close:

1. crack-opening stress (eqs. 2.8-63..65): S_open = S_max (A_0 + A_1 R + A_2 R^2 + A_3 R^3) for
   0 <= R < 1, S_max (A_0 + A_1 R) for R < 0, S_max otherwise; A_0 = 0.535 cos(pi/2 S_max / S_F)
   + A_m, A_1 = 0.344 S_max / S_F + A_m, A_3 = 2 A_0 + A_1 - 1, A_2 = 1 - A_0 - A_1 - A_3,
   A_m = 0.4 - M / 4 for S_m < 0 and 0.47 (1 - 1.5 M) (1 + R)^(1 + R + M) otherwise; the
   flow stress S_F = (R_p0.2 + R_m) / 2 with R_p0.2 = K' 0.002^n' (eq. 2.8-64); R = -1 and
   S_m = 0 for a memory-3 half cycle;
2. single-step opening strain eps_open,ein = eps_min + Delta eps_Masing(S_open - S_min)
   (eq. 2.9-99) and the opening strain with memory (2.9.8.1, cases 1-4 with the strain extremes
   eps_min,LF / eps_max,LF of the history, eqs. 2.9-100..102, 2.9-91/92; decay of the old
   opening strain exp(-15 / N), eq. 2.9-115);
3. the closure stress S_close from Delta eps_Masing(S_max - S_close) = eps_max - eps_open,
   Delta S_eff = S_max - S_close, Delta eps_eff = eps_max - eps_open (the full ranges when the
   crack is open over the whole hysteresis), eqs. 2.9-106..109;
4. P_RAJ = 1.24 Delta S_eff^2 / E + 1.02 / sqrt(n') Delta S_eff (Delta eps_eff - Delta S_eff / E)
   (eq. 2.9-110), N = (P_RAJ / P_RAJ,Z)^(1/d) above the current P_RAJ,D, no damage below
   (Fig. 2.18), 1/N per closed hysteresis and 0.5/N per memory-3 half cycle;
5. the fatigue limit after damage D (eqs. 2.9-116..121): P_RAJ,D = Delta J_eff,th / ([(a_end^(1-m)
   - a_0^(1-m)) D + a_0^(1-m)]^(1/(1-m)) + Delta J_eff,th / P_RAJ,D,0 - a_0), m = -1/d,
   Delta J_eff,th = E / 5e6 (MPa mm, E in MPa), a_0 = (a_end^(1-m) - (1-m) C P_RAJ,Z^m)^(1/(1-m)),
   C = 1e-5 (5e5)^m E^-m.

The life after the two HCM runs (eqs. 2.9-123..140) classes the second run's P_RAJ in 200
logarithmic classes from P_RAJ,klass,max (the parameter of the largest stress range, eq.
2.9-125) down to P_RAJ,D,e (the fatigue limit at a_end, eq. 2.9-123) and adds the repetitions
the sequence needs while the fatigue limit falls through each class j (from the one holding the
fatigue limit after run 2): x - 2 = sum_j (f(j+1) - f(j)) / sum_{i<=j} h_i / N_i, f(j) the damage
at which P_RAJ,D reaches the class centre P_RAJ,m,j (eq. 2.9-139).

Stresses in MPa, strains 1, lengths mm, as the guideline's worked examples read.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from stages.fatigue.notch import ro_strain


@numba.njit(cache=True, nogil=True)
def _masing_strain(ds, E, K, n):
    """Delta eps of a Masing branch for the stress range ``ds`` (MPa, signed)."""
    return 2.0 * ro_strain(0.5 * ds, E, K, n)


@numba.njit(cache=True, nogil=True)
def _masing_stress(de, E, K, n):
    """Delta sigma (MPa, signed) of a Masing branch for the strain range ``de``: Newton on the
    convex, increasing 2 eps_RO(x / 2) - |de| from x = E |de| (residual >= 0), so the iterates
    fall monotonically onto the root."""
    t = abs(de)
    if t == 0.0:
        return 0.0
    x = E * t
    for _ in range(200):
        h = 0.5 * x
        p = (h / K) ** (1.0 / n)
        g = x / E + 2.0 * p - t
        dg = 1.0 / E + p / (n * h)
        step = g / dg
        x -= step
        if abs(step) <= 1e-14 * x:
            break
    return x if de >= 0.0 else -x


@numba.njit(cache=True, nogil=True)
def opening_stress(smax, smin, zero_mean, M, S_F):
    """Crack-opening stress S_open (MPa) of a hysteresis, eqs. (2.8-63)-(2.8-65)."""
    if zero_mean:
        R, sm = -1.0, 0.0
    elif smax > 0.0:
        R, sm = smin / smax, 0.5 * (smax + smin)
    else:
        return smax  # R >= 1 or undefined: the crack opens at the upper stress
    if sm < 0.0:
        a_m = 0.4 - M / 4.0
    else:
        a_m = 0.47 * (1.0 - 1.5 * M) * (1.0 + R) ** (1.0 + R + M)
    a0 = 0.535 * math.cos(0.5 * math.pi * smax / S_F) + a_m
    a1 = 0.344 * smax / S_F + a_m
    a3 = 2.0 * a0 + a1 - 1.0
    a2 = 1.0 - a0 - a1 - a3
    if 0.0 <= R < 1.0:
        return smax * (a0 + a1 * R + a2 * R * R + a3 * R * R * R)
    if R < 0.0:
        return smax * (a0 + a1 * R)
    return smax


@numba.njit(cache=True, nogil=True)
def p_raj_value(ds, de, E, n):
    """P_RAJ (MPa) of the effective ranges ``ds`` (MPa) and ``de``, eq. (2.9-110)."""
    return 1.24 * ds * ds / E + 1.02 / math.sqrt(n) * ds * (de - ds / E)


@numba.njit(cache=True, nogil=True)
def fatigue_limit(D, P_D0, a_0, a_end, dJ_th, m):
    """P_RAJ,D (MPa) after the damage sum D, eq. (2.9-116)."""
    r = 1.0 - m
    a = ((a_end**r - a_0**r) * D + a_0**r) ** (1.0 / r)
    return dJ_th / (a + dJ_th / P_D0 - a_0)


@numba.njit(cache=True, nogil=True)
def sequence_damage(rec, E, K, n, M, S_F, P_Z, P_D0, d, a_0, a_end, dJ_th):
    """P_RAJ, damage and the fatigue limit after each hysteresis of ``rec`` (hcm records in the
    order they closed, MPa), with the crack-opening memory of 2.9.8.1, from the unloaded,
    undamaged state. Returns (P_RAJ (n,), damage (n,), P_RAJ,D after each (n,))."""
    nh = rec.shape[0]
    P = np.zeros(nh)
    Dh = np.zeros(nh)
    PD = np.zeros(nh)
    m = -1.0 / d
    eo_alt = 0.0  # opening strain of the history (2.9.7, item 2)
    emin_sp, emax_sp = 0.0, 0.0  # strain extremes the opening strain refers to
    D = 0.0
    p_d = P_D0
    for k in range(nh):
        smax, smin, emax, emin = rec[k, 0], rec[k, 1], rec[k, 2], rec[k, 3]
        closed = rec[k, 4] != 0.0
        emin_lf, emax_lf = rec[k, 8], rec[k, 9]
        s_open = opening_stress(smax, smin, not closed, M, S_F)
        eo_ein = emin + _masing_strain(s_open - smin, E, K, n)  # eq. (2.9-99)
        damaging = True
        if emax < eo_alt:  # case 1: the crack stays closed
            case = 1
            eo = eo_alt
            damaging = False
        elif emax_sp < emax_lf or emin_sp > emin_lf:  # case 2: new strain extremes
            case = 2
            eo = eo_ein
            emin_sp, emax_sp = emin_lf, emax_lf
        elif eo_ein >= eo_alt:  # case 3: the old opening strain governs, decaying
            case = 3
            eo = eo_alt
        else:  # case 4: large amplitudes reset it
            case = 4
            eo = eo_ein if 0.5 * (smax - smin) >= 0.4 * S_F else eo_alt
        if case != 2:  # eqs. (2.9-91), (2.9-92)
            emin_sp = min(emin_sp, emin)
            emax_sp = max(emax_sp, emax)
        if eo < emin:  # open over the whole hysteresis
            ds, de = smax - smin, emax - emin
        else:
            ds = _masing_stress(emax - eo, E, K, n)  # S_max - S_close
            de = emax - eo
        p = p_raj_value(ds, de, E, n) if damaging else 0.0
        N = (p / P_Z) ** (1.0 / d) if p > p_d else np.inf
        dh = 0.0 if N == np.inf else (1.0 if closed else 0.5) / N
        D += dh
        if case == 3:
            if eo >= emin and N != np.inf:  # eq. (2.9-115)
                eo_alt = eo_ein - (eo_ein - eo_alt) * math.exp(-15.0 / N)
        else:
            eo_alt = eo
        p_d = fatigue_limit(D, P_D0, a_0, a_end, dJ_th, m)
        P[k] = p
        Dh[k] = dh
        PD[k] = p_d
    return P, Dh, PD


def crack_constants(E: float, P_Z: float, d: float, a_end: float) -> tuple[float, float]:
    """(a_0 (mm), Delta J_eff,th (MPa mm)) of eqs. (2.9-117)-(2.9-121), E and P_Z in MPa."""
    m = -1.0 / d
    C = 1e-5 * (5e5) ** m * E ** (-m)
    a_0 = (a_end ** (1.0 - m) - (1.0 - m) * C * P_Z**m) ** (1.0 / (1.0 - m))
    return a_0, E / 5e6


def repetitions_after_two_runs(
    p_run2: np.ndarray,
    p_d_last: float,
    *,
    P_Z: float,
    P_D0: float,
    d: float,
    a_0: float,
    a_end: float,
    dJ_th: float,
    p_klass_max: float,
    n_classes: int,
    weights: np.ndarray | None = None,
) -> float:
    """x - 2 of eq. (2.9-138): repetitions of the sequence after the two HCM runs until the
    crack reaches a_end, from the second run's P_RAJ values ``p_run2`` (each counted
    ``weights`` times, default once) and the fatigue limit ``p_d_last`` after it (inf when no
    class ever damages)."""
    m = -1.0 / d
    l_star = dJ_th / P_D0 - a_0  # eq. (2.9-124)
    p_d_e = P_D0 * (a_0 + l_star) / (a_end + l_star)  # eq. (2.9-123)
    edges = np.geomspace(p_klass_max, p_d_e, n_classes + 1)  # eq. (2.9-126), descending
    mid = 0.5 * (edges[:-1] + edges[1:])  # eq. (2.9-131)
    asc = edges[::-1]
    # class i holds edges[i + 1] < P <= edges[i]; P <= P_RAJ,D,e is in no class
    w = np.ones(p_run2.size) if weights is None else np.asarray(weights, dtype=float)
    above = p_run2 > p_d_e
    cls = n_classes - np.searchsorted(asc, p_run2[above])
    inside = (cls >= 0) & (cls < n_classes)
    h = np.bincount(cls[inside], weights=w[above][inside], minlength=n_classes)
    q = int(n_classes - np.searchsorted(asc, p_d_last))

    # damage at which P_RAJ,D reaches each class centre, eq. (2.9-139)
    a_j = P_D0 / mid * (a_0 + l_star * (1.0 - mid / P_D0))
    f = (a_0 ** (1 - m) - a_j ** (1 - m)) / (a_0 ** (1 - m) - a_end ** (1 - m))
    # eq. (2.9-140): damage per repetition of the classes at and above class j (those above the
    # fatigue limit while it falls through class j)
    cum = np.cumsum(h / (mid / P_Z) ** (1.0 / d))
    j = np.arange(max(q, 0), n_classes - 1)
    if j.size == 0:
        return 0.0
    if np.any(cum[j] <= 0.0):
        return math.inf
    return float(np.sum((f[j + 1] - f[j]) / cum[j]))

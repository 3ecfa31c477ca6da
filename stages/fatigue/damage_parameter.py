"""Damage parameters of a closed local hysteresis and the cycles to failure they give, compiled.

A hysteresis is (sigma_max, sigma_min, eps_max, eps_min) at the notch (Pa, 1), with
sigma_a = (sigma_max - sigma_min) / 2, sigma_m = (sigma_max + sigma_min) / 2 and
eps_a = (eps_max - eps_min) / 2; a half cycle of the primary curve (HCM memory 3) has zero mean.

- ``swt`` (Smith, Watson & Topper 1970): P_SWT = sqrt(sigma_max eps_a E), no damage if
  sigma_max <= 0; life from the strain-life curve (Basquin 1910 + Coffin 1954 / Manson 1954):
  P_SWT^2 / E = sigma_f'^2 / E (2N)^(2b) + sigma_f' eps_f' (2N)^(b + c).
- ``morrow`` (Morrow 1968, mean-stress corrected elastic term):
  eps_a = (sigma_f' - sigma_m) / E (2N)^b + eps_f' (2N)^c.
- ``p-ram`` (FKM non-linear guideline 2019, 2.5.6, Bergmann's parameter):
  P_RAM = sqrt((sigma_a + k sigma_m) eps_a E), k = M (M + 2) for sigma_m >= 0 and
  M / 3 (M / 3 + 2) below, M the mean-stress sensitivity; no damage when the bracket is
  negative; life from the component P_RAM Woehler curve N = 1e3 (P_RAM / P_RAM,Z)^(1/d)
  with d = d_1 above P_RAM,Z and d_2 below it (continued below P_RAM,D as the guideline's
  damage sum does; whether P_RAM,max <= P_RAM,D is the infinite-life check).

The support factor (stress gradient, surface, see :mod:`stages.fatigue.support`) divides P_SWT
and P_RAM (the same as scaling their Woehler curves by it, as the guideline does with n_P K_R,P);
Morrow's strain-based relation takes none.

- ``p-raj`` (FKM non-linear guideline 2019, 2.8): its damage depends on the sequence of
  hystereses (crack-opening memory, a fatigue limit that falls with the damage), so it is not
  a function of one hysteresis: here it gives no damage, and :mod:`stages.fatigue.p_raj`
  evaluates the recorded hystereses in the order they closed.

Material vector ``mp`` (float64): E, K', n', sigma_f', eps_f', b, c, P_RAM,Z, P_RAM,D, d_1, d_2,
M (Pa where a stress), then the notch rule's code and K_p (0: classic Neuber), see
:mod:`stages.fatigue.notch`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

DAMAGE_PARAMETERS = ("swt", "p-ram", "morrow", "p-raj")
SWT, P_RAM, MORROW, P_RAJ = 0, 1, 2, 3
(E_, K_, N_, SF_, EF_, B_, C_, PZ_, PD_, D1_, D2_, M_, RULE_, KP_) = range(14)
N_MATERIAL = 14


@numba.njit(cache=True, nogil=True)
def _two_term_life(a1, p1, a2, p2, target):
    """2N with a1 (2N)^p1 + a2 (2N)^p2 = target (a > 0, p < 0): Newton in y = ln 2N on the
    convex, decreasing ln(sum) from the larger one-term root, where the residual is >= 0, so
    the iterates rise monotonically onto the root."""
    lt = math.log(target)
    y = max((lt - math.log(a1)) / p1, (lt - math.log(a2)) / p2)
    for _ in range(100):
        t1 = a1 * math.exp(p1 * y)
        t2 = a2 * math.exp(p2 * y)
        s = t1 + t2
        f = math.log(s) - lt
        df = (p1 * t1 + p2 * t2) / s
        step = f / df
        y -= step
        if abs(step) <= 1e-13 * max(1.0, abs(y)):
            break
    return math.exp(y)


@numba.njit(cache=True, nogil=True)
def parameter_value(code, smax, smin, emax, emin, zero_mean, mp, support):
    """The damage parameter of one hysteresis (Pa for SWT and P_RAM, after dividing by
    ``support``); Morrow: eps_a."""
    sa = 0.5 * (smax - smin)
    sm = 0.0 if zero_mean else 0.5 * (smax + smin)
    ea = 0.5 * (emax - emin)
    if ea <= 0.0:
        return 0.0
    E = mp[E_]
    if code == P_RAJ:
        return 0.0  # evaluated over the sequence, stages.fatigue.p_raj
    if code == SWT:
        if smax <= 0.0:
            return 0.0
        return math.sqrt(smax * ea * E) / support
    if code == P_RAM:
        m = mp[M_]
        k = m * (m + 2.0) if sm >= 0.0 else m / 3.0 * (m / 3.0 + 2.0)
        d = sa + k * sm
        if d <= 0.0:
            return 0.0
        return math.sqrt(d * ea * E) / support
    return ea


@numba.njit(cache=True, nogil=True)
def cycles_to_failure(code, value, sm, mp):
    """N for a parameter ``value`` (inf for no damage); ``sm`` the mean stress (Morrow)."""
    if value <= 0.0:
        return np.inf
    E = mp[E_]
    if code == SWT:
        sf, ef, b, c = mp[SF_], mp[EF_], mp[B_], mp[C_]
        return 0.5 * _two_term_life(sf * sf / E, 2.0 * b, sf * ef, b + c, value * value / E)
    if code == P_RAM:
        pz = mp[PZ_]
        d = mp[D1_] if value >= pz else mp[D2_]
        return 1e3 * (value / pz) ** (1.0 / d)
    sf, ef, b, c = mp[SF_], mp[EF_], mp[B_], mp[C_]
    if sm >= sf:
        return 0.5  # the mean stress alone reaches the fatigue strength coefficient
    return 0.5 * _two_term_life((sf - sm) / E, b, ef, c, value)


@numba.njit(cache=True, nogil=True)
def hysteresis_damage(code, smax, smin, emax, emin, zero_mean, mp, support):
    """1 / N of one hysteresis (the caller halves it for a half cycle)."""
    v = parameter_value(code, smax, smin, emax, emin, zero_mean, mp, support)
    sm = 0.0 if zero_mean else 0.5 * (smax + smin)
    n = cycles_to_failure(code, v, sm, mp)
    return 0.0 if n == np.inf else 1.0 / n


def parameter_code(name: str) -> int:
    if name not in DAMAGE_PARAMETERS:
        raise ValueError(f"damage parameter must be one of {DAMAGE_PARAMETERS}, got {name!r}")
    return DAMAGE_PARAMETERS.index(name)

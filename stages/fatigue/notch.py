"""Cyclic stress-strain curve and notch rules: from the linear-elastic notch stress to the local
elastic-plastic stress and strain, compiled with numba.

**Cyclic curve** (Ramberg & Osgood 1943, cyclic form): eps = sigma / E + (sigma / K')^(1/n'),
odd in sigma. **Masing** (Masing 1926): a hysteresis branch from a reversal point is the cyclic
curve doubled, delta_eps = 2 eps(delta_sigma / 2), so every rule below is written for the first
loading (the primary curve) and a branch is the same rule at half the range, doubled.

**Notch rules** for an elastic notch stress L (the FE stress, Pa), K' and E in Pa:

- ``neuber`` (Neuber 1961): sigma eps = L^2 / E. With a plastic notch factor K_p (limit-load
  ratio, FKM non-linear guideline 2019, 2.5.8, the "extended Neuber" rule of Seeger & Heuler
  1980): sigma eps = L K_p eps_RO(L / K_p), which tends to L^2 / E as K_p -> infinity (the
  classic rule, used when K_p is not known: ``k_p`` = 0 here).
- ``glinka`` (Molski & Glinka 1981, equivalent strain energy density):
  sigma^2 / (2E) + sigma / (1 + n') (sigma / K')^(1/n') = L^2 / (2E).
- ``seeger-beste`` (Seeger & Beste 1977, the rule of the guideline's P_RAJ route, FKM non-linear
  guideline 2019, eq. (2.8-42)): with x = sigma / L, u = pi/2 (1/x - 1) / (K_p - 1) and
  e* = eps_RO(L / K_p): eps_RO(sigma) = (2/u^2 ln(1/cos u) + x^2 - x) K_p e* / x; needs
  K_p > 1. Its root lies in L / K_p < sigma <= L (the residual is >= 0 at sigma = L and tends
  to -inf at L / K_p, where u -> pi/2); it is found by bisection on that bracket.

Neuber and Glinka are solved by Newton's method from sigma = |L|, where the (convex,
increasing) residual is non-negative: the iterates fall monotonically onto the root, to a
relative 1e-14; the strain of the root comes with it (:func:`notch_point`).
"""

from __future__ import annotations

import math

import numba
import numpy as np

NOTCH_RULES = ("neuber", "glinka", "seeger-beste")
_NEUBER, _GLINKA, _SEEGER_BESTE = 0, 1, 2


@numba.njit(cache=True, nogil=True)
def ro_strain(sigma, E, K, n):
    """Strain of the cyclic Ramberg-Osgood curve at stress ``sigma`` (Pa): odd in sigma."""
    a = abs(sigma)
    e = a / E + (a / K) ** (1.0 / n)
    return e if sigma >= 0.0 else -e


@numba.njit(cache=True, nogil=True)
def _seeger_beste(a, E, K, n, k_p):
    """sigma > 0 of the Seeger-Beste rule for the elastic notch stress a > 0 (Pa)."""
    e_star = ro_strain(a / k_p, E, K, n)
    lo, hi = a / k_p, a
    for _ in range(200):
        s = 0.5 * (lo + hi)
        x = s / a
        u = 0.5 * math.pi * (1.0 / x - 1.0) / (k_p - 1.0)
        # 2/u^2 ln(1/cos u) -> 1 for u -> 0 (the elastic limit)
        w = 1.0 + u * u / 6.0 if u < 1e-4 else -2.0 / (u * u) * math.log(math.cos(u))
        g = ro_strain(s, E, K, n) - (w + x * x - x) * k_p * e_star / x
        if g > 0.0:
            hi = s
        else:
            lo = s
        if hi - lo <= 1e-15 * hi:
            break
    return 0.5 * (lo + hi)


@numba.njit(cache=True, nogil=True)
def notch_point(load, E, K, n, rule, k_p):
    """(local stress, local strain) on the primary curve for the elastic notch stress ``load``
    (Pa), both with the sign of ``load``; ``rule`` 0 Neuber, 1 Glinka, 2 Seeger-Beste; ``k_p``
    > 1 the plastic notch factor of the extended Neuber rule (0: classic) and of Seeger-Beste
    (required). The strain is :func:`ro_strain` of the stress to rounding: Newton's plastic
    term (sigma / K')^(1/n') of the last iterate, carried over the last (converged) step to
    first order, so the curve is not evaluated again."""
    a = abs(load)
    if a == 0.0:
        return 0.0, 0.0
    if rule == _SEEGER_BESTE:
        s = _seeger_beste(a, E, K, n, k_p)
        e = ro_strain(s, E, K, n)
        return (s, e) if load >= 0.0 else (-s, -e)
    inv_n = 1.0 / n
    if rule == _NEUBER:
        if k_p > 0.0:
            rhs = a * k_p * (a / (k_p * E) + (a / (k_p * K)) ** inv_n)
        else:
            rhs = a * a / E
    else:
        rhs = a * a / (2.0 * E)
    s = a
    p = (s / K) ** inv_n
    for _ in range(200):
        if rule == _NEUBER:
            g = s * s / E + s * p - rhs
            dg = 2.0 * s / E + (1.0 + inv_n) * p
        else:
            g = s * s / (2.0 * E) + s * p / (1.0 + n) - rhs
            dg = s / E + p * (1.0 + inv_n) / (1.0 + n)
        step = g / dg
        s_next = s - step
        if abs(step) <= 1e-14 * s_next:
            # converged: the last step is below 1e-14 of the iterate, so the plastic term
            # follows it to first order, p (1 - step / s)^(1/n') = p (1 - step / (n' s)) up
            # to a remainder of 1/(2n'^2) (step / s)^2 < 1e-26 (below rounding)
            p = p * (1.0 - inv_n * step / s)
            s = s_next
            break
        s = s_next
        p = (s / K) ** inv_n
    e = s / E + p
    return (s, e) if load >= 0.0 else (-s, -e)


@numba.njit(cache=True, nogil=True)
def notch_stress(load, E, K, n, rule, k_p):
    """Local stress (Pa, with the sign of ``load``) on the primary curve for the elastic notch
    stress ``load`` (Pa): the stress of :func:`notch_point`."""
    return notch_point(load, E, K, n, rule, k_p)[0]


@numba.njit(cache=True, nogil=True)
def branch(delta_load, E, K, n, rule, k_p):
    """(delta_sigma, delta_eps) of a Masing branch for the elastic range ``delta_load`` (Pa,
    signed): twice the primary rule at half the range."""
    s, e = notch_point(0.5 * delta_load, E, K, n, rule, k_p)
    return 2.0 * s, 2.0 * e


def rule_code(rule: str) -> int:
    if rule not in NOTCH_RULES:
        raise ValueError(f"notch rule must be one of {NOTCH_RULES}, got {rule!r}")
    return NOTCH_RULES.index(rule)


def local_stress(
    load, E: float, K: float, n: float, rule: str = "neuber", k_p: float = 0.0
) -> np.ndarray:
    """Vectorised :func:`notch_stress`: local stress (Pa) on the primary curve for elastic notch
    stresses ``load`` (Pa)."""
    code = rule_code(rule)
    flat = np.asarray(load, dtype=float).ravel()
    out = np.array([notch_stress(x, E, K, n, code, k_p) for x in flat])
    return out.reshape(np.shape(load))

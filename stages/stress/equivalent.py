"""Equivalent stresses of a stress tensor (Pa), components in the order xx, yy, zz, yz, xz, xy.

Each criterion is a compiled loop over a channel's history (:func:`equivalent_rows`), used by
the recovery block by block and by :func:`equivalent_stress` for any array of tensors:

- ``signed-von-mises``: the von Mises stress sqrt(0.5 [(sxx-syy)^2 + (syy-szz)^2 + (szz-sxx)^2]
  + 3 (syz^2 + sxz^2 + sxy^2)) with a sign, from the hydrostatic stress (``sign="hydrostatic"``:
  sign of sxx + syy + szz) or from the principal stress of largest magnitude
  (``sign="abs-max-principal"``), so that tension and compression alternate in the history;
- ``abs-max-principal``: the principal stress of largest magnitude, with its sign;
- ``max-principal``: the largest principal stress;
- ``tresca``: the largest principal stress difference s1 - s3 (>= 0, unsigned).

Principal stresses in closed form (Smith, "Eigenvalues of a symmetric 3x3 matrix",
Comm. ACM 4(4), 1961): s = q + 2 p cos(phi + 2 pi j / 3), q = tr/3, p^2 = |A - qI|^2 / 6,
phi = acos(r) / 3, r = det((A - qI)/p) / 2. Accurate to round-off for distinct principal
stresses; a (near-)repeated pair, as any root of the invariants, keeps about sqrt(eps) ~ 1.5e-8
of the largest magnitude (tested against LAPACK), far below what fatigue can resolve.

cos(phi) and sin(phi) are computed without calls to acos and cos (which the compiler cannot
vectorise: there is no vector libm here) and without divisions (the slowest SIMD operation), as
the principal cube root of exp(3 i phi) by Newton steps (:func:`cos_sin_third_acos`). They
equal cos(acos(r)/3) and sin(acos(r)/3) to 2.4 units in the last place (tested against
long-double numpy), and sin(phi) keeps its full relative precision where phi is near 0 (where
sqrt(1 - cos^2) would lose it). Every criterion is then branch-free, so the recovery's loops over
time run in SIMD lanes.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from models.fe.stress_tensor import von_mises_scalar

EQUIVALENTS = ("abs-max-principal", "signed-von-mises", "max-principal", "tresca", "critical-plane")
SIGNS = ("hydrostatic", "abs-max-principal")
# integer codes of the compiled loop (critical-plane has no tensor reduction: code -1)
CODES = {
    ("signed-von-mises", "hydrostatic"): 0,
    ("signed-von-mises", "abs-max-principal"): 1,
    ("abs-max-principal", None): 2,
    ("max-principal", None): 3,
    ("tresca", None): 4,
}


def method_code(equivalent: str, sign: str = "hydrostatic") -> int:
    if equivalent not in EQUIVALENTS:
        raise ValueError(f"equivalent stress must be one of {EQUIVALENTS}, got {equivalent!r}")
    if equivalent == "critical-plane":
        return -1
    if equivalent == "signed-von-mises":
        if sign not in SIGNS:
            raise ValueError(f"sign must be one of {SIGNS}, got {sign!r}")
        return CODES[(equivalent, sign)]
    return CODES[(equivalent, None)]


SQRT3 = math.sqrt(3.0)
# acos(x) = sqrt(1 - x^2) h(x) on [0, 1] with h smooth (h(0) = pi/2, h(1) = 1); h as a degree-6
# polynomial (chosen: least-squares fit to acos(x) / sqrt(1 - x^2) at 4001 Chebyshev points,
# largest error 4e-6; only the first guess of the Newton steps, which square any error twice),
# highest power first
ACOS_H = (
    0.042751087602,
    -0.195832306057,
    0.421757410589,
    -0.618092869262,
    0.778213415959,
    -0.999586217828,
    1.570792350427,
)


@numba.njit(cache=True, inline="always", error_model="numpy")
def cos_sin_third_acos(r):
    """(cos(phi), sin(phi)) with phi = acos(r) / 3 in [0, pi/3], for r in [-1, 1].

    Branch-free and without divisions but one square root (the SIMD loop's slow operations):
    w = cos(phi) + i sin(phi) is the principal cube root of z = r + i sqrt(1 - r^2); a first
    guess phi0 from :data:`ACOS_H` and Taylor series of cos and sin (5e-7 on [0, pi/3]), then two
    Newton steps w <- (2 w + z / w^2) / 3 (error 1e-6 -> 1e-12 -> 1e-24), where
    z / w^2 = z conj(w^2) / |w|^4 and 1 / |w|^4 = 1 - d + d^2 with d = |w|^4 - 1 (|d| <= 2e-6, so
    the series' error d^3 is below round-off).
    """
    zi = math.sqrt((1.0 - r) * (1.0 + r))  # sin(3 phi) >= 0, accurate near r = +-1
    ax = abs(r)
    h = ACOS_H[0]
    for k in range(1, 7):
        h = h * ax + ACOS_H[k]
    t = zi * h
    theta = t if r >= 0.0 else math.pi - t
    f = theta * (1.0 / 3.0)
    f2 = f * f
    # (constants as products: a division by a constant stays a division without fast-math)
    a = 1.0 - f2 * (0.5 - f2 * (1.0 / 24.0 - f2 * (1.0 / 720.0 - f2 * (1.0 / 40320.0))))
    b = f * (
        1.0 - f2 * (1.0 / 6.0 - f2 * (1.0 / 120.0 - f2 * (1.0 / 5040.0 - f2 * (1.0 / 362880.0))))
    )
    for _ in range(2):
        u = a * a - b * b
        v = 2.0 * a * b
        m = a * a + b * b
        d = m * m - 1.0
        inv = 1.0 - d * (1.0 - d)
        a = (2.0 * a + (r * u + zi * v) * inv) * (1.0 / 3.0)
        b = (2.0 * b + (zi * u - r * v) * inv) * (1.0 / 3.0)
    return a, b


@numba.njit(cache=True, inline="always", error_model="numpy")
def invariants(xx, yy, zz, yz, xz, xy):
    """(q, p, r) of Smith's closed form: the mean stress q = tr/3, p = |A - qI| / sqrt(6) and
    r = det((A - qI) / p) / 2 in [-1, 1] (0 for a hydrostatic state, p = 0)."""
    p1 = yz * yz + xz * xz + xy * xy
    q = (xx + yy + zz) * (1.0 / 3.0)
    a, b, c = xx - q, yy - q, zz - q
    p2 = a * a + b * b + c * c + 2.0 * p1
    p = math.sqrt(p2 * (1.0 / 6.0))
    pp = p if p > 0.0 else 1.0
    det = a * (b * c - yz * yz) - xy * (xy * c - yz * xz) + xz * (xy * yz - b * xz)
    r = 0.5 * det / (pp * pp * pp)
    return q, p, min(1.0, max(-1.0, r))


@numba.njit(cache=True, inline="always", error_model="numpy")
def extremes_from_invariants(q, p, r):
    """(s1, s3): the largest and the smallest principal stress from :func:`invariants`."""
    cp, sp = cos_sin_third_acos(r)
    s1 = q + 2.0 * p * cp
    # cos(phi + 2 pi/3) = -cos(phi)/2 - sin(phi) sqrt(3)/2
    s3 = q - p * (cp + SQRT3 * sp)
    return (s1 if p > 0.0 else q), (s3 if p > 0.0 else q)


@numba.njit(cache=True, inline="always", error_model="numpy")
def equivalent_from_extremes(code, s1, s3, vm):
    """The equivalent stress of principal-stress method ``code`` (1 to 4) from the principal
    extremes and the von Mises stress (used by code 1 only)."""
    if code == 3:
        return s1
    if code == 4:
        return s1 - s3
    absmax = s1 if abs(s1) >= abs(s3) else s3
    if code == 2:
        return absmax
    return vm if absmax >= 0.0 else -vm


# contract: a * b + c as one fused multiply-add (one rounding instead of two; the cube root's
# polynomials and Newton steps are most of the loop: 4.7 -> 3.4 ns a sample). The invariants,
# whose r decides the near-repeated roots, keep the plain arithmetic.
@numba.njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def _extremes_loop(code, qpr, out):
    for t in range(out.shape[0]):
        s1, s3 = extremes_from_invariants(qpr[0, t], qpr[1, t], qpr[2, t])
        out[t] = equivalent_from_extremes(code, s1, s3, qpr[3, t])


@numba.njit(cache=True, nogil=True, error_model="numpy")
def equivalent_rows(code, rows, r, out, qpr):
    """Equivalent stress of method ``code`` (:data:`CODES`) of one channel into ``out``
    (n_t,): ``rows[r:r + 6]`` (6, n_t) are its tensor components against time; ``qpr``
    (4, >= n_t) scratch.

    Straight loops the compiler vectorises (SIMD lanes over time). The principal-stress methods
    run in two loops, the invariants (and von Mises) into ``qpr`` first, then the roots: two
    shorter loop bodies let the processor overlap consecutive iterations (one long dependent
    chain per sample left it waiting on latencies; 7.0 against 9.1 ns a sample measured).
    """
    xx, yy, zz, yz, xz, xy = (
        rows[r],
        rows[r + 1],
        rows[r + 2],
        rows[r + 3],
        rows[r + 4],
        rows[r + 5],
    )
    nt = out.shape[0]
    if code == 0:
        for t in range(nt):
            vm = von_mises_scalar(xx[t], yy[t], zz[t], yz[t], xz[t], xy[t])
            out[t] = vm if xx[t] + yy[t] + zz[t] >= 0.0 else -vm
        return
    for t in range(nt):
        q, p, rr = invariants(xx[t], yy[t], zz[t], yz[t], xz[t], xy[t])
        qpr[0, t] = q
        qpr[1, t] = p
        qpr[2, t] = rr
    if code == 1:
        for t in range(nt):
            qpr[3, t] = von_mises_scalar(xx[t], yy[t], zz[t], yz[t], xz[t], xy[t])
    # one compiled loop per method (the method a compile-time constant inside each)
    if code == 1:
        _extremes_loop(1, qpr, out)
    elif code == 2:
        _extremes_loop(2, qpr, out)
    elif code == 3:
        _extremes_loop(3, qpr, out)
    else:
        _extremes_loop(4, qpr, out)


def equivalent_stress(
    tensors: np.ndarray, equivalent: str, sign: str = "hydrostatic"
) -> np.ndarray:
    """Equivalent stress (Pa) of tensors (..., 6) in Voigt order xx, yy, zz, yz, xz, xy (the
    recovery's own compiled loops, so the values are the stage's to the last bit)."""
    code = method_code(equivalent, sign)
    if code < 0:
        raise ValueError("critical-plane is a set of normal stresses, not a tensor reduction")
    t = np.asarray(tensors, dtype=float)
    rows = np.ascontiguousarray(t.reshape(-1, 6).T)
    out = np.empty(rows.shape[1])
    equivalent_rows(code, rows, 0, out, np.empty((4, rows.shape[1])))
    return out.reshape(t.shape[:-1])


def normal_stress_coefficients(normals: np.ndarray) -> np.ndarray:
    """(..., 6) weights w with sigma_n = n.sigma.n = w . (xx, yy, zz, yz, xz, xy)."""
    n = np.asarray(normals, dtype=float)
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    return np.stack([x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y], axis=-1)

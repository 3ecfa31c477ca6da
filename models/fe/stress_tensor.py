"""Stress vectors in the project's order xx, yy, zz, yz, xz, xy (Pa): the von Mises stress.

One formula for every floor (the reduce stage's mode pictures, the stress stage's compiled
recovery, the static check): sigma_v = sqrt(((sxx - syy)^2 + (syy - szz)^2 + (szz - sxx)^2) / 2
+ 3 (syz^2 + sxz^2 + sxy^2)) (von Mises 1913; e.g. Dowling, *Mechanical Behavior of Materials*,
4th ed., eq. 7.35).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, inline="always", error_model="numpy")
def von_mises_scalar(xx, yy, zz, yz, xz, xy):
    """The von Mises stress of one stress state (Pa), for compiled loops."""
    return math.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2)
        + 3.0 * (yz * yz + xz * xz + xy * xy)
    )


def von_mises(stress: np.ndarray, axis: int = -1) -> np.ndarray:
    """The von Mises stress of stress vectors whose six components run along ``axis`` (Pa)."""
    xx, yy, zz, yz, xz, xy = np.moveaxis(np.asarray(stress), axis, 0)
    return np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3.0 * (yz**2 + xz**2 + xy**2)
    )


def tensors(stress: np.ndarray) -> np.ndarray:
    """(..., 6) stress vectors (xx, yy, zz, yz, xz, xy) -> (..., 3, 3) symmetric tensors."""
    s = np.asarray(stress, float)
    xx, yy, zz, yz, xz, xy = np.moveaxis(s, -1, 0)
    return np.stack(
        [np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1), np.stack([xz, yz, zz], -1)], -2
    )


def traction_residual(stress: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """|sigma n| / max |principal stress| at surface nodes (1): the traction left on a free
    surface, which the exact solution makes zero. A discretisation error measure of the surface
    stress (a few per cent on a converged fillet; tens of per cent where one element spans the
    notch). stress (n, 6) Pa, normals (n, 3) unit outward; 0 where the stress is zero."""
    t = tensors(stress)
    traction = np.linalg.norm(np.einsum("nij,nj->ni", t, normals), axis=1)
    peak = np.abs(np.linalg.eigvalsh(t)).max(axis=1)
    return np.divide(traction, peak, out=np.zeros_like(traction), where=peak > 0)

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
    return math.sqrt(0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2)
                     + 3.0 * (yz * yz + xz * xz + xy * xy))


def von_mises(stress: np.ndarray, axis: int = -1) -> np.ndarray:
    """The von Mises stress of stress vectors whose six components run along ``axis`` (Pa)."""
    xx, yy, zz, yz, xz, xy = np.moveaxis(np.asarray(stress), axis, 0)
    return np.sqrt(0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2)
                   + 3.0 * (yz ** 2 + xz ** 2 + xy ** 2))

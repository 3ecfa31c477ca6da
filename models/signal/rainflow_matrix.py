"""The rainflow matrix: cycle counts binned by range and mean, with edges that cover them. The
rainflow stage writes it per channel, the fatigue stage for the critical node over a mission."""

from __future__ import annotations

import numpy as np


def range_mean_histogram(
    cycle_range: np.ndarray,
    cycle_mean: np.ndarray,
    count: np.ndarray,
    range_edges: np.ndarray,
    mean_edges: np.ndarray,
) -> np.ndarray:
    """Rainflow matrix: cycle counts binned by range (rows) and mean (columns).

    Counts are summed (a half cycle adds 0.5); cycles outside the edges are left out, so pass
    edges that cover the data (e.g. from :func:`histogram_edges`).
    """
    hist, _, _ = np.histogram2d(
        cycle_range, cycle_mean, bins=(range_edges, mean_edges), weights=count
    )
    return hist


def histogram_edges(
    cycle_range: np.ndarray, cycle_mean: np.ndarray, bins: int
) -> tuple[np.ndarray, np.ndarray]:
    """Bin edges covering all cycles: ranges from 0, means symmetric to the data's extent."""
    rmax = float(cycle_range.max()) if cycle_range.size else 1.0
    mlo = float(cycle_mean.min()) if cycle_mean.size else -1.0
    mhi = float(cycle_mean.max()) if cycle_mean.size else 1.0
    rmax = rmax if rmax > 0 else 1.0
    if mhi <= mlo:
        mlo, mhi = mlo - 0.5 * rmax, mhi + 0.5 * rmax
    return (
        np.linspace(0.0, rmax * (1 + 1e-12), bins + 1),
        np.linspace(mlo, mhi + (mhi - mlo) * 1e-12, bins + 1),
    )

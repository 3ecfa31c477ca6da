"""A campaign's results as numbers and figures: the Pareto front, outputs against axes.

Pure computation on arrays (the campaign's machinery lives in ``pipeline/campaign``).
"""

from __future__ import annotations

from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402


def pareto_front(minimise: Sequence[float], maximise: Sequence[float]) -> np.ndarray:
    """Mask of the non-dominated points: no other point is at least as good in both objectives
    and strictly better in one (lower ``minimise``, higher ``maximise``). Points with a
    non-finite objective are never on the front (an infinite life: nothing damages; such a
    point dominates on life alone, so it is reported, not ranked). O(n^2), n = cases."""
    a = np.asarray(minimise, dtype=float)
    b = np.asarray(maximise, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    front = np.zeros(len(a), dtype=bool)
    for i in np.flatnonzero(ok):
        better_eq = ok & (a <= a[i]) & (b >= b[i])
        strictly = (a < a[i]) | (b > b[i])
        front[i] = not np.any(better_eq & strictly)
    return front


def _axes(xlabel: str, ylabel: str) -> tuple[Figure, plt.Axes]:
    fig, ax = plt.subplots(figsize=(5.2, 3.6), dpi=100)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def output_against_axis(
    x: Sequence[float], y: Sequence[float], xlabel: str, ylabel: str, log: bool = False
) -> Figure:
    """One output of every case against one axis (points; the other axes vary too)."""
    fig, ax = _axes(xlabel, ylabel)
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(y)
    ax.plot(x[ok], y[ok], "o", color="#3a78c2")
    if log and np.all(y[ok] > 0) and ok.any():
        ax.set_yscale("log")
    fig.tight_layout()
    return fig


def pareto_figure(
    mass: Sequence[float], life: Sequence[float], front: np.ndarray, xlabel: str, ylabel: str
) -> Figure:
    """Every case in (minimised, maximised) objectives, the Pareto front marked and joined."""
    fig, ax = _axes(xlabel, ylabel)
    m, y = np.asarray(mass, dtype=float), np.asarray(life, dtype=float)
    ax.plot(m[~front], y[~front], "o", color="#999999", label="dominated")
    order = np.argsort(m[front])
    ax.plot(m[front][order], y[front][order], "o-", color="#c23a3a", label="Pareto front")
    ok = np.isfinite(y) & (y > 0)
    if ok.any() and y[ok].max() / y[ok].min() > 20:
        ax.set_yscale("log")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig

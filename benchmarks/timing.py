"""The one timing helper of the benchmarks: best wall time of repeated calls (least disturbed by
the other jobs on a shared machine)."""

from __future__ import annotations

import time
from typing import Callable


def best(fn: Callable[[], object], repeat: int) -> float:
    """Shortest wall time (s) of ``repeat`` calls of ``fn``."""
    t_best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t_best = min(t_best, time.perf_counter() - t0)
    return t_best

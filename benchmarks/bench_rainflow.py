"""Rainflow counting speed: one signal of 1e6 samples against pyLife's four-point counter and
the `rainflow` package, on one core; then many channels on one thread against all threads.

Prints samples per second and the ratios measured in this run (the aim: at least 2x pyLife on
one core). pyLife is a benchmark-only peer (the ``bench`` extra); without it the numpy bound
(one vectorised pass: the sign of the slope) is the reference.
"""

from __future__ import annotations

import os

import numba
import numpy as np
from timing import best  # benchmarks/timing.py (scripts run from benchmarks/)

from stages.rainflow import count_cycles

N = 1_000_000


def main() -> None:
    rng = np.random.default_rng(2026)
    # white noise: the worst case, two reversals in three samples
    x = rng.standard_normal(N) * 100e6
    count_cycles(x[:1000])  # compile (or load the cache) outside the timing
    t_ours = best(lambda: count_cycles(x), 15)
    cyc = count_cycles(x)
    print(
        f"ours (numba, 1 core)      : {t_ours * 1e3:8.2f} ms  {N / t_ours / 1e6:7.1f} M samples/s"
        f"  ({cyc.range.size} cycle entries)"
    )
    t_bound = best(lambda: np.signbit(np.diff(x)), 15)
    print(
        f"numpy bound (one pass)    : {t_bound * 1e3:8.2f} ms  {N / t_bound / 1e6:7.1f} M samples/s"
        f"  ours/bound time = {t_ours / t_bound:.2f}"
    )
    try:
        from pylife.stress.rainflow import FourPointDetector, LoopValueRecorder

        def pylife_count():
            FourPointDetector(recorder=LoopValueRecorder()).process(x)

        t_pl = best(pylife_count, 5)
        print(
            f"pyLife FourPointDetector  : {t_pl * 1e3:8.2f} ms  {N / t_pl / 1e6:7.1f} M samples/s"
            f"  speed-up ours vs pyLife = {t_pl / t_ours:.2f}x (aim >= 2)"
        )
    except ImportError:
        print("pyLife not installed (pip install -e '.[bench]'): compared to the numpy bound only")
    import rainflow

    x_small = x[:100_000]
    t_rf = best(lambda: list(rainflow.extract_cycles(x_small)), 2) * (N / x_small.size)
    print(
        f"rainflow package (3.x)    : {t_rf * 1e3:8.2f} ms  {N / t_rf / 1e6:7.1f} M samples/s"
        f"  speed-up ours vs rainflow = {t_rf / t_ours:.1f}x (timed on 1e5, scaled)"
    )

    # many channels (surface nodes): one thread against all threads, interleaved (one run of
    # each in turn, best of each) so that other jobs on a shared machine weigh on both alike
    n_ch, n_s = 4000, 2500
    values = rng.standard_normal(n_ch * n_s)
    offsets = np.arange(0, n_ch * n_s + 1, n_s, dtype=np.int64)
    count_cycles(values[: 2 * n_s], offsets[:3])
    threads = numba.config.NUMBA_NUM_THREADS
    load0 = os.getloadavg()
    t1 = tn = float("inf")
    for _ in range(7):
        numba.set_num_threads(1)
        t1 = min(t1, best(lambda: count_cycles(values, offsets), 1))
        numba.set_num_threads(threads)
        tn = min(tn, best(lambda: count_cycles(values, offsets), 1))
    load1 = os.getloadavg()
    print(
        f"{n_ch} channels x {n_s} samples: 1 thread {t1 * 1e3:.1f} ms, {threads} threads "
        f"{tn * 1e3:.1f} ms: parallel speed-up {t1 / tn:.2f}x on {threads} threads "
        f"({values.size / tn / 1e6:.1f} M samples/s; aim >= 1.7x on 2)"
    )
    print(
        f"load average (1 min) before {load0[0]:.2f}, after {load1[0]:.2f} on "
        f"{os.cpu_count()} cores"
    )


if __name__ == "__main__":
    main()

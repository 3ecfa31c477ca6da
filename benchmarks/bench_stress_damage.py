"""Stress to damage for an arm of 20 000 surface nodes over 30 s at 1 kHz (6e8 node-samples,
44 modes), against the machine's floor for that case measured in the same run.

Times the three stages on synthetic data of the real sizes (seeded stress modes; modal
coordinates as band-limited noise below 40 Hz, the band of a suspension's body and wheel-hop
response): stress recovery to abs-max principal turning points (gate 0: every reversal kept,
the heaviest case for rainflow and damage), rainflow of every node, Miner damage (FKM,
Haibach).

The floor is what any recovery of this case has to spend: the modal product of every node
block with every time block, at numpy's own rate for that shape in the stage's cache-sized
blocks (single-threaded BLAS on one thread per core, as the stage runs it), plus one vectorised
numpy pass over the product (the sign of the slope of every component, ``np.signbit(np.diff)``),
block by block on the same threads. Prints the ratio of our total to the floor (aim <= 2), the
damage rate in cycle entries per second (aim >= 30 M/s) with its ratio to that aim and to the
per-cycle numpy formulas (``cycle_damage``, in chunks of whole channels on one thread per core,
summed by ``np.bincount``: the former path) on the same cycles, and the machine's load average
before and after (the machine may be shared).
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from threadpoolctl import threadpool_limits

from models.config.params import PACKAGE_DATA, Params
from models.runtime.progress import set_quiet
from stages.fatigue import channel_damage, cycle_damage, fatigue_material
from stages.fatigue.damage import CHUNK_CYCLES
from stages.rainflow import count_cycles
from stages.stress import recover_turning_points
from stages.stress.recovery import BLOCK_ROWS, BLOCK_TIME

N_NODES = int(os.environ.get("BENCH_NODES", 20_000))
N_MODES = 44  # as the shipped arm: 20 fixed-interface modes + 4 x 6 interface modes
RATE = 1000.0  # Hz
DURATION = 30.0  # s
GATE = 0.0  # Pa: every reversal (the stage's default 1 MPa would drop ripples only)


def band_limited(rng: np.random.Generator, n: int, m: int, f_max: float) -> np.ndarray:
    spec = np.fft.rfft(rng.standard_normal((n, m)), axis=0)
    spec[np.fft.rfftfreq(n, 1.0 / RATE) > f_max] = 0.0
    q = np.fft.irfft(spec, n=n, axis=0)
    return q / q.std(axis=0)


def floor(modes: np.ndarray, q: np.ndarray) -> tuple[float, float, float]:
    """Wall time (s) of the floor, and the thread-seconds of its products and of its pass."""
    rows = 6 * max(1, BLOCK_ROWS // 6)
    qt = np.ascontiguousarray(q.T)
    n_t = q.shape[0]
    flat = modes.reshape(-1, modes.shape[2])

    def node_block(r0: int) -> tuple[float, float]:
        a = flat[r0 : r0 + rows]
        out = np.empty((a.shape[0], min(BLOCK_TIME, n_t)))
        t_prod = t_pass = 0.0
        for t0 in range(0, n_t, BLOCK_TIME):
            t1 = min(n_t, t0 + BLOCK_TIME)
            c0 = time.perf_counter()
            block = np.matmul(a, qt[:, t0:t1], out=out[:, : t1 - t0])
            c1 = time.perf_counter()
            np.signbit(np.diff(block, axis=1))
            t_prod += c1 - c0
            t_pass += time.perf_counter() - c1
        return t_prod, t_pass

    threads = max(1, numba.get_num_threads())
    t0 = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"), ThreadPoolExecutor(threads) as pool:
        parts = list(pool.map(node_block, range(0, flat.shape[0], rows)))
    wall = time.perf_counter() - t0
    return wall, sum(p[0] for p in parts), sum(p[1] for p in parts)


def numpy_damage(cyc, steel) -> np.ndarray:
    """Miner sum per channel by the per-cycle numpy formulas, chunks of whole channels of
    about CHUNK_CYCLES entries on one thread per core (numpy releases the GIL)."""
    offsets = cyc.offsets
    n_ch = offsets.size - 1
    marks = np.arange(0, offsets[-1], CHUNK_CYCLES)
    bounds = np.unique(np.concatenate([[0], np.searchsorted(offsets, marks), [n_ch]]))
    bounds = bounds[bounds <= n_ch]
    out = np.zeros(n_ch)

    def chunk(k: int) -> None:
        c0, c1 = int(bounds[k]), int(bounds[k + 1])
        a, b = offsets[c0], offsets[c1]
        d = cycle_damage(
            cyc.range[a:b], cyc.mean[a:b], cyc.count[a:b], steel, miner="haibach", mean_stress="fkm"
        )
        owner = np.repeat(np.arange(c1 - c0), np.diff(offsets[c0 : c1 + 1]))
        out[c0:c1] = np.bincount(owner, weights=d, minlength=c1 - c0)

    with ThreadPoolExecutor(max(1, numba.get_num_threads())) as pool:
        list(pool.map(chunk, range(bounds.size - 1)))
    return out


def main() -> None:
    set_quiet(True)
    rng = np.random.default_rng(5)
    n_t = int(DURATION * RATE)
    modes = rng.standard_normal((N_NODES, 6, N_MODES)) * (30e6 / np.sqrt(N_MODES))
    q = band_limited(rng, n_t, N_MODES, 40.0)
    surface = np.arange(N_NODES)
    steel = fatigue_material(Params.load(PACKAGE_DATA / "materials.toml"), "steel")
    load0 = os.getloadavg()

    # compile outside the timing (or load numba's cache)
    small = recover_turning_points(
        modes[:20], q[:500], surface[:20], equivalent="abs-max-principal", gate=GATE
    )
    c_small = count_cycles(small.turning_points, small.offsets)
    channel_damage(c_small.range, c_small.mean, c_small.count, c_small.offsets, steel)

    t_floor, floor_prod, floor_pass = floor(modes, q)

    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    tp = recover_turning_points(
        modes, q, surface, equivalent="abs-max-principal", gate=GATE, timings=timings
    )
    t1 = time.perf_counter()
    cyc = count_cycles(tp.turning_points, tp.offsets)
    t2 = time.perf_counter()
    dmg = channel_damage(
        cyc.range, cyc.mean, cyc.count, cyc.offsets, steel, miner="haibach", mean_stress="fkm"
    )
    t3 = time.perf_counter()
    ref = numpy_damage(cyc, steel)
    t4 = time.perf_counter()
    load1 = os.getloadavg()

    total = t3 - t0
    threads = timings["threads"]
    print(
        f"{N_NODES} nodes x {n_t} samples x {N_MODES} modes, {threads} threads: "
        f"{tp.turning_points.size / 1e6:.1f} M turning points, {cyc.range.size / 1e6:.1f} M "
        f"cycle entries, max D {dmg.max():.3g}"
    )
    print(
        f"floor   {t_floor:7.2f} s   (products {floor_prod / threads:.2f} s + one pass "
        f"{floor_pass / threads:.2f} s, wall shares)"
    )
    print(
        f"ours    {total:7.2f} s   stress {t1 - t0:.2f} s (products "
        f"{timings['product_thread_s'] / threads:.2f} s, equivalent + turning points "
        f"{timings['reduce_thread_s'] / threads:.2f} s)   rainflow {t2 - t1:.2f} s   "
        f"damage {t3 - t2:.2f} s"
    )
    print(
        f"ratio to the floor: {total / t_floor:.2f} (aim <= 2); throughput "
        f"{N_NODES * n_t / total / 1e6:.1f} M node-samples/s"
    )
    rate = cyc.range.size / (t3 - t2) / 1e6
    rate_np = cyc.range.size / (t4 - t3) / 1e6
    pos = ref > 0.0
    print(
        f"damage: {rate:.1f} M cycle entries/s, {rate / 30.0:.2f}x the aim of 30 M/s; numpy "
        f"formulas {rate_np:.1f} M/s ({t4 - t3:.2f} s): {rate / rate_np:.2f}x; max relative "
        f"difference {np.max(np.abs(dmg[pos] / ref[pos] - 1.0)):.1e}"
    )
    print(
        "load average (1, 5, 15 min) before "
        + ", ".join(f"{v:.2f}" for v in load0)
        + "; after "
        + ", ".join(f"{v:.2f}" for v in load1)
    )


if __name__ == "__main__":
    main()

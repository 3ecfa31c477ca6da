"""Palmgren-Miner damage of rainflow cycles: D = sum_i n_i / N(S_a,eq,i).

Cycles come as ranges (peak to valley, Pa) with their means (Pa) and counts; the amplitude is
half the range. Each cycle's amplitude is corrected for its mean (``mean_stress``), then its
damage read from the component's S-N curve (``miner`` variant below the knee).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np

from stages.fatigue.material import FatigueMaterial
from stages.fatigue.mean_stress import equivalent_amplitude


def cycle_damage(
    cycle_range: np.ndarray,
    cycle_mean: np.ndarray,
    count: np.ndarray,
    material: FatigueMaterial,
    *,
    miner: str = "haibach",
    mean_stress: str = "fkm",
) -> np.ndarray:
    """Damage of each cycle entry: count / N(S_a,eq); ranges and means in Pa."""
    amp = equivalent_amplitude(
        0.5 * np.asarray(cycle_range, dtype=float),
        cycle_mean,
        mean_stress,
        ultimate=material.ultimate,
        yield_strength=material.yield_strength,
        sensitivity=material.mean_stress_sensitivity,
    )
    per_cycle = material.sn_curve(miner).damage_per_cycle(amp)
    count = np.asarray(count, dtype=float)
    # a zero count adds nothing, even for a cycle beyond the static strength
    return np.where(count > 0.0, count * per_cycle, 0.0)


# Cycle entries per chunk of the Miner sum: the chunk's temporaries (a dozen arrays of it) stay
# in the core's cache (16 k entries: 128 KiB an array) instead of paging in arrays of the whole
# run's cycles (35 M entries = 280 MB each): 33 against 57 ns an entry on one thread; chunks
# end at channel boundaries.
CHUNK_CYCLES = 1 << 14


@numba.njit(cache=True, nogil=True)
def _csr_sums(d, offsets, out):
    """out[c] = d[offsets[c] - offsets[0]:...].sum() in index order (the order of
    ``np.bincount``, so the sums are those of a sequential Miner sum bit for bit)."""
    base = offsets[0]
    for c in range(offsets.shape[0] - 1):
        acc = 0.0
        for i in range(offsets[c] - base, offsets[c + 1] - base):
            acc += d[i]
        out[c] = acc


def channel_damage(
    cycle_range: np.ndarray,
    cycle_mean: np.ndarray,
    count: np.ndarray,
    offsets: np.ndarray,
    material: FatigueMaterial,
    *,
    miner: str = "haibach",
    mean_stress: str = "fkm",
) -> np.ndarray:
    """Miner sum per channel of CSR cycles (channel c owns [offsets[c], offsets[c+1])).

    Ranges and means in Pa; returns the damage (n_channels,). The cycles are damaged in chunks
    of about :data:`CHUNK_CYCLES` entries (whole channels) on one thread per core (numpy and
    the compiled sum release the GIL); each channel's sum runs in index order.
    """
    cycle_range = np.asarray(cycle_range, dtype=float)
    cycle_mean = np.asarray(cycle_mean, dtype=float)
    count = np.asarray(count, dtype=float)
    offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    n_ch = offsets.size - 1
    out = np.zeros(n_ch)
    if n_ch <= 0:
        return out
    # chunk boundaries: the first channel starting at or after each multiple of CHUNK_CYCLES
    marks = np.arange(offsets[0], offsets[-1], CHUNK_CYCLES)
    bounds = np.unique(
        np.concatenate([[0], np.minimum(np.searchsorted(offsets, marks), n_ch), [n_ch]])
    )

    def chunk(k: int) -> None:
        c0, c1 = int(bounds[k]), int(bounds[k + 1])
        a, b = offsets[c0], offsets[c1]
        d = cycle_damage(
            cycle_range[a:b],
            cycle_mean[a:b],
            count[a:b],
            material,
            miner=miner,
            mean_stress=mean_stress,
        )
        _csr_sums(d, offsets[c0 : c1 + 1], out[c0:c1])

    n_chunks = bounds.size - 1
    n_workers = min(n_chunks, max(1, numba.get_num_threads()))
    if n_workers == 1:
        for k in range(n_chunks):
            chunk(k)
    else:
        with ThreadPoolExecutor(max_workers=n_workers) as pool:
            list(pool.map(chunk, range(n_chunks)))
    return out


def life(damage: np.ndarray) -> np.ndarray:
    """Repeats to failure, 1 / D (inf where D = 0)."""
    damage = np.asarray(damage, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(damage > 0.0, 1.0 / damage, np.inf)


def channel_damage_supported(
    cycle_range: np.ndarray,
    cycle_mean: np.ndarray,
    count: np.ndarray,
    offsets: np.ndarray,
    material: FatigueMaterial,
    support: np.ndarray,
    *,
    miner: str = "haibach",
    mean_stress: str = "fkm",
) -> np.ndarray:
    """Miner sum per channel with a support factor per channel (``support`` (n_channels,) >= 1,
    FKM n_sigma(G)): each cycle's mean-corrected amplitude is divided by its channel's factor,
    which is the component S-N curve raised by it. All ones: :func:`channel_damage`."""
    support = np.asarray(support, dtype=float)
    if np.all(support == 1.0):
        return channel_damage(
            cycle_range, cycle_mean, count, offsets, material, miner=miner, mean_stress=mean_stress
        )
    n_ch = offsets.size - 1
    owner = np.repeat(np.arange(n_ch), np.diff(offsets))
    amp = (
        equivalent_amplitude(
            0.5 * np.asarray(cycle_range, dtype=float),
            cycle_mean,
            mean_stress,
            ultimate=material.ultimate,
            yield_strength=material.yield_strength,
            sensitivity=material.mean_stress_sensitivity,
        )
        / support[owner]
    )
    per_cycle = material.sn_curve(miner).damage_per_cycle(amp)
    count = np.asarray(count, dtype=float)
    d = np.where(count > 0.0, count * per_cycle, 0.0)
    return np.bincount(owner, weights=d, minlength=n_ch)

"""Palmgren-Miner damage of rainflow cycles: D = sum_i n_i / N(S_a,eq,i).

Cycles come as ranges (peak to valley, Pa) with their means (Pa) and counts; the amplitude is
half the range. Each cycle's amplitude is corrected for its mean (``mean_stress``), then its
damage read from the component's S-N curve (``miner`` variant below the knee).

:func:`cycle_damage` is the formula in numpy, cycle by cycle (:mod:`stages.fatigue.mean_stress`,
:meth:`stages.fatigue.sn_curve.SNCurve.damage_per_cycle`). The Miner sums per channel
(:func:`channel_damage`, :func:`channel_damage_supported`) run the same arithmetic, operation
for operation (but an integer S-N slope, raised by repeated products instead of pow: a few
units in the last place), in one compiled pass over the cycles (:func:`_channel_sums`):
mean-stress correction, support factor, S-N curve, count and the channel's sum in index
order, with no temporary array of the run's size. Measured against the numpy formulas:
<= 9e-16 relative per channel over every rule and variant (``tests/test_damage_kernel.py``);
several times their rate (``benchmarks/bench_stress_damage.py`` prints both).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from stages.fatigue.material import FatigueMaterial
from stages.fatigue.mean_stress import MEAN_STRESS_METHODS, equivalent_amplitude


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


# Cycle entries per task of the compiled Miner sum (whole channels; the tasks are shared out
# over the threads); many tasks per thread keep the threads evenly loaded.
CHUNK_CYCLES = 1 << 14

# Entries per pass inside a channel: the pass's five buffers (4 KiB each) stay in L1, and each
# pass is a straight loop the compiler vectorises.
_BLOCK = 512

# Integer S-N slopes up to this are raised by repeated squaring (below); larger or fractional
# slopes go through pow.
_MAX_INTEGER_SLOPE = 64


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _equivalent_amplitudes(rng, mean, a0, n, code, m, strength, support, knee, s):
    """s[:n] = S_a,eq / support / S_D of entries a0..a0+n: the operations of
    :func:`stages.fatigue.mean_stress.equivalent_amplitude` in its order (``code`` is the
    method's index in MEAN_STRESS_METHODS), then the support factor and the knee amplitude as
    in :func:`channel_damage_supported` and :meth:`SNCurve.damage_per_cycle`."""
    # one loop per method (a branch outside the loop, so that each loop vectorises)
    if code == 0:  # none
        for j in range(n):
            s[j] = 0.5 * rng[a0 + j] / support / knee
    elif code == 1 or code == 3:  # goodman (R_m), soderberg (R_e)
        for j in range(n):
            denom = 1.0 - max(mean[a0 + j], 0.0) / strength
            v = 0.5 * rng[a0 + j] / denom
            s[j] = (v if denom > 0.0 else np.inf) / support / knee
    elif code == 2:  # gerber
        for j in range(n):
            ratio = max(mean[a0 + j], 0.0) / strength
            denom = 1.0 - ratio * ratio
            v = 0.5 * rng[a0 + j] / denom
            s[j] = (v if denom > 0.0 else np.inf) / support / knee
    elif code == 4:  # swt
        for j in range(n):
            sa = 0.5 * rng[a0 + j]
            smax = mean[a0 + j] + sa
            v = math.sqrt(max(smax, 0.0) * sa)
            s[j] = (v if smax > 0.0 else 0.0) / support / knee
    else:  # fkm, by the stress ratio (np.select: the first true condition wins)
        c1 = 1.0 - m
        c2 = 1.0 + m
        c3 = 1.0 + m / 3.0
        c4 = (1.0 + m) * (1.0 + m)
        c5 = 3.0 + m
        for j in range(n):
            sa = 0.5 * rng[a0 + j]
            sm = mean[a0 + j]
            v4 = 3.0 * sa * c4 / c5
            v3 = c2 * (sa + m * sm / 3.0) / c3
            v2 = sa + m * sm
            v1 = sa * c1
            v = v1 if sm < -sa else (v2 if sm <= sa else (v3 if sm < 3.0 * sa else v4))
            s[j] = v / support / knee


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _integer_powers(s, n, e_above, e_below, n_bits, above, below, base):
    """above[:n] = s^e_above and below[:n] = s^e_below by repeated squaring (the binary
    method, Knuth TAOCP vol. 2, 4.6.3): at most 2 log2(e) + 1 products, each rounded once, so
    a relative error below 2 log2(e) + 1 units in the last place (< 3e-15 for e <= 64) against
    the correctly rounded power, except where the power leaves the normal range."""
    for j in range(n):
        above[j] = 1.0
        below[j] = 1.0
        base[j] = s[j]
    for b in range(n_bits):
        if (e_above >> b) & 1:
            for j in range(n):
                above[j] *= base[j]
        if (e_below >> b) & 1:
            for j in range(n):
                below[j] *= base[j]
        if b + 1 < n_bits:
            for j in range(n):
                base[j] *= base[j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _chunk_sums(rng, mean, count, offsets, support, c0, c1, scalars, out):
    """out[c] for channels c0..c1-1: the Miner sum of the channel's entries in index order;
    ``scalars``: the mean-stress method's code and constants and the S-N curve's, as
    :func:`channel_damage_supported` packs them."""
    code, m, strength, knee, knee_cycles, k, k2, e_above, e_below = scalars
    s = np.empty(_BLOCK)
    above = np.empty(_BLOCK)
    below = np.empty(_BLOCK)
    base = np.empty(_BLOCK)
    per_cycle = np.empty(_BLOCK)
    below_damages = math.isfinite(k2)
    n_bits = 0
    e = max(e_above, e_below)
    while e > 0:
        n_bits += 1
        e >>= 1
    for c in range(c0, c1):
        acc = 0.0
        for a0 in range(offsets[c], offsets[c + 1], _BLOCK):
            n = min(offsets[c + 1] - a0, _BLOCK)
            _equivalent_amplitudes(rng, mean, a0, n, code, m, strength, support[c], knee, s)
            if e_above > 0:
                _integer_powers(s, n, e_above, e_below, n_bits, above, below, base)
                for j in range(n):
                    if s[j] >= 1.0:
                        per_cycle[j] = above[j] / knee_cycles
                    elif below_damages:
                        per_cycle[j] = below[j] / knee_cycles
                    else:
                        per_cycle[j] = 0.0
            else:
                for j in range(n):
                    if s[j] >= 1.0:
                        per_cycle[j] = math.pow(s[j], k) / knee_cycles
                    elif below_damages:
                        per_cycle[j] = math.pow(s[j], k2) / knee_cycles
                    else:
                        per_cycle[j] = 0.0
            for j in range(n):
                # SNCurve.damage_per_cycle: no damage where s <= 0; a zero count adds nothing
                d = per_cycle[j] if s[j] > 0.0 else 0.0
                q = count[a0 + j]
                acc += q * d if q > 0.0 else 0.0
        out[c] = acc


@numba.njit(cache=True, nogil=True, parallel=True)
def _channel_sums(rng, mean, count, offsets, support, bounds, scalars, out):
    """Every chunk of channels [bounds[i], bounds[i+1]) on the thread pool of numba."""
    for i in numba.prange(bounds.size - 1):
        _chunk_sums(rng, mean, count, offsets, support, bounds[i], bounds[i + 1], scalars, out)


def _integer_slope(k: float) -> int:
    """k as an int if it is a whole number in 1.._MAX_INTEGER_SLOPE, else 0 (use pow)."""
    return int(k) if k == int(k) and 1 <= k <= _MAX_INTEGER_SLOPE else 0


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
    """Miner sum per channel of CSR cycles (channel c owns [offsets[c], offsets[c+1])) with a
    support factor per channel (``support`` (n_channels,) >= 1, FKM n_sigma(G)): each cycle's
    mean-corrected amplitude is divided by its channel's factor, which is the component S-N
    curve raised by it.

    Ranges and means in Pa; returns the damage (n_channels,), each channel's sum in index
    order, of :func:`cycle_damage`'s per-cycle damages (to a few units in the last place: an
    integer slope is raised by repeated products, see :func:`_integer_powers`). Channels are
    shared out in chunks of about :data:`CHUNK_CYCLES` entries over numba's threads.
    """
    if mean_stress not in MEAN_STRESS_METHODS:
        raise ValueError(
            f"mean-stress method must be one of {MEAN_STRESS_METHODS}, got {mean_stress!r}"
        )
    curve = material.sn_curve(miner)
    cycle_range = np.ascontiguousarray(cycle_range, dtype=float)
    cycle_mean = np.ascontiguousarray(cycle_mean, dtype=float)
    count = np.ascontiguousarray(count, dtype=float)
    offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    support = np.ascontiguousarray(support, dtype=float)
    n_ch = offsets.size - 1
    out = np.zeros(max(n_ch, 0))
    if n_ch <= 0:
        return out
    if support.shape != (n_ch,):
        raise ValueError(f"support must have one factor per channel ({n_ch}), got {support.shape}")
    if (
        offsets[0] < 0
        or offsets[-1] > min(cycle_range.size, cycle_mean.size, count.size)
        or (np.any(np.diff(offsets) < 0))
    ):
        raise ValueError("offsets must rise from 0 within the cycle arrays")
    # chunk boundaries: the first channel starting at or after each multiple of CHUNK_CYCLES
    marks = np.arange(offsets[0], offsets[-1], CHUNK_CYCLES)
    bounds = np.unique(
        np.concatenate([[0], np.minimum(np.searchsorted(offsets, marks), n_ch), [n_ch]])
    ).astype(np.int64)
    code = MEAN_STRESS_METHODS.index(mean_stress)
    strength = material.yield_strength if mean_stress == "soderberg" else material.ultimate
    e_above = _integer_slope(curve.k)
    e_below = _integer_slope(curve.k2) if np.isfinite(curve.k2) else 0
    if np.isfinite(curve.k2) and e_below == 0:
        e_above = 0  # a fractional slope below the knee: pow for both
    scalars = (
        code,
        float(material.mean_stress_sensitivity),
        float(strength),
        float(curve.knee_amplitude),
        float(curve.knee_cycles),
        float(curve.k),
        float(curve.k2),
        e_above,
        e_below,
    )
    _channel_sums(cycle_range, cycle_mean, count, offsets, support, bounds, scalars, out)
    return out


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
    """Miner sum per channel of CSR cycles (channel c owns [offsets[c], offsets[c+1])): the
    support factor 1 of :func:`channel_damage_supported`. Ranges and means in Pa; returns the
    damage (n_channels,)."""
    n_ch = max(np.asarray(offsets).size - 1, 0)
    return channel_damage_supported(
        cycle_range,
        cycle_mean,
        count,
        offsets,
        material,
        np.ones(n_ch),
        miner=miner,
        mean_stress=mean_stress,
    )


def life(damage: np.ndarray) -> np.ndarray:
    """Repeats to failure, 1 / D (inf where D = 0)."""
    damage = np.asarray(damage, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(damage > 0.0, 1.0 / damage, np.inf)

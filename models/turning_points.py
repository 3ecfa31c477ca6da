"""Turning points (peaks and valleys) of a history: the one peak-valley filter of the project,
used by the stress stage (streamed, block by block in time, with a hysteresis gate) and by the
rainflow stage (a whole history, no gate), compiled with numba.

A hysteresis gate (same unit as the samples; Pa for stress) drops reversals smaller than it: a
new extreme is confirmed only once the history has moved back from it by more than the gate
(the "racetrack"/hysteresis filter of ASTM E1049-85 (2011), 5.4.4 step 1 read with a range
threshold). With gate 0 the result is the exact peak-valley sequence: the first sample, every
slope reversal, the last extreme; equal samples are skipped.

The state of a history between two blocks is three numbers: the running extreme ``cand``, the
direction ``direction`` (+1 rising, -1 falling, 0 not yet moved more than the gate from the first
sample) and ``last`` (the first sample while the direction is 0). Feeding a history in blocks
gives exactly the points of feeding it whole.
"""
from __future__ import annotations

import numba


@numba.njit(cache=True, nogil=True, inline="always")
def feed(x, gate, first, cand, direction, last, out, n):
    """Feed the samples ``x`` (1-D) of one history; returns ``(n, cand, direction, last)``.

    ``first``: ``x[0]`` is the history's first sample (always a turning point). Confirmed
    turning points are written to ``out`` from index ``n``; ``out`` needs room for
    ``n + len(x) + 1`` values (the loop stores the running extreme before it knows whether it
    is confirmed). ``gate`` >= 0.
    """
    nx = x.shape[0]
    i = 0
    if first and nx > 0:
        out[n] = x[0]
        n += 1
        last = x[0]
        cand = x[0]
        direction = 0
        i = 1
    while direction == 0 and i < nx:
        v = x[i]
        i += 1
        if v - last > gate:
            direction = 1
            cand = v
        elif last - v > gate:
            direction = -1
            cand = v
    # Rising and falling in one branch-free loop: with s = +-1 the running extreme of a rising
    # history is the largest s*x, a falling one's the largest s*x with s = -1 (negation is exact,
    # so the comparisons are those of the two-sided form bit for bit). The running extreme is
    # stored at every sample and the count advances only at a confirmed reversal (a branch would
    # be mispredicted at every reversal: two in three samples of white noise).
    s = 1.0 if direction > 0 else -1.0
    cs = s * cand
    for k in range(i, nx):
        v = x[k]
        y = s * v
        out[n] = cand
        rev = cs - y > gate
        n += rev
        take = rev | (y > cs)
        cand = v if take else cand
        s = -s if rev else s
        cs = s * cand
    if direction != 0:
        direction = 1 if s > 0.0 else -1
    return n, cand, direction, last


@numba.njit(cache=True, nogil=True, inline="always")
def finish(cand, direction, out, n):
    """End of a history: the running extreme is its last turning point; returns the new ``n``."""
    if direction != 0:
        out[n] = cand
        n += 1
    return n


@numba.njit(cache=True, nogil=True)
def turning_points(x, gate, out):
    """Turning points of the whole history ``x`` into ``out`` (room for ``len(x) + 1``);
    returns how many."""
    n, cand, direction, last = feed(x, gate, True, 0.0, 0, 0.0, out, 0)
    return finish(cand, direction, out, n)

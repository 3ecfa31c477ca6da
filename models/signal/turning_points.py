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
    ``n + len(x)`` values, and one more for :func:`finish`. ``gate`` >= 0.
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
    # One tight loop per direction: within a rising run the only work is the running maximum
    # (a stress history at 1 kHz turns every few to tens of samples, so the branch is well
    # predicted: 1.4 ns a sample against 3.1 for a branch-free select form and 4.2 for a form
    # with a sign multiply, measured on band-limited noise; on white noise, the worst case, 4.4).
    while i < nx:
        if direction > 0:
            while i < nx:
                v = x[i]
                i += 1
                if v > cand:
                    cand = v
                elif cand - v > gate:
                    out[n] = cand
                    n += 1
                    direction = -1
                    cand = v
                    break
        else:
            while i < nx:
                v = x[i]
                i += 1
                if v < cand:
                    cand = v
                elif v - cand > gate:
                    out[n] = cand
                    n += 1
                    direction = 1
                    cand = v
                    break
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
    """Turning points of the whole history ``x`` into ``out`` (room for ``len(x)``); returns
    how many."""
    n, cand, direction, last = feed(x, gate, True, 0.0, 0, 0.0, out, 0)
    return finish(cand, direction, out, n)

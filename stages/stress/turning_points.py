"""Turning points of the equivalent stress of many channels, streamed block by block in time.

The peak-valley filter itself (hysteresis gate in Pa, state carried from one time block to the
next, so a history never has to be held whole) is the project's one turning-point kernel,
:mod:`models.signal.turning_points`; this module feeds it a block of a product at a time, reducing each
channel's tensor rows to the equivalent stress first (into a buffer of one block's length that
stays in cache), all compiled.
"""

from __future__ import annotations

import numba
import numpy as np

from models.signal import turning_points as tp_kernel
from stages.stress.equivalent import equivalent_rows


@numba.njit(cache=True, nogil=True, error_model="numpy")
def feed_block(rows, code, ncomp, t_start, gate, cand, direction, last, cnt, buf):
    """Feed a block of histories: ``rows`` (n_channels * ncomp, n_t), time along axis 1.

    ``ncomp`` = 6: each channel's rows are the tensor components, reduced by ``code``
    (:func:`~stages.stress.equivalent.equivalent_rows`); ``ncomp`` = 1: the rows are the
    channels' histories already (normal stresses on planes). ``t_start`` = 0 marks the
    history's first sample, which is always a turning point. ``buf`` (n_channels, capacity)
    needs room for ``cnt + n_t + 1`` points per channel. Sequential and without the GIL: the
    recovery runs blocks of nodes on several threads.
    """
    nch = rows.shape[0] // ncomp
    nt = rows.shape[1]
    eq = np.empty(nt)
    qpr = np.empty((4, nt))
    for ch in range(nch):
        r = ch * ncomp
        if ncomp == 6:
            equivalent_rows(code, rows, r, eq, qpr)
            x = eq
        else:
            x = rows[r]
        n, c, d, la = tp_kernel.feed(
            x, gate, t_start == 0, cand[ch], direction[ch], last[ch], buf[ch], cnt[ch]
        )
        cand[ch] = c
        direction[ch] = d
        last[ch] = la
        cnt[ch] = n


@numba.njit(cache=True, nogil=True)
def finish(cand, direction, cnt, buf):
    """End of the histories: the running extreme is the last turning point."""
    for ch in range(cand.shape[0]):
        cnt[ch] = tp_kernel.finish(cand[ch], direction[ch], buf[ch], cnt[ch])


class TurningPointStream:
    """Turning-point state and growing output buffers of ``n_channels`` histories."""

    def __init__(self, n_channels: int, gate: float, capacity: int = 64):
        self.gate = float(gate)
        self.cand = np.zeros(n_channels)
        self.last = np.zeros(n_channels)
        self.direction = np.zeros(n_channels, dtype=np.int8)
        self.cnt = np.zeros(n_channels, dtype=np.int64)
        self.buf = np.empty((n_channels, capacity))
        self.t = 0

    def feed(self, rows: np.ndarray, code: int, ncomp: int) -> None:
        """Feed the next time block (see :func:`feed_block`)."""
        need = int(self.cnt.max(initial=0)) + rows.shape[1] + 1
        if need > self.buf.shape[1]:
            grown = np.empty((self.buf.shape[0], max(need, 2 * self.buf.shape[1])))
            grown[:, : self.buf.shape[1]] = self.buf
            self.buf = grown
        feed_block(
            rows,
            code,
            ncomp,
            self.t,
            self.gate,
            self.cand,
            self.direction,
            self.last,
            self.cnt,
            self.buf,
        )
        self.t += rows.shape[1]

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """Flat turning points and their CSR offsets (n_channels + 1,)."""
        if self.buf.shape[1] < int(self.cnt.max(initial=0)) + 1:
            grown = np.empty((self.buf.shape[0], int(self.cnt.max()) + 1))
            grown[:, : self.buf.shape[1]] = self.buf
            self.buf = grown
        finish(self.cand, self.direction, self.cnt, self.buf)
        offsets = np.concatenate([[0], np.cumsum(self.cnt)]).astype(np.int64)
        mask = np.arange(self.buf.shape[1])[None, :] < self.cnt[:, None]
        return self.buf[mask], offsets

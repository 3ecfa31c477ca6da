"""HCM counting (Clormann & Seeger 1986, as the FKM non-linear guideline 2019, 2.9, prescribes):
the local stress-strain path of a notch under a sequence of elastic notch stresses, closing
hystereses in the order they close, with the material memory of Masing behaviour; compiled.

The sequence is streamed sample by sample: reversals are found on the fly (a sample that
continues the direction extends the running extreme; equal samples are skipped), so pieces of
history (event passes) can follow each other and the reversals at their joints are exactly
those of the joined history. The state is a residual stack of reversal points with their local
stress and strain:

- the first ``ir`` entries lie on the primary (cyclic) curve, the others on Masing branches;
- a new reversal closes the top two entries when its range from the top is at least the
  previous range (memory 1); the path then continues on the branch that was interrupted by the
  closed loop (the new top's branch); when a closed entry lay on the primary curve (its load
  equals the largest seen), the path returns to the primary curve (memory 2);
- a reversal beyond the largest load seen so far with only primary entries left leaves the
  branch for the primary curve on the other side: a half cycle of the previous primary point's
  amplitude at zero mean is counted (memory 3).

Each hysteresis is charged to the piece (segment) in which its closing reversal lies. The
history starts unloaded: the first sample given is the starting point, not a reversal.
"""

from __future__ import annotations

import numba
import numpy as np

from stages.fatigue.damage_parameter import hysteresis_damage
from stages.fatigue.notch import branch, notch_point

# rows of the hysteresis record: sigma_max, sigma_min, eps_max, eps_min, closed (1) or half (0),
# segment, load_max, load_min, then the smallest and largest local strain of the history up to
# the reversal before the closing one (from the unloaded 0; the guideline's eps_min,LF and
# eps_max,LF of the P_RAJ crack-opening memory, FKM non-linear 2019, 2.9.7)
N_RECORD = 10


@numba.njit(cache=True, nogil=True)
def run_sequence(samples, segment, n_segments, flush, code, mp, support, record):
    """Stream ``samples`` (elastic notch stress, Pa) through the HCM; ``segment[i]`` the piece
    sample i belongs to. Returns (damage per segment, hysteresis records (N_RECORD columns)
    if ``record``). ``flush``: the last extreme counts as a reversal.

    One loop with the reversal and the closing of hystereses written into it: the stack and
    the outputs are arrays of this function only, and the material goes down as a tuple, so
    the hot path does no reference counting (helpers taking arrays cost an atomic incref
    and decref per array and call: a third of the run time)."""
    E, K, n = mp[0], mp[1], mp[2]
    rule = int(mp[12])
    k_p = mp[13]
    mt = (
        mp[0], mp[1], mp[2], mp[3], mp[4], mp[5], mp[6],
        mp[7], mp[8], mp[9], mp[10], mp[11], mp[12], mp[13],
    )  # fmt: skip
    n_samples = samples.shape[0]
    nmax = n_samples + 2
    # the residual stack: elastic notch stress, local stress and strain of each reversal
    sL = np.empty(nmax)
    sS = np.empty(nmax)
    sE = np.empty(nmax)
    iz = 0  # stack height
    ir = 1  # entries 0..ir-1 lie on the primary curve
    lmax = 0.0  # largest |load| so far
    e_lo = 0.0  # smallest and largest local strain so far (from the unloaded 0)
    e_hi = 0.0
    dmg = np.zeros(n_segments)
    rec = np.empty((nmax if record else 0, N_RECORD))
    nrec = 0
    cand = samples[0]
    cseg = segment[0]
    direction = 0
    for i in range(1, n_samples + 1):
        # -- the next reversal: L (Pa) in piece seg
        if i < n_samples:
            x = samples[i]
            if direction == 0:
                if x != cand:
                    direction = 1 if x > cand else -1
                    cand = x
                    cseg = segment[i]
                continue
            if direction > 0:
                if x > cand:
                    cand = x  # continues the direction: extends the running extreme
                    cseg = segment[i]
                    continue
                if not x < cand:
                    continue  # an equal sample
            else:
                if x < cand:
                    cand = x
                    cseg = segment[i]
                    continue
                if not x > cand:
                    continue
            L = cand
            seg = cseg
            direction = -direction
            cand = x
            cseg = segment[i]
        else:
            if not (flush and direction != 0):
                break
            L = cand  # the last extreme
            seg = cseg
        # -- close what the reversal closes (memories 1 and 3), then push it
        primary = True
        while True:
            close = False
            done = True
            if iz == ir:
                if abs(L) > lmax:  # memory 3: onto the primary curve beyond the largest load
                    t = iz - 1
                    a_s, a_e, a_l = abs(sS[t]), abs(sE[t]), abs(sL[t])
                    h_smax, h_smin, h_emax, h_emin, h_lmax, h_lmin = a_s, -a_s, a_e, -a_e, a_l, -a_l
                    closed = False
                    close = True
                    ir += 1
                    primary = True
                else:
                    primary = False
            elif iz < ir:
                primary = True
            elif abs(L - sL[iz - 1]) < abs(sL[iz - 1] - sL[iz - 2]):
                primary = False  # the loop stays open
            else:
                # memory 1: the top two reversals close a hysteresis
                i0, i1 = iz - 2, iz - 1
                if sL[i0] < sL[i1]:
                    lo, hi = i0, i1
                else:
                    lo, hi = i1, i0
                h_smax, h_smin, h_emax, h_emin = sS[hi], sS[lo], sE[hi], sE[lo]
                h_lmax, h_lmin = sL[hi], sL[lo]
                closed = True
                close = True
                if not (abs(sL[i0]) < lmax and abs(sL[i1]) < lmax):
                    primary = True  # memory 2: back onto the primary curve
                iz -= 2
                done = False
            if close:
                d = hysteresis_damage(code, h_smax, h_smin, h_emax, h_emin, not closed, mt, support)
                dmg[seg] += d if closed else 0.5 * d
                if record:
                    rec[nrec, 0] = h_smax
                    rec[nrec, 1] = h_smin
                    rec[nrec, 2] = h_emax
                    rec[nrec, 3] = h_emin
                    rec[nrec, 4] = 1.0 if closed else 0.0
                    rec[nrec, 5] = seg
                    rec[nrec, 6] = h_lmax
                    rec[nrec, 7] = h_lmin
                    rec[nrec, 8] = e_lo
                    rec[nrec, 9] = e_hi
                nrec += 1
            if done:
                break
        if primary:
            s, e = notch_point(L, E, K, n, rule, k_p)
        else:
            ds, de = branch(L - sL[iz - 1], E, K, n, rule, k_p)
            s = sS[iz - 1] + ds
            e = sE[iz - 1] + de
        if abs(L) > lmax:
            lmax = abs(L)
        sL[iz] = L
        sS[iz] = s
        sE[iz] = e
        iz += 1
        e_lo = min(e_lo, e)
        e_hi = max(e_hi, e)
    return dmg, rec[:nrec]


@numba.njit(cache=True, nogil=True, parallel=True)
def plan_damage(tp, offsets, seg_event, code, mp, support):
    """Damage per (channel, segment) of a plan of pieces: segment k is one pass of event
    ``seg_event[k]``, whose turning points for channel c are
    ``tp[offsets[e, c]:offsets[e, c + 1]]``; every channel starts unloaded (0 Pa). Channels run
    in parallel; ``support`` (n_channels,) divides the damage parameter."""
    n_ch = offsets.shape[1] - 1
    n_seg = seg_event.shape[0]
    out = np.zeros((n_ch, n_seg))
    for c in numba.prange(n_ch):
        total = 1
        for k in range(n_seg):
            e = seg_event[k]
            total += offsets[e, c + 1] - offsets[e, c]
        samples = np.empty(total)
        segment = np.empty(total, dtype=np.int64)
        samples[0] = 0.0
        segment[0] = 0
        j = 1
        for k in range(n_seg):
            e = seg_event[k]
            for i in range(offsets[e, c], offsets[e, c + 1]):
                samples[j] = tp[i]
                segment[j] = k
                j += 1
        d, _ = run_sequence(samples, segment, n_seg, False, code, mp, support[c], False)
        out[c, :] = d
    return out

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
from stages.fatigue.notch import branch, notch_stress, ro_strain

# rows of the hysteresis record: sigma_max, sigma_min, eps_max, eps_min, closed (1) or half (0),
# segment, load_max, load_min, then the smallest and largest local strain of the history up to
# the reversal before the closing one (from the unloaded 0; the guideline's eps_min,LF and
# eps_max,LF of the P_RAJ crack-opening memory, FKM non-linear 2019, 2.9.7)
N_RECORD = 10


@numba.njit(cache=True, nogil=True)
def _close(smax, smin, emax, emin, closed, seg, lmax, lmin, st, code, mp, support, dmg, rec, nrec):
    d = hysteresis_damage(code, smax, smin, emax, emin, not closed, mp, support)
    dmg[seg] += d if closed else 0.5 * d
    if rec.shape[0] > 0:
        rec[nrec, 0] = smax
        rec[nrec, 1] = smin
        rec[nrec, 2] = emax
        rec[nrec, 3] = emin
        rec[nrec, 4] = 1.0 if closed else 0.0
        rec[nrec, 5] = seg
        rec[nrec, 6] = lmax
        rec[nrec, 7] = lmin
        rec[nrec, 8] = st[3]
        rec[nrec, 9] = st[4]
    return nrec + 1


@numba.njit(cache=True, nogil=True)
def _reversal(L, seg, st, sL, sS, sE, code, mp, support, dmg, rec, nrec):
    """Process one reversal of elastic notch stress ``L``; ``st`` = [iz, ir, L_max, smallest
    and largest local strain so far]."""
    E, K, n = mp[0], mp[1], mp[2]
    rule = int(mp[12])
    k_p = mp[13]
    iz = int(st[0])
    ir = int(st[1])
    lmax = st[2]
    primary = True
    while True:
        if iz == ir:
            if abs(L) > lmax:  # memory 3: onto the primary curve beyond the largest load
                t = iz - 1
                a_s, a_e, a_l = abs(sS[t]), abs(sE[t]), abs(sL[t])
                nrec = _close(
                    a_s,
                    -a_s,
                    a_e,
                    -a_e,
                    False,
                    seg,
                    a_l,
                    -a_l,
                    st,
                    code,
                    mp,
                    support,
                    dmg,
                    rec,
                    nrec,
                )
                ir += 1
                primary = True
            else:
                primary = False
            break
        if iz < ir:
            primary = True
            break
        if abs(L - sL[iz - 1]) < abs(sL[iz - 1] - sL[iz - 2]):
            primary = False  # the loop stays open
            break
        # memory 1: the top two reversals close a hysteresis
        i0, i1 = iz - 2, iz - 1
        if sL[i0] < sL[i1]:
            lo, hi = i0, i1
        else:
            lo, hi = i1, i0
        nrec = _close(
            sS[hi],
            sS[lo],
            sE[hi],
            sE[lo],
            True,
            seg,
            sL[hi],
            sL[lo],
            st,
            code,
            mp,
            support,
            dmg,
            rec,
            nrec,
        )
        on_primary = not (abs(sL[i0]) < lmax and abs(sL[i1]) < lmax)
        iz -= 2
        if on_primary:
            primary = True  # memory 2: back onto the primary curve
    if primary:
        s = notch_stress(L, E, K, n, rule, k_p)
        e = ro_strain(s, E, K, n)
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
    st[0] = iz
    st[1] = ir
    st[2] = lmax
    st[3] = min(st[3], e)
    st[4] = max(st[4], e)
    return nrec


@numba.njit(cache=True, nogil=True)
def run_sequence(samples, segment, n_segments, flush, code, mp, support, record):
    """Stream ``samples`` (elastic notch stress, Pa) through the HCM; ``segment[i]`` the piece
    sample i belongs to. Returns (damage per segment, hysteresis records (N_RECORD columns)
    if ``record``). ``flush``: the last extreme counts as a reversal."""
    nmax = samples.shape[0] + 2
    sL = np.empty(nmax)
    sS = np.empty(nmax)
    sE = np.empty(nmax)
    st = np.array([0.0, 1.0, 0.0, 0.0, 0.0])
    dmg = np.zeros(n_segments)
    rec = np.empty((nmax if record else 0, N_RECORD))
    nrec = 0
    cand = samples[0]
    cseg = segment[0]
    direction = 0
    for i in range(1, samples.shape[0]):
        x = samples[i]
        if direction == 0:
            if x != cand:
                direction = 1 if x > cand else -1
                cand = x
                cseg = segment[i]
        elif direction > 0:
            if x > cand:
                cand = x
                cseg = segment[i]
            elif x < cand:
                nrec = _reversal(cand, cseg, st, sL, sS, sE, code, mp, support, dmg, rec, nrec)
                direction = -1
                cand = x
                cseg = segment[i]
        else:
            if x < cand:
                cand = x
                cseg = segment[i]
            elif x > cand:
                nrec = _reversal(cand, cseg, st, sL, sS, sE, code, mp, support, dmg, rec, nrec)
                direction = 1
                cand = x
                cseg = segment[i]
    if flush and direction != 0:
        nrec = _reversal(cand, cseg, st, sL, sS, sE, code, mp, support, dmg, rec, nrec)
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

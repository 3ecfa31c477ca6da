"""Cost per node of the strain-life route (notch rule + HCM + damage parameter over the mission's
compressed sequence of passes), against pyLife 2.3.1's FKM non-linear HCM detector (exact notch
solutions, no load binning) with its P_RAM damage calculator on the same node's sequence,
measured in the same run.

Synthetic but sized like the default run: per node five events of 20, 20, 20, 200 and 400
turning points (kerb-like steps and two rough roads), random-walk histories up to 900 MPa of
elastic notch stress; the mission plan of :mod:`stages.fatigue.strain_life` (two rounds of two
passes per event plus the confirming pass). Prints the time per node, the time for 20 000
surface nodes and the ratio to pyLife per node (pyLife runs its two FKM runs over one round of
the same events).
"""

from __future__ import annotations

import runpy
import time
import warnings
from pathlib import Path

import numpy as np
from timing import best  # benchmarks/timing.py (scripts run from benchmarks/)

from stages.fatigue import fkm_nonlinear
from stages.fatigue.damage_parameter import P_RAM
from stages.fatigue.hcm import plan_damage, run_sequence
from stages.fatigue.strain_life import mission_plan

# pyLife's chain as the tests run it (tests/pylife_reference.py), read as a file: a script
PYLIFE = Path(__file__).resolve().parents[1] / "tests" / "pylife_reference.py"
pylife_p_ram = runpy.run_path(str(PYLIFE))["pylife_p_ram"]

N_NODES = 2000
EVENT_POINTS = {"kerb": 20, "kerb-3mm": 20, "pothole": 20, "pave": 200, "belgian": 400}
PASSES = {"kerb": 20000, "kerb-3mm": 100000, "pothole": 1000, "pave": 850, "belgian": 170}


def histories(rng: np.random.Generator, n_nodes: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    out = {}
    for e, n in EVENT_POINTS.items():
        x = np.cumsum(rng.normal(0.0, 1.0, (n_nodes, n)), axis=1)
        x -= x.mean(axis=1, keepdims=True)
        peak = rng.uniform(50e6, 900e6, (n_nodes, 1))
        x = peak * x / np.abs(x).max(axis=1, keepdims=True)
        out[e] = (x.ravel(), np.arange(n_nodes + 1, dtype=np.int64) * n)
    return out


def main() -> None:
    rng = np.random.default_rng(3)
    ev = histories(rng, N_NODES)
    order = list(EVENT_POINTS)
    plan = mission_plan(order, PASSES)
    curve = fkm_nonlinear.component_curve(1000.0)
    mp = curve.vector(0, 0.0, scale=1e6)
    tps = [ev[e] for e in plan.order]
    base = np.cumsum([0] + [t[0].size for t in tps])
    tp_all = np.concatenate([t[0] for t in tps])
    offsets = np.stack([t[1] + base[i] for i, t in enumerate(tps)])
    support = np.ones(N_NODES)
    plan_damage(tp_all, offsets[:, :3], plan.seg_event, P_RAM, mp, support[:2])  # compile
    t_ours = best(lambda: plan_damage(tp_all, offsets, plan.seg_event, P_RAM, mp, support), 3)
    per_node = t_ours / N_NODES

    # pyLife: its two FKM runs over one round of the node's events (fewer points than ours)
    warnings.simplefilter("ignore")
    pylife_p_ram(np.array([0.0, 300.0, -300.0, 0.0]), curve, 1e12, 1000.0)  # imports, untimed
    n_ref = 5

    def pylife_nodes() -> None:
        for c in range(n_ref):
            seq = np.concatenate([ev[e][0][ev[e][1][c] : ev[e][1][c + 1]] for e in order]) / 1e6
            pylife_p_ram(seq, curve, 1e12, 1000.0)

    t0 = time.perf_counter()
    pylife_nodes()
    t_ref = (time.perf_counter() - t0) / n_ref
    # ours on the same two runs of one round, one node at a time (no threads)
    seq0 = np.concatenate([ev[e][0][ev[e][1][0] : ev[e][1][1]] for e in order])
    samples = np.concatenate([[0.0], seq0, seq0])
    seg = np.concatenate([[0], np.zeros(seq0.size, np.int64), np.ones(seq0.size, np.int64)])
    mp_k = curve.vector(0, 1e12, scale=1e6)
    run_sequence(samples, seg, 2, True, P_RAM, mp_k, 1.0, False)
    t_same = best(lambda: run_sequence(samples, seg, 2, True, P_RAM, mp_k, 1.0, False), 20)

    n_points = sum(EVENT_POINTS.values())
    print(
        f"strain-life route, {N_NODES} nodes x {len(plan.seg_event)} event passes "
        f"({n_points} turning points per round of the 5 events): {t_ours:.3f} s, "
        f"{per_node * 1e6:.1f} us per node -> {20000 * per_node:.2f} s for 20 000 surface nodes"
    )
    print(
        f"same two FKM runs of one node: ours {t_same * 1e6:.1f} us, pyLife {t_ref * 1e3:.1f} ms"
        f" (binner off): ratio {t_ref / t_same:.0f}x"
    )


if __name__ == "__main__":
    main()

"""Simulation speed of the saloon's models: the Exudyn QVM and FVM (static solve, then the
kerb, sensors at every 1 ms step) against scipy's ``lsim`` of the same linear state-space model
on the same recorded road input (the test reference), measured in the same run.

Prints seconds per simulated second and the ratio Exudyn / scipy. Exudyn does more (a
multibody model with a joint, Newton iterations, Python user functions for the road), so the
ratio says what the multibody formulation costs over the bare linear ODE.
"""

from __future__ import annotations

import numpy as np
import scipy.signal as sig
from timing import best  # benchmarks/timing.py (scripts run from benchmarks/)

from models.config.params import PACKAGE_DATA, Params
from models.road.events import STATIONS, Event
from stages.simulate import simulate

REPEAT = 3


def fvm_state_space(v: Params) -> sig.StateSpace:
    """The 7-DoF linear model, as in tests/test_simple_models.py (positions: z, roll, pitch)."""
    a, b = v.quantity("fvm.cg_to_front_axle", "m"), v.quantity("fvm.cg_to_rear_axle", "m")
    w = v.quantity("fvm.half_track", "m")
    pos = {"fl": (a, w), "fr": (a, -w), "rl": (-b, w), "rr": (-b, -w)}
    q = lambda c, f, u: v.quantity(f"fvm.{'front' if c[0] == 'f' else 'rear'}.{f}", u)  # noqa: E731
    M = np.diag(
        [
            v.quantity("fvm.body_mass", "kg"),
            v.quantity("fvm.roll_inertia", "kg m^2"),
            v.quantity("fvm.pitch_inertia", "kg m^2"),
        ]
        + [q(c, "wheel_mass", "kg") for c in STATIONS]
    )
    K, D, B = np.zeros((7, 7)), np.zeros((7, 7)), np.zeros((7, 4))
    for i, c in enumerate(STATIONS):
        T = np.zeros(7)
        T[:3] = [1.0, pos[c][1], -pos[c][0]]
        T[3 + i] = -1.0
        K += q(c, "suspension_stiffness", "N/m") * np.outer(T, T)
        D += q(c, "suspension_damping", "N s/m") * np.outer(T, T)
        K[3 + i, 3 + i] += q(c, "tyre_stiffness", "N/m")
        B[3 + i, i] = q(c, "tyre_stiffness", "N/m")
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((7, 7)), np.eye(7)], [-Mi @ K, -Mi @ D]])
    return sig.StateSpace(A, np.vstack([np.zeros((7, 4)), Mi @ B]), np.eye(14), np.zeros((14, 4)))


def main() -> None:
    v = Params.load(PACKAGE_DATA / "saloon.toml")
    kerb = Event.load("kerb")
    simulate(v, "fvm", kerb)  # warm-up (imports, numba cache)
    for model in ("qvm", "fvm"):
        t_exu = best(lambda model=model: simulate(v, model, kerb), REPEAT)
        print(f"{model}: Exudyn {t_exu / kerb.duration * 1e3:.1f} ms per simulated s")
    ch = simulate(v, "fvm", kerb)
    u = np.stack([ch[f"{c}.road_z"] for c in STATIONS], axis=1)
    system = fvm_state_space(v)
    t_ref = best(lambda: sig.lsim(system, u, ch["time"]), REPEAT)
    t_exu = best(lambda: simulate(v, "fvm", kerb), REPEAT)
    print(
        f"fvm: Exudyn {t_exu:.3f} s, scipy lsim {t_ref:.3f} s for {kerb.duration:g} s at 1 ms: "
        f"ratio Exudyn / lsim = {t_exu / t_ref:.1f}"
    )


if __name__ == "__main__":
    main()

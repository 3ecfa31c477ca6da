"""pyLife's FKM non-linear chain, the peer the strain-life route is checked (tests) and timed
(benchmarks) against: its HCM detector with exact notch solutions (no load binning), its P_RAM
damage parameter and its damage calculator (pyLife 2.x, ``pylife`` of the test extra).

A benchmark, a script run from benchmarks/, loads this file with ``runpy``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def pylife_p_ram(loads: np.ndarray, curve, k_p: float, r_m: float):
    """pyLife's two HCM runs over ``loads`` (elastic notch stress, MPa) with the extended
    Neuber rule (``curve``'s E, K' and n' in MPa, the plastic notch factor ``k_p``), P_RAM of
    the hystereses (steel of ultimate strength ``r_m``, MPa) and the damage calculator on
    ``curve``'s P_RAM Woehler line (an ``fkm_nonlinear.component_curve``): (the recorder's
    collective, the damage calculator)."""
    import pylife.strength.woehler_fkm_nonlinear  # noqa: F401 (registers the accessor)
    from pylife.materiallaws.notch_approximation_law import ExtendedNeuber
    from pylife.strength.damage_parameter import P_RAM
    from pylife.strength.fkm_nonlinear.damage_calculator import DamageCalculatorPRAM
    from pylife.stress.rainflow.fkm_nonlinear import FKMNonlinearDetector
    from pylife.stress.rainflow.recorders import FKMNonlinearRecorder

    rec = FKMNonlinearRecorder()
    det = FKMNonlinearDetector(
        recorder=rec,
        binner=None,
        notch_approximation_law=ExtendedNeuber(curve.E, curve.K_prime, curve.n_prime, k_p),
    )
    det.process_hcm_first(pd.Series(loads))
    det.process_hcm_second(pd.Series(loads))
    dp = P_RAM(rec.collective, pd.Series({"MatGroupFKM": "Steel", "R_m": r_m, "E": curve.E}))
    woehler = pd.Series(
        {"P_RAM_Z": curve.P_RAM_Z, "P_RAM_D": curve.P_RAM_D, "d_1": curve.d_1, "d_2": curve.d_2}
    ).woehler_P_RAM
    return rec.collective, DamageCalculatorPRAM(dp.collective, woehler)

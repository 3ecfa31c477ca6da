"""Damage and life of one channel (``durability damage``): its rainflow cycles by the
stress-life route, or its elastic notch stress signal by the strain-life route.

Each returns the record the command writes: the route's options and data, ``damage`` (per
repeat of the cycles or per pass of the signal, divided by the allowable damage sum D_M) and
``life`` = 1 / damage in repeats (``None`` with ``infinite_life`` true when nothing damages).
"""

from __future__ import annotations

import numpy as np

from stages.fatigue.damage import cycle_damage, life
from stages.fatigue.material import FatigueMaterial
from stages.fatigue.results import finite_life
from stages.fatigue.strain_life import StrainLifeModel, signal_damage


def _with_life(record: dict, damage: float) -> dict:
    lf = finite_life(float(life(damage)))
    return record | {"damage": damage, "life": lf["value"], "infinite_life": lf["infinite"]}


def cycles_life(
    cycle_range: np.ndarray,
    cycle_mean: np.ndarray,
    count: np.ndarray,
    material: FatigueMaterial,
    *,
    miner: str,
    mean_stress: str,
) -> dict:
    """Stress-life: Miner's sum of the cycles (range and mean in Pa, count per repeat) on the
    component's S-N curve with the ``miner`` variant and ``mean_stress`` correction."""
    miner_sum = float(
        cycle_damage(
            cycle_range, cycle_mean, count, material, miner=miner, mean_stress=mean_stress
        ).sum()
    )
    record = {
        "method": "stress-life",
        "material": material.name,
        "mean_stress": mean_stress,
        "miner": miner,
        "miner_sum": miner_sum,
        "allowable_damage_sum": material.allowable_damage_sum,
        "cycles": float(count.sum()),
    }
    return _with_life(record, miner_sum / material.allowable_damage_sum)


def signal_life(signal: np.ndarray, material: str, model: StrainLifeModel) -> dict:
    """Strain-life: the ``signal`` of elastic notch stress (Pa) of ``material`` taken as a pass
    that repeats, through ``model`` (notch rule, HCM, damage parameter)."""
    d, first, hyst = signal_damage(signal, model)
    record = {
        "method": "strain-life",
        "material": material,
        "parameter": model.parameter,
        "notch_rule": model.notch_rule,
        "k_p": model.k_p,
        "allowable_damage_sum": model.allowable_damage_sum,
        "cyclic_data": model.source,
        "damage_first_pass": first,
        "hystereses_per_pass": int(hyst.shape[0]),
        "samples": int(np.asarray(signal).size),
    }
    return _with_life(record, d)

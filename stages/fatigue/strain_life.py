"""The local strain (strain-life) route: elastic notch stress histories -> notch rule ->
Masing/HCM hystereses with material memory -> damage parameter -> Miner sum, over a mission
taken as a sequence of event passes.

**How a mission is sequenced.** A mission of, say, 20 000 kerbs, 100 000 small steps, 1 000
potholes and 846 pave passes is taken as R identical *rounds* (R = the smallest pass count,
rounded down, at least 1: 846); a round holds every event once in the mission file's order, each
as a block of n_e / R consecutive passes (23.6 kerbs, 118 small steps, ...). The HCM state is
periodic under repetition: after one pass of a block the residual stack (the block's extremes
on top of what came before) is the same after every further pass, so every pass after the
first closes the same hystereses. Hence a block of n passes costs two: its damage is
D(pass 1) + (n - 1) D(pass 2), and the state after it is the state after pass 2 (a fractional
n < 1 counts n D(pass 1)). The same holds for the rounds: the first round starts from the
unloaded material (the guideline's first run), the second carries its memory and repeats
identically, so the mission damage is R D(round 2) -- the damage of every mission in service
after the run-in of the first round. So 2 rounds x 2 passes per event are run, plus one pass of
the first event to confirm the last reversal of round 2 (not counted): 17 event passes for a
four-event mission instead of 121 846. Interaction cycles between events (one event's peak
against another's valley) are counted once per round, R times per mission.

Damage per pass of an event (``damage.<event>``) is its share of the mission damage divided by
its passes, so that the mission damage is the sum of passes x damage per pass, as in the
stress-life route.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from models.materials import FatigueData, StrainLifeData
from stages.fatigue.damage_parameter import N_MATERIAL, P_RAM, parameter_code
from stages.fatigue.fkm_nonlinear import component_curve
from stages.fatigue.hcm import plan_damage, run_sequence
from stages.fatigue.notch import rule_code


@dataclass(frozen=True)
class StrainLifeModel:
    """What the strain-life route needs: the material vector (SI) and the choices."""

    parameter: str  # swt | p-ram | morrow
    notch_rule: str  # neuber | glinka
    k_p: float  # plastic notch factor of the extended Neuber rule, 0 = classic
    mp: np.ndarray  # stages.fatigue.damage_parameter material vector, SI
    surface_factor: float  # divides P_SWT / P_RAM
    allowable_damage_sum: float
    ultimate: float  # R_m, Pa (support factor)
    source: str  # where the cyclic data come from

    @property
    def code(self) -> int:
        return parameter_code(self.parameter)


def strain_life_model(
    data: StrainLifeData,
    fatigue: FatigueData,
    parameter: str = "swt",
    notch_rule: str = "neuber",
    k_p: float = 0.0,
) -> StrainLifeModel:
    """The route's model. SWT and Morrow use the material's cyclic and strain-life data;
    P_RAM uses the FKM non-linear guideline's cyclic curve and mean (P_A = 0.5) P_RAM Woehler
    curve estimated from R_m (the guideline's assessment is calibrated with its own estimates),
    with the material's surface factor as K_R,P."""
    code = parameter_code(parameter)
    if parameter == "p-raj":
        raise ValueError("p-raj is assessed by stages.fatigue.fkm_nonlinear only (yet)")
    rule = rule_code(notch_rule)
    mp = np.zeros(N_MATERIAL)
    if code == P_RAM:
        c = component_curve(fatigue.ultimate / 1e6)
        mp[:] = c.vector(rule, k_p, scale=1e6)
        source = (
            f"FKM non-linear guideline 2019 estimates from R_m = {fatigue.ultimate / 1e6:.0f}"
            f" MPa: K' = {c.K_prime:.0f} MPa, n' = {c.n_prime}, P_RAM,Z = {c.P_RAM_Z:.0f} "
            f"MPa, P_RAM,D = {c.P_RAM_D:.0f} MPa"
        )
    else:
        mp[:] = [
            data.E,
            data.K_prime,
            data.n_prime,
            data.sigma_f_prime,
            data.epsilon_f_prime,
            data.b,
            data.c,
            1.0,
            1.0,
            -0.3,
            -0.2,
            0.0,
            rule,
            k_p,
        ]
        source = data.estimated or "materials file [strain_life] table"
    return StrainLifeModel(
        parameter=parameter,
        notch_rule=notch_rule,
        k_p=k_p,
        mp=mp,
        surface_factor=data.surface_factor,
        allowable_damage_sum=data.allowable_damage_sum,
        ultimate=fatigue.ultimate,
        source=source,
    )


@dataclass(frozen=True)
class MissionPlan:
    """The compressed sequence of event passes (see the module's docstring)."""

    rounds: int
    order: tuple[str, ...]
    per_round: dict[str, float]  # passes of each event in one round
    seg_event: np.ndarray  # (n_seg,) index into ``order`` of each segment's event
    weight: np.ndarray  # (n_seg,) passes per mission each segment stands for
    event_of_segment: tuple[str, ...]


def mission_plan(order: list[str], passes: dict[str, float]) -> MissionPlan:
    """Two rounds of blocks of (up to) two passes per event, then the confirming pass."""
    active = [e for e in order if passes[e] > 0]
    if not active:
        raise ValueError("no event with passes in the mission")
    rounds = max(1, math.floor(min(passes[e] for e in active)))
    per_round = {e: passes[e] / rounds for e in active}
    seg, weight, names = [], [], []
    for r in (1, 2):
        for e in active:
            n = per_round[e]
            counted = r == 2
            seg.append(active.index(e))
            names.append(e)
            weight.append(rounds * min(n, 1.0) if counted else 0.0)
            if n > 1.0:
                seg.append(active.index(e))
                names.append(e)
                weight.append(rounds * (n - 1.0) if counted else 0.0)
    seg.append(0)  # confirms round 2's last reversal; not counted
    names.append(active[0])
    weight.append(0.0)
    return MissionPlan(
        rounds=rounds,
        order=tuple(active),
        per_round=per_round,
        seg_event=np.asarray(seg, dtype=np.int64),
        weight=np.asarray(weight),
        event_of_segment=tuple(names),
    )


def mission_damage(
    turning_points: dict[str, tuple[np.ndarray, np.ndarray]],
    passes: dict[str, float],
    order: list[str],
    model: StrainLifeModel,
    support: np.ndarray,
) -> tuple[np.ndarray, dict[str, np.ndarray], MissionPlan]:
    """Per channel: mission damage (divided by the allowable damage sum) and damage per pass of
    each event. ``turning_points[e]`` = (values Pa, CSR offsets over the channels) of one pass
    of event e; ``support`` (n_channels,) the support factor of each channel (>= 1)."""
    plan = mission_plan(order, passes)
    tps = [turning_points[e] for e in plan.order]
    n_ch = tps[0][1].size - 1
    base = np.cumsum([0] + [t[0].size for t in tps])
    tp_all = np.concatenate([t[0] for t in tps]).astype(float)
    offsets = np.stack([t[1].astype(np.int64) + base[i] for i, t in enumerate(tps)])
    divisor = np.asarray(support, dtype=float) * model.surface_factor
    if divisor.shape != (n_ch,):
        raise ValueError("one support factor per channel")
    per_seg = plan_damage(tp_all, offsets, plan.seg_event, model.code, model.mp, divisor)
    scaled = per_seg * plan.weight[None, :] / model.allowable_damage_sum
    per_pass = {}
    for e in order:
        if e not in plan.per_round:
            per_pass[e] = np.zeros(n_ch)
            continue
        cols = [k for k, name in enumerate(plan.event_of_segment) if name == e]
        per_pass[e] = scaled[:, cols].sum(axis=1) / passes[e]
    return scaled.sum(axis=1), per_pass, plan


def signal_damage(
    signal: np.ndarray, model: StrainLifeModel, support: float = 1.0
) -> tuple[float, float, np.ndarray]:
    """One channel of elastic notch stress (Pa) taken as a repeated pass: (damage of a pass in
    the repeated (steady) state, damage of the first pass from the unloaded state, the
    steady pass's hystereses), damages divided by the allowable damage sum."""
    x = np.asarray(signal, dtype=float)
    # pass 1 from the unloaded state, pass 2 the steady one, pass 3 only confirms the last
    # reversal of pass 2 (not counted)
    samples = np.concatenate([[0.0], x, x, x])
    seg = np.concatenate(
        [[0], np.zeros(x.size, np.int64), np.ones(x.size, np.int64), np.full(x.size, 2, np.int64)]
    )
    d, rec = run_sequence(
        samples, seg, 3, False, model.code, model.mp, support * model.surface_factor, True
    )
    dm = model.allowable_damage_sum
    return float(d[1] / dm), float(d[0] / dm), rec[rec[:, 5] == 1]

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
from dataclasses import dataclass, replace

import numpy as np

from models.config.materials import FatigueData, StrainLifeData
from stages.fatigue.damage_parameter import N_MATERIAL, P_RAJ, P_RAM, parameter_code
from stages.fatigue.fkm_nonlinear import CurveRAJ, component_curve, component_curve_raj, raj_life
from stages.fatigue.hcm import plan_damage, run_sequence
from stages.fatigue.notch import rule_code
from stages.fatigue.p_raj import crack_constants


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
    raj: CurveRAJ | None = None  # p-raj: the guideline's curve at n_P = K_R,P = 1 (MPa)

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
    P_RAJ the guideline's cyclic curve and mean P_RAJ Woehler curve from R_m (its P_RAJ,D
    falling with the damage, :mod:`stages.fatigue.p_raj`; the guideline pairs it with the
    Seeger-Beste rule, ``notch_rule="seeger-beste"`` with K_p); P_RAM uses the FKM non-linear guideline's cyclic curve and mean (P_A = 0.5) P_RAM Woehler
    curve estimated from R_m (the guideline's assessment is calibrated with its own estimates),
    with the material's surface factor as K_R,P."""
    code = parameter_code(parameter)
    rule = rule_code(notch_rule)
    if notch_rule == "seeger-beste" and not k_p > 1.0:
        raise ValueError("the Seeger-Beste notch rule needs a plastic notch factor K_p > 1")
    mp = np.zeros(N_MATERIAL)
    raj = None
    if code == P_RAJ:
        raj = component_curve_raj(fatigue.ultimate / 1e6)
        mp[0], mp[1], mp[2] = raj.E * 1e6, raj.K_prime * 1e6, raj.n_prime
        mp[12], mp[13] = rule, k_p
        source = (
            f"FKM non-linear guideline 2019 estimates from R_m = {fatigue.ultimate / 1e6:.0f}"
            f" MPa: K' = {raj.K_prime:.0f} MPa, n' = {raj.n_prime}, P_RAJ,Z = "
            f"{raj.P_RAJ_Z:.0f} MPa, P_RAJ,D = {raj.P_RAJ_D_0:.4f} MPa"
        )
    elif code == P_RAM:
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
        raj=raj,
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
    if model.code == P_RAJ:
        per_seg = _plan_damage_raj(tp_all, offsets, plan, model, divisor)
    else:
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


def _scaled_curve(curve: CurveRAJ, factor: float) -> CurveRAJ:
    """The component P_RAJ curve with the support and surface factors (n_P K_R,P = ``factor``):
    P_RAJ,Z and P_RAJ,D scale by factor^2 (f_RAJ, FKM non-linear 2019, eq. 2.8-22), and a_0
    follows P_RAJ,Z (eq. 2.9-120)."""
    z, d0 = curve.P_RAJ_Z * factor**2, curve.P_RAJ_D_0 * factor**2
    a_0, _ = crack_constants(curve.E, z, curve.d, curve.a_end)
    return replace(curve, P_RAJ_Z=z, P_RAJ_D_0=d0, a_0=a_0)


def _raj_damage(rec: np.ndarray, run: np.ndarray, weights, curve: CurveRAJ) -> tuple:
    """(damage per repetition of the second run's sequence, per-record share of it) of hcm
    records in Pa: the guideline's life x in repetitions (:func:`raj_life`), damage 1 / x,
    split over the second run's records by their 1 / N at the final fatigue limit."""
    r = rec.copy()
    r[:, [0, 1, 6, 7]] /= 1e6
    r[:, 5] = run
    P, dh, x, cycles, infinite = raj_life(r, curve, weights)
    share = np.zeros(rec.shape[0])
    if infinite or not math.isfinite(x):
        return 0.0, share
    if x == 0.0:  # the damage sum reached 1 within the two runs: x in passes of the second
        x = max(cycles, 1.0) / max(float(np.sum(run == 1)), 1.0)
    with np.errstate(divide="ignore"):
        rate = np.where(P > 0.0, (P / curve.P_RAJ_Z) ** (-1.0 / curve.d), 0.0)
    rate = np.where(run == 1, rate * (1.0 if weights is None else weights), 0.0)
    total = rate.sum()
    if total > 0.0:
        share = rate / total
    return 1.0 / x, share


def _plan_damage_raj(tp_all, offsets, plan: MissionPlan, model: StrainLifeModel, divisor):
    """P_RAJ damage per (channel, segment) of the plan: every channel's hystereses over the
    plan (its confirming last pass excluded), round 1 the guideline's first run and round 2,
    each record weighted by the passes its segment stands for in one round, the repeated
    run; the mission damage R / x (x the life in rounds) is returned spread over the
    segments as weight x share / weight, so that ``mission_damage`` sums it back."""
    n_ch = offsets.shape[1] - 1
    n_seg = plan.seg_event.size
    out = np.zeros((n_ch, n_seg))
    w_seg = plan.weight / plan.rounds
    for c in range(n_ch):
        parts, segs = [np.zeros(1)], [np.zeros(1, np.int64)]
        for k, e in enumerate(plan.seg_event):
            x = tp_all[offsets[e, c] : offsets[e, c + 1]]
            parts.append(x)
            segs.append(np.full(x.size, k, np.int64))
        samples, segment = np.concatenate(parts), np.concatenate(segs)
        _, rec = run_sequence(samples, segment, n_seg, False, P_RAJ, model.mp, 1.0, True)
        seg = rec[:, 5].astype(np.int64)
        keep = seg < n_seg - 1
        rec, seg = rec[keep], seg[keep]
        if rec.shape[0] == 0:
            continue
        run = (plan.weight[seg] > 0).astype(float)
        d_round, share = _raj_damage(rec, run, w_seg[seg], _scaled_curve(model.raj, divisor[c]))
        d_mission = plan.rounds * d_round
        for k in range(n_seg):
            if plan.weight[k] > 0:
                out[c, k] = d_mission * share[seg == k].sum() / plan.weight[k]
    return out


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
    if model.code == P_RAJ:
        # the guideline's two runs (passes 1 and 2); damage of a pass 1 / x, x its life in passes
        two = rec[rec[:, 5] < 2]
        curve = _scaled_curve(model.raj, support * model.surface_factor)
        d_pass, _ = _raj_damage(two, two[:, 5].copy(), None, curve)
        r = two.copy()
        r[:, [0, 1, 6, 7]] /= 1e6
        _, dh, _, _, _ = raj_life(r, curve)
        return float(d_pass / dm), float(dh[two[:, 5] == 0].sum() / dm), rec[rec[:, 5] == 1]
    return float(d[1] / dm), float(d[0] / dm), rec[rec[:, 5] == 1]

"""The compiled Miner sum (``channel_damage``, ``channel_damage_supported``) against a reference
of its own: the mean-stress rules, the S-N curve's Miner variants and the Miner sum written out
in numpy from their sources (not the stage's ``equivalent_amplitude`` or ``SNCurve``), over every
rule and variant, integer and fractional slopes, with and without support factors; plus a
worked example by hand."""

from __future__ import annotations

import dataclasses

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from models.config.params import PACKAGE_DATA, Params
from stages.fatigue import MEAN_STRESS_METHODS, MINER_VARIANTS, fatigue_material
from stages.fatigue.damage import CHUNK_CYCLES, channel_damage, channel_damage_supported

STEEL = fatigue_material(Params.load(PACKAGE_DATA / "materials.toml"), "steel")
# a fractional slope sends the S-N curve through pow, an integer one through repeated products
MATERIALS = {
    "k=5": STEEL,
    "k=5.5": dataclasses.replace(STEEL, basquin_slope=5.5),
    "k=3": dataclasses.replace(STEEL, basquin_slope=3.0, mean_stress_sensitivity=0.4),
}


# -- the reference: each rule written out from its source, not the stage's own numpy -----------
def reference_amplitude(sa, sm, rule, material):
    """S_a,eq (Pa), the fully reversed amplitude equivalent to cycles of amplitude ``sa`` and
    mean ``sm`` (Pa), from the rules' sources:

    - Goodman (1899): S_a / (1 - S_m / R_m); Gerber (1874): S_a / (1 - (S_m / R_m)^2);
      Soderberg (1939): S_a / (1 - S_m / R_e). A compressive mean takes no credit (S_a), a
      mean at or beyond the static strength (denominator <= 0) is an infinite amplitude.
    - Smith, Watson, Topper (1970): P_SWT = sqrt(S_max S_a), S_max = S_m + S_a; 0 (no damage)
      where S_max <= 0.
    - FKM guideline (6th ed. 2012, 4.4.2.2, overload case F2, sensitivity M) by the stress ratio
      R = (S_m - S_a) / (S_m + S_a): range I, R > 1 (S_m < -S_a): S_a (1 - M); range II,
      R <= 0 (|S_m| <= S_a): S_a + M S_m; range III, 0 < R < 0.5 (S_a < S_m < 3 S_a):
      (1 + M) / (1 + M / 3) (S_a + M S_m / 3); range IV, R >= 0.5: 3 S_a (1 + M)^2 / (3 + M).
    """
    if rule == "none":
        return sa.copy()
    if rule in ("goodman", "gerber", "soderberg"):
        strength = material.yield_strength if rule == "soderberg" else material.ultimate
        power = 2 if rule == "gerber" else 1
        eq = sa.copy()
        tensile = sm > 0.0
        denominator = 1.0 - (sm[tensile] / strength) ** power
        with np.errstate(divide="ignore"):
            eq[tensile] = np.where(denominator > 0.0, sa[tensile] / denominator, np.inf)
        return eq
    if rule == "swt":
        s_max = sm + sa
        eq = np.zeros_like(sa)
        live = s_max > 0.0
        eq[live] = np.sqrt(s_max[live] * sa[live])
        return eq
    assert rule == "fkm", rule
    m = material.mean_stress_sensitivity
    eq = 3.0 * sa * (1.0 + m) ** 2 / (3.0 + m)  # range IV, then the others over it
    iii = sm < 3.0 * sa
    eq[iii] = (1.0 + m) * (sa[iii] + m * sm[iii] / 3.0) / (1.0 + m / 3.0)
    ii = sm <= sa
    eq[ii] = sa[ii] + m * sm[ii]
    i = sm < -sa
    eq[i] = sa[i] * (1.0 - m)
    return eq


def reference_damage_per_cycle(amplitude, material, miner):
    """1 / N of each amplitude (Pa) on the component's S-N curve: Basquin's line
    N = N_D (S_a / S_D)^-k at and above the knee S_D; below it the slope of the Miner variant
    (Haibach, "Betriebsfestigkeit", 3rd ed. 2006, 6.2): elementary k, modified after Haibach
    2 k - 1, original none (no damage below the knee)."""
    k = material.basquin_slope
    s = amplitude / material.component_fatigue_strength
    d = np.zeros_like(s)
    above = s >= 1.0
    with np.errstate(over="ignore"):
        d[above] = s[above] ** k / material.knee_cycles
        below = ~above
        if miner == "elementary":
            d[below] = s[below] ** k / material.knee_cycles
        elif miner == "haibach":
            d[below] = s[below] ** (2.0 * k - 1.0) / material.knee_cycles
        else:
            assert miner == "original", miner
    return d


def numpy_miner(r, mean, count, offsets, material, support, miner, mean_stress):
    """Per channel: the Miner sum D = sum of n_i / N_i over its entries (Palmgren 1924, Miner
    1945), S_a = range / 2, the support factor dividing the equivalent amplitude (it raises the
    component's strength by that factor, FKM guideline);
    a zero count adds nothing, even beyond the static strength."""
    damage = np.zeros(offsets.size - 1)
    for c, (start, stop) in enumerate(zip(offsets[:-1], offsets[1:])):
        n = count[start:stop]
        eq = reference_amplitude(0.5 * r[start:stop], mean[start:stop], mean_stress, material)
        per_cycle = reference_damage_per_cycle(eq / support[c], material, miner)
        damage[c] = np.sum(n[n > 0.0] * per_cycle[n > 0.0])
    return damage


def assert_kernel_equals_reference(r, mean, count, offsets, material, support, miner, rule, msg):
    """The compiled sums against :func:`numpy_miner`: 1e-12 per channel (the order of the sums
    and of a few products differ), inf at the same channels."""
    got = channel_damage_supported(
        r, mean, count, offsets, material, support, miner=miner, mean_stress=rule
    )
    want = numpy_miner(r, mean, count, offsets, material, support, miner, rule)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0.0, err_msg=msg)
    assert np.array_equal(np.isinf(got), np.isinf(want)), msg
    return got


def edge_cycles(material):
    """Entries on every boundary of the formulas, as (range, mean) pairs (Pa), for a channel
    of support 1 or 2 (powers of two divide exactly): the knee (S_a,eq = S_D n exactly, mean
    0 for every rule), the FKM ranges' limits (S_m = -S_a, S_a, 3 S_a), SWT's S_max = 0, the
    static strength of Goodman, Gerber and Soderberg (denominator 0, and beyond), zero
    range, a negative mean."""
    sd = material.component_fatigue_strength
    sa = 0.8 * sd
    pairs = [
        (2.0 * sd, 0.0),  # knee with support 1
        (4.0 * sd, 0.0),  # knee with support 2
        (2.0 * sa, -sa),
        (2.0 * sa, sa),
        (2.0 * sa, 3.0 * sa),
        (2.0 * sa, -2.0 * sa),
        (2.0 * sa, 5.0 * sa),
        (2.0 * sa, material.ultimate),
        (2.0 * sa, material.yield_strength),
        (2.0 * sa, 1.3 * material.ultimate),
        (0.0, 0.0),
        (0.0, -100e6),
        (2.0 * sa, -0.7 * material.ultimate),
        (2.0 * np.nextafter(sd, 0.0), 0.0),  # just below the knee
    ]
    return np.array(pairs).T


def sweep_case(rng, material, *, n_channels=300):
    """Channels of 0 to 200 entries (empty ones first, last and between), ranges up to 2.5 R_m
    (beyond the static strength), means of either sign up to 1.5 R_m, counts 0, 0.5, 1, 2;
    two channels of the edge entries with support 1 and 2; the support factors 1 to 1.6."""
    sizes = rng.integers(0, 200, n_channels)
    sizes[[0, 7, -1]] = 0
    sizes[3] = 2 * CHUNK_CYCLES + 11  # a channel longer than a task
    r_m = material.ultimate
    n = int(sizes.sum())
    r = np.abs(rng.standard_normal(n)) * 0.4 * r_m
    r[rng.random(n) < 0.02] = rng.random() * 2.5 * r_m
    mean = rng.standard_normal(n) * 0.3 * r_m
    mean[rng.random(n) < 0.02] = 1.5 * r_m
    count = rng.choice([0.0, 0.5, 1.0, 2.0], n, p=[0.1, 0.3, 0.5, 0.1])
    er, em = edge_cycles(material)
    r = np.concatenate([r, er, er])
    mean = np.concatenate([mean, em, em])
    count = np.concatenate([count, np.ones(2 * er.size)])
    sizes = np.concatenate([sizes, [er.size, er.size]])
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    support = 1.0 + 0.6 * rng.random(sizes.size)
    support[-2:] = [1.0, 2.0]
    return r, mean, count, offsets, support


@pytest.mark.parametrize("label", sorted(MATERIALS))
def test_kernel_equals_the_numpy_formulas_over_every_rule_and_variant(label):
    """1e-12 per channel (measured: a few 1e-16), inf where a counted cycle is beyond the
    static strength; 0 for empty channels."""
    material = MATERIALS[label]
    rng = np.random.default_rng(sorted(MATERIALS).index(label) + 40)
    r, mean, count, offsets, support = sweep_case(rng, material)
    ones = np.ones(support.size)
    for mean_stress in MEAN_STRESS_METHODS:
        for miner in MINER_VARIANTS:
            for sup in (ones, support):
                case = f"{mean_stress}/{miner}/{'ones' if sup is ones else 'support'}"
                got = assert_kernel_equals_reference(
                    r, mean, count, offsets, material, sup, miner, mean_stress, case
                )
                assert got[0] == got[7] == got[-3] == 0.0, case
            plain = channel_damage(
                r, mean, count, offsets, material, miner=miner, mean_stress=mean_stress
            )
            np.testing.assert_array_equal(
                plain,
                channel_damage_supported(
                    r, mean, count, offsets, material, ones, miner=miner, mean_stress=mean_stress
                ),
            )
    # the sweep reaches the branches it means to: cycles beyond the static strength (Goodman)
    gm = channel_damage(r, mean, count, offsets, material, mean_stress="goodman")
    assert np.isinf(gm).any() and np.isfinite(gm).any()


def test_edge_entries_one_by_one():
    """Each boundary entry alone in its channel, support 1 and 2: equal to the formulas."""
    for label, material in MATERIALS.items():
        er, em = edge_cycles(material)
        for sup in (1.0, 2.0):
            offsets = np.arange(er.size + 1, dtype=np.int64)
            support = np.full(er.size, sup)
            for mean_stress in MEAN_STRESS_METHODS:
                for miner in MINER_VARIANTS:
                    assert_kernel_equals_reference(
                        er,
                        em,
                        np.ones(er.size),
                        offsets,
                        material,
                        support,
                        miner,
                        mean_stress,
                        f"{label}/{mean_stress}/{miner}/{sup}",
                    )


def test_a_worked_example_by_hand():
    """Steel (S_D = 450 MPa x 0.69, N_D = 1e6, k = 5), no mean stress: a cycle of amplitude
    2 S_D does 2^5 / 1e6, half a cycle of S_D / 2 does 0.5 x 2^-9 / 1e6 (Haibach, k2 = 9),
    nothing under Miner original, 0.5 x 2^-5 / 1e6 under Miner elementary."""
    sd = 450e6 * 0.69
    r = np.array([4.0 * sd, sd])
    mean = np.zeros(2)
    count = np.array([1.0, 0.5])
    offsets = np.array([0, 2])
    want = {
        "haibach": 32e-6 + 0.5 * 2.0**-9 / 1e6,
        "original": 32e-6,
        "elementary": 32e-6 + 0.5 * 2.0**-5 / 1e6,
    }
    for miner, d in want.items():
        got = channel_damage(r, mean, count, offsets, STEEL, miner=miner, mean_stress="none")
        np.testing.assert_allclose(got, [d], rtol=1e-14)
    # a support factor 2 halves every amplitude: 1 / 1e6 + 0.5 x 4^-9 / 1e6
    got = channel_damage_supported(
        r, mean, count, offsets, STEEL, np.array([2.0]), miner="haibach", mean_stress="none"
    )
    np.testing.assert_allclose(got, [1e-6 + 0.5 * 4.0**-9 / 1e6], rtol=1e-14)


def test_support_is_the_scaled_stress_for_homogeneous_rules():
    """FKM, SWT and none are homogeneous of degree 1 in (S_a, S_m): dividing the amplitude by
    n equals dividing the cycle's range and mean by n."""
    rng = np.random.default_rng(3)
    r, mean, count, offsets, support = sweep_case(rng, STEEL, n_channels=80)
    owner = np.repeat(np.arange(support.size), np.diff(offsets))
    for mean_stress in ("fkm", "swt", "none"):
        a = channel_damage_supported(
            r, mean, count, offsets, STEEL, support, mean_stress=mean_stress
        )
        b = channel_damage(
            r / support[owner],
            mean / support[owner],
            count,
            offsets,
            STEEL,
            mean_stress=mean_stress,
        )
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=0.0, err_msg=mean_stress)


def test_sums_in_index_order_on_any_number_of_threads_and_offsets_not_from_zero():
    """The channel sums are sequential in index order: the same bits on 1 and 2 threads; CSR
    offsets that start inside the arrays read only their own entries."""
    rng = np.random.default_rng(8)
    r, mean, count, offsets, support = sweep_case(rng, STEEL)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = channel_damage_supported(r, mean, count, offsets, STEEL, support)
    finally:
        numba.set_num_threads(threads)
    np.testing.assert_array_equal(
        one, channel_damage_supported(r, mean, count, offsets, STEEL, support)
    )
    sub = offsets[10:40]
    got = channel_damage(r, mean, count, sub, STEEL)
    np.testing.assert_array_equal(got, channel_damage(r, mean, count, offsets, STEEL)[10:39])


@settings(max_examples=60, deadline=None)
@given(
    data=st.lists(
        st.tuples(
            st.floats(0.0, 3000e6),
            st.floats(-1500e6, 1500e6),
            st.sampled_from([0.0, 0.5, 1.0, 3.0]),
        ),
        max_size=40,
    ),
    cuts=st.lists(st.integers(0, 40), max_size=5),
    mean_stress=st.sampled_from(MEAN_STRESS_METHODS),
    miner=st.sampled_from(MINER_VARIANTS),
    label=st.sampled_from(sorted(MATERIALS)),
    sup=st.floats(1.0, 3.0),
)
def test_kernel_equals_the_numpy_formulas_on_any_cycles(data, cuts, mean_stress, miner, label, sup):
    material = MATERIALS[label]
    arr = np.array(data, dtype=float).reshape(-1, 3)
    offsets = np.unique(np.clip([0, *cuts, arr.shape[0]], 0, arr.shape[0])).astype(np.int64)
    support = np.full(offsets.size - 1, sup)
    assert_kernel_equals_reference(
        arr[:, 0], arr[:, 1], arr[:, 2], offsets, material, support, miner, mean_stress, ""
    )


def test_bad_arguments_are_refused():
    r = np.ones(3)
    offsets = np.array([0, 3])
    with pytest.raises(ValueError, match="mean-stress method"):
        channel_damage(r, r, r, offsets, STEEL, mean_stress="walker")
    with pytest.raises(ValueError, match="Miner variant"):
        channel_damage(r, r, r, offsets, STEEL, miner="corten")
    with pytest.raises(ValueError, match="one factor per channel"):
        channel_damage_supported(r, r, r, offsets, STEEL, np.ones(2))
    with pytest.raises(ValueError, match="offsets"):
        channel_damage(r, r, r, np.array([0, 4]), STEEL)
    assert channel_damage(r, r, r, np.array([0]), STEEL).shape == (0,)


# -- the strain-life kernels: the notch rule's point carries its strain -------------------------


@pytest.mark.parametrize("rule, k_p", [(0, 0.0), (0, 1.6), (1, 0.0), (2, 1.6)])
def test_notch_point_strain_is_the_cyclic_curve_of_its_stress(rule, k_p):
    """notch_point's strain (Newton's plastic term carried over the last step) against
    ro_strain of its stress: 1e-15; Neuber's product sigma eps against L^2 / E (classic) or
    L K_p eps(L / K_p) (extended), Glinka's energy against L^2 / 2E: 1e-13 (the root's
    tolerance), over elastic to far plastic loads of either sign."""
    from stages.fatigue.notch import notch_point, notch_stress, ro_strain

    E, K, n = 206e9, 1184e6, 0.187
    for load in np.concatenate([-np.geomspace(1e5, 3e9, 60), np.geomspace(1e5, 3e9, 60)]):
        s, e = notch_point(load, E, K, n, rule, k_p)
        assert s == notch_stress(load, E, K, n, rule, k_p)
        assert np.sign(s) == np.sign(e) == np.sign(load)
        np.testing.assert_allclose(e, ro_strain(s, E, K, n), rtol=1e-15)
        a, sa, ea = abs(load), abs(s), abs(e)
        if rule == 0:
            rhs = a * a / E if k_p == 0.0 else a * k_p * ro_strain(a / k_p, E, K, n)
            np.testing.assert_allclose(sa * ea, rhs, rtol=1e-13)
        elif rule == 1:
            energy = sa * sa / (2 * E) + sa / (1 + n) * (sa / K) ** (1 / n)
            np.testing.assert_allclose(energy, a * a / (2 * E), rtol=1e-13)

"""Rainflow counting against ASTM E1049-85's worked example and the `rainflow` package."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest
import rainflow

from models.formats.csv_table import read_csv_table
from models.signal.rainflow_matrix import histogram_edges, range_mean_histogram
from pipeline.cli import main
from stages.rainflow import count_cycles


def _multiset(r, m, c):
    return sorted(zip(np.asarray(r).tolist(), np.asarray(m).tolist(), np.asarray(c).tolist()))


def _aggregate(r, m, c, ndigits=9):
    out: dict = defaultdict(float)
    for ri, mi, ci in zip(r, m, c):
        out[(round(ri, ndigits), round(mi, ndigits))] += ci
    return {k: v for k, v in out.items() if v}


def test_astm_e1049_worked_example():
    # ASTM E1049-85 (2011), Fig. 6 / Table 4 of 5.4.4: ranges 3 (0.5), 4 (1.5), 6 (0.5),
    # 8 (1.0), 9 (0.5).
    cyc = count_cycles(np.array([-2, 1, -3, 5, -1, 3, -4, 4, -2], dtype=float))
    by_range: dict = defaultdict(float)
    for r, c in zip(cyc.range, cyc.count):
        by_range[r] += c
    assert dict(by_range) == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}
    # the one full cycle is the (-1, 3) loop: range 4, mean 1; all else are half cycles
    full = cyc.count == 1.0
    assert _multiset(cyc.range[full], cyc.mean[full], cyc.count[full]) == [(4.0, 1.0, 1.0)]


@pytest.mark.parametrize("kind", ["integers", "normal"])
def test_identical_to_rainflow_package_on_random_signals(kind):
    rng = np.random.default_rng(12)
    for _ in range(400):
        n = int(rng.integers(2, 300))
        # small integers give many repeated samples and ties of ranges (the hard cases)
        x = (
            rng.integers(-6, 7, n).astype(float)
            if kind == "integers"
            else rng.standard_normal(n) * 100e6
        )
        cyc = count_cycles(x)
        ref = [(r, m, c) for r, m, c, _, _ in rainflow.extract_cycles(x)]
        # identical cycles: same ranges, means and counts, bit for bit
        assert _multiset(cyc.range, cyc.mean, cyc.count) == sorted(ref)


def test_repeated_and_non_turning_samples_count_like_their_turning_points():
    x = np.array([0, 0, 2, 2, 2, 3, 1, 1, -4, -2, -1, -1, 5, 5, 4, 2, 2], dtype=float)
    turning = np.array([0, 3, -4, 5, 2], dtype=float)
    a, b = count_cycles(x), count_cycles(turning)
    assert _multiset(a.range, a.mean, a.count) == _multiset(b.range, b.mean, b.count)
    ref = [(r, m, c) for r, m, c, _, _ in rainflow.extract_cycles(x)]
    assert _multiset(a.range, a.mean, a.count) == sorted(ref)
    # constant and two-sample signals
    assert count_cycles(np.zeros(10)).range.tolist() == [0.0]
    assert _multiset(*count_cycles(np.array([1.0, 4.0]))[:3]) == [(3.0, 2.5, 0.5)]


def test_residue_half_cycles_are_the_astm_default():
    x = np.array([0, 5, -5, 10, -10, 3, -2, 1], dtype=float)  # diverging then converging
    cyc = count_cycles(x)
    assert np.all(cyc.count == 0.5)
    assert cyc.count.sum() == pytest.approx(0.5 * 7)


def test_residue_repeated_equals_the_periodic_history():
    """Closing the residue = counting the history repeated: rotate it to start and end at its
    highest peak and count that with the reference package (ASTM's advice for repeating
    histories), which then leaves only a matching pair of half cycles."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        x = rng.integers(-20, 21, int(rng.integers(3, 120))).astype(float)
        k = int(np.argmax(x))
        periodic = np.concatenate([x[k:], x[:k], x[k : k + 1]])
        ref = _aggregate(*zip(*[(r, m, c) for r, m, c, _, _ in rainflow.extract_cycles(periodic)]))
        got = count_cycles(x, residue="repeated")
        assert _aggregate(got.range, got.mean, got.count) == ref
        # and the total damage-relevant content is all full cycles
        assert got.count.sum() == pytest.approx(sum(ref.values()))


def test_channels_in_parallel_equal_one_by_one():
    rng = np.random.default_rng(5)
    signals = [rng.standard_normal(int(rng.integers(0, 500))) for _ in range(64)]
    offsets = np.concatenate([[0], np.cumsum([s.size for s in signals])])
    for policy in ("half", "repeated"):
        allc = count_cycles(np.concatenate(signals), offsets, residue=policy)
        for c, s in enumerate(signals):
            one = count_cycles(s, residue=policy)
            sl = slice(allc.offsets[c], allc.offsets[c + 1])
            assert _multiset(allc.range[sl], allc.mean[sl], allc.count[sl]) == _multiset(
                one.range, one.mean, one.count
            )


def test_histogram_holds_every_cycle():
    rng = np.random.default_rng(1)
    cyc = count_cycles(rng.standard_normal(2000))
    re_, me_ = histogram_edges(cyc.range, cyc.mean, 16)
    h = range_mean_histogram(cyc.range, cyc.mean, cyc.count, re_, me_)
    assert h.shape == (16, 16)
    assert h.sum() == pytest.approx(cyc.count.sum(), rel=1e-12)


def test_signal_contract_writes_range_mean_count(tmp_path):
    sig = tmp_path / "strain.csv"
    sig.write_text(
        "time,stress\n"
        + "".join(f"{i * 0.01},{v}\n" for i, v in enumerate([-2, 1, -3, 5, -1, 3, -4, 4, -2]))
    )
    out = tmp_path / "cycles.csv"
    assert main(["--quiet", "rainflow", "--signal", f"{sig}:stress", "--out", str(out)]) == 0
    table = read_csv_table(out)
    assert list(table) == ["range", "mean", "count"]
    assert table["count"].sum() == pytest.approx(4.0)
    ref = [(r, m, c) for r, m, c, _, _ in rainflow.extract_cycles([-2, 1, -3, 5, -1, 3, -4, 4, -2])]
    assert _multiset(table["range"], table["mean"], table["count"]) == sorted(ref)


@pytest.mark.parametrize(
    "content, spec_suffix",
    [
        ("stress\n1.0\nabc\n3.0\n", ""),  # text in a data row
        ("stress\n1.0\nnan\n3.0\n", ""),  # NaN
        ("stress\n1.0\n", ""),  # fewer than two samples
        ("a,b\n1,2\n3,4\n", ""),  # several columns, none named
        ("a,b\n1,2\n3,4\n", ":c"),  # an unknown column
    ],
)
def test_bad_signal_exits_2_with_one_line_and_writes_nothing(
    tmp_path, capsys, content, spec_suffix
):
    sig = tmp_path / "sig.csv"
    sig.write_text(content)
    out = tmp_path / "cycles.csv"
    assert main(["--quiet", "rainflow", "--signal", f"{sig}{spec_suffix}", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sig.csv" in err[0]
    assert list(tmp_path.iterdir()) == [sig]

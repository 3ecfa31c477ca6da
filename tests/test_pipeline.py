"""The whole default chain, small: the shipped arm with few modes, the mission's four events cut
short, QVM and FVM, through `durability run` (study 1 included: its saloon runs are fast).

Checks that every artifact of the plan exists, that the contract files hold what they promise,
and that the numbers agree across stages:
- rainflow: the critical node's stored cycles equal an independent count (the ``rainflow``
  package) of its stored turning points;
- stress: the critical node's turning points bound its equivalent stress recomputed from the
  stress modes and the simulation's modal coordinates (abs-max principal, numpy eigvalsh);
- fatigue: the damage per node equals the Miner sum recomputed from the stored cycles of every
  event, weighted by the mission's passes; summary and report agree with it.
"""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser

import meshio
import numpy as np
import pytest
import rainflow as rainflow_ref

from fe_meshes import box_tet10, surface_triangles
from models.config.params import PACKAGE_DATA, Params
from pipeline.artifacts import read_npz
from pipeline.cli import main
from pipeline.plan import Artifacts, default_plan, load_run
from pipeline.runner import PROJECT_ROOT, is_stale
from stages.fatigue import fatigue_material

EVENTS = PROJECT_ROOT / "models" / "events"
# Short versions of the mission's events: the same roads, started close to their feature
# (values in the units the event files use for these fields).
SHORT = {
    "kerb": {"position": 0.05, "duration": 0.25},
    "kerb-3mm": {"position": 0.05, "duration": 0.25},
    "pothole": {"position": 0.05, "pothole_length": 100, "duration": 0.25},
    "pave": {"length": 4, "position": 0.2, "duration": 0.25},
    "belgian-block": {"length": 10.2, "position": 0.2, "duration": 0.25},
}
MODES = 6  # the inertia-relief basis's least (its six vectors, no normal mode)
# two of the strength cases (a service case on a stop, a misuse case with its buckling factor):
# the default run solves every case of models/load_cases.toml, 5-20 s each on the shipped arm
CASES = ("top-out", "kerb-strike")


class _Images(HTMLParser):
    def __init__(self):
        super().__init__()
        self.src: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.src += [v for k, v in attrs if k == "src"]


def _shorten(name: str, text: str) -> str:
    for field, value in SHORT[name].items():
        text, n = re.subn(
            rf"^{field} = {{ value = [^,]+,", f"{field} = {{ value = {value},", text, flags=re.M
        )
        assert n == 1, f"{name}.toml: field {field} not found"
    return text


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("chain")
    events = tmp / "events"
    events.mkdir()
    for name in SHORT:
        (events / f"{name}.toml").write_text(_shorten(name, (EVENTS / f"{name}.toml").read_text()))
    # the customer mission's events, shortened (the default run's schedule is tested in its bytes)
    text = (PACKAGE_DATA / "runs" / "customer.toml").read_text()
    text = re.sub(r"^events_dir = .*$", f'events_dir = "{events}"', text, flags=re.M)
    text = re.sub(r"^modes = \d+", f"modes = {MODES}", text, flags=re.M)
    cases = re.split(r"^(?=\[cases\.)", (PACKAGE_DATA / "load_cases.toml").read_text(), flags=re.M)
    keep = [c for c in cases[1:] if c.split("]")[0][len("[cases.") :] in CASES]
    (tmp / "load_cases.toml").write_text(cases[0] + "".join(keep))
    text = re.sub(
        r"^(events_dir = .*)$", rf'\1\nload_cases = "{tmp / "load_cases.toml"}"', text, flags=re.M
    )
    run = tmp / "run.toml"
    run.write_text(text)
    build = tmp / "build"
    config = load_run(run)
    a = Artifacts(build, config)
    assert main(["--quiet", "run", "--run", str(run), "--build", str(build)]) == 0
    return config, a, default_plan(config, build)


def test_every_artifact_exists(chain):
    config, a, steps = chain
    for s in steps:
        for out in s.outputs:
            assert out.exists(), f"{s.name}: {out} missing"
    assert not any(is_stale(s) for s in steps)  # a rerun would do nothing


def test_contract_summary_and_vtu(chain):
    config, a, _ = chain
    summary = json.loads(a.summary.read_text())
    for m in config.models:
        fat = read_npz(a.damage(m))
        s = summary[m]
        assert s["critical_node"] == int(fat["critical_node"])
        assert s["damage"] == pytest.approx(float(fat["damage"].max()), rel=1e-12)
        km = float(fat["mission_distance"]) / 1e3
        assert s["life_km"] == pytest.approx(km / s["damage"], rel=1e-12)
        vtu = meshio.read(a.damage_vtu(m))
        d = vtu.point_data["damage"]
        assert d[s["critical_node"]] == pytest.approx(s["damage"], rel=1e-6)
        assert np.nanmax(d) == pytest.approx(s["damage"], rel=1e-6)
        safety = vtu.point_data["static_safety"]
        assert s["min_static_safety"] == pytest.approx(float(np.nanmin(safety)), rel=1e-6)
        assert s["min_static_safety"] == pytest.approx(float(fat["static_safety"].min()), rel=1e-12)
        assert s["method"] == "strain-life"
    assert "Infinity" not in a.summary.read_text() and "NaN" not in a.summary.read_text()
    ratio = summary["ratio_qvm_fvm"]["mission"]
    assert ratio == pytest.approx(summary["qvm"]["damage"] / summary["fvm"]["damage"], rel=1e-12)


def _fkm_support(G, mat):
    """n_sigma(G) of the FKM guideline, G in 1/m (written out here, not the stage's)."""
    g, r = G * 1e-3, mat.ultimate / mat.support_b_G
    return np.where(
        g <= 0.1,
        1 + g * 10 ** -(mat.support_a_G - 0.5 + r),
        np.where(
            g <= 1,
            1 + np.sqrt(g) * 10 ** -(mat.support_a_G + r),
            1 + g**0.25 * 10 ** -(mat.support_a_G + r),
        ),
    )


def _miner(rng, mean, count, offsets, mat, support):
    """Miner sum per channel / D_M: FKM mean-stress factor over its four R regimes, the
    amplitude over the support factor, S-N curve with Haibach's slope 2k - 1 below the knee."""
    sa, sm, m = rng / 2, mean, mat.mean_stress_sensitivity
    s_eq = np.select(
        [sm < -sa, sm <= sa, sm < 3 * sa],
        [sa * (1 - m), sa + m * sm, (1 + m) * (sa + m * sm / 3) / (1 + m / 3)],
        3 * sa * (1 + m) ** 2 / (3 + m),
    )
    ch = np.repeat(np.arange(offsets.size - 1), np.diff(offsets))
    x = s_eq / support[ch] / (mat.fatigue_strength * mat.surface_factor * mat.size_factor)
    k = mat.basquin_slope
    per_cycle = np.where(x >= 1, x**k, x ** (2 * k - 1)) / mat.knee_cycles
    return (
        np.bincount(ch, weights=count * per_cycle, minlength=offsets.size - 1)
        / mat.allowable_damage_sum
    )


def test_damage_equals_miner_sum_of_stored_cycles(chain):
    """Fatigue stage against the cycles artifacts: the stress-life damage kept beside the
    strain-life result, D_node = sum_e passes_e sum_cycles n/N / D_M, with the support factor of
    each node's stored stress gradient; the mission damage = sum of passes x damage per pass."""
    config, a, _ = chain
    materials = PACKAGE_DATA / "materials.toml"
    # the arm's material: reduce's, which the flex artifact carries to the fatigue stage
    material = fatigue_material(Params.load(materials), config.options["reduce"]["material"])
    prov = json.loads(a.damage("qvm").with_suffix(".json").read_text())["options"]
    assert prov["method"] == "strain-life" and prov["miner"] == "haibach"
    assert prov["mean_stress"] == "fkm"
    for m in config.models:
        fat = read_npz(a.damage(m))
        support = _fkm_support(fat["stress_gradient"], material)
        np.testing.assert_allclose(fat["alternative.support_factor"], support, rtol=1e-12)
        assert np.all(fat["stress_gradient"] >= 0) and np.any(fat["stress_gradient"] > 0)
        total, strain_total = np.zeros_like(fat["damage"]), np.zeros_like(fat["damage"])
        for e in config.events:
            cyc = read_npz(a.cycles(m, e))
            n_planes = int(cyc["channel_plane"].max()) + 1
            per_channel = _miner(
                cyc["range"],
                cyc["mean"],
                cyc["count"],
                cyc["offsets"],
                material,
                np.repeat(support, n_planes),
            )
            per_node = per_channel.reshape(-1, n_planes).max(axis=1)
            np.testing.assert_allclose(fat[f"alternative.damage.{e}"], per_node, rtol=1e-12, atol=0)
            total += float(fat[f"passes.{e}"]) * per_node
            strain_total += float(fat[f"passes.{e}"]) * fat[f"damage.{e}"]
        np.testing.assert_allclose(fat["alternative.damage"], total, rtol=1e-10, atol=0)
        np.testing.assert_allclose(fat["damage"], strain_total, rtol=1e-10, atol=0)
        with np.errstate(divide="ignore"):
            safety = material.yield_strength / fat["max_equivalent_stress"]
        np.testing.assert_allclose(fat["static_safety"], safety, rtol=1e-12)


def test_critical_cycles_and_stress_across_stages(chain):
    """Critical node: cycles = independent rainflow count of its turning points; its turning
    points' extremes = the equivalent stress recomputed from stress modes x modal_q."""
    config, a, _ = chain
    flex = read_npz(a.flex, required=("stress_modes",))
    for m in config.models:
        fat = read_npz(a.damage(m))
        node = int(fat["critical_node"])
        for e in config.events:
            tp = fat[f"critical.turning_points.{e}"]
            ref = sorted(
                (round(r, 3), round(mn, 3), c) for r, mn, c, _, _ in rainflow_ref.extract_cycles(tp)
            )
            ours = sorted(
                (round(r, 3), round(mn, 3), c)
                for r, mn, c in zip(
                    fat[f"critical.range.{e}"],
                    fat[f"critical.mean.{e}"],
                    fat[f"critical.count.{e}"],
                )
            )
            assert ours == ref
            sim = read_npz(a.sim(m, e), required=("arm.modal_q",))
            sigma = np.einsum("cj,tj->tc", flex["stress_modes"][node], sim["arm.modal_q"])
            t = np.zeros((sigma.shape[0], 3, 3))
            (t[:, 0, 0], t[:, 1, 1], t[:, 2, 2], t[:, 1, 2], t[:, 0, 2], t[:, 0, 1]) = sigma.T
            t[:, 2, 1], t[:, 2, 0], t[:, 1, 0] = t[:, 1, 2], t[:, 0, 2], t[:, 0, 1]
            p = np.linalg.eigvalsh(t)
            absmax = np.where(np.abs(p[:, 2]) >= np.abs(p[:, 0]), p[:, 2], p[:, 0])
            scale = np.abs(absmax).max()
            assert tp.max() == pytest.approx(absmax.max(), abs=1e-9 * scale)
            assert tp.min() == pytest.approx(absmax.min(), abs=1e-9 * scale)


def test_report_page(chain):
    config, a, _ = chain
    html = a.report.read_text()
    parser = _Images()
    parser.feed(html)
    assert len(parser.src) >= 2 * len(config.models) + len(config.events)
    for src in parser.src:
        assert (a.report.parent / src).is_file(), src
    summary = json.loads(a.summary.read_text())
    assert f"{summary['ratio_qvm_fvm']['mission']:.3g}" in html
    strength, v = summary["strength_cases"], summary["verdict"]
    assert set(strength) == set(CASES) and "buckling_factor" in strength["kerb-strike"]
    assert v["strength_passed"] == all(c["passed"] for c in strength.values())
    assert v["passed"] == (v["life_passed"] and v["strength_passed"])
    for e in config.events:
        assert e in html


# --- the report's own pieces, without the chain ------------------------------------------------
def test_view_towards_faces_the_node():
    """The damage map's camera looks at the critical node from outside: from above for a node
    in the middle of a box's top face, from below for the bottom, along +x for the +x face."""
    from stages.report.durability import view_towards

    nodes, elements = box_tet10(0.4, 0.2, 0.1, 4, 2, 2)
    tris = surface_triangles(elements)

    def near(p):
        return int(np.argmin(np.linalg.norm(nodes - np.asarray(p), axis=1)))

    assert view_towards(nodes, tris, near([0.2, 0.1, 0.1]))[0] == pytest.approx(90.0)
    assert view_towards(nodes, tris, near([0.2, 0.1, 0.0]))[0] == pytest.approx(-90.0)
    elev, azim = view_towards(nodes, tris, near([0.4, 0.1, 0.05]))
    assert (elev, azim) == (pytest.approx(20.0), pytest.approx(0.0, abs=1e-9))


def test_markdown_tables_become_html_tables():
    from stages.report.page import _markdown

    html = _markdown("# Title\n\ntext & more\n\n| a | b |\n|---|---:|\n| 1 | <2> |\n")
    assert "<h4>Title</h4>" in html and "<p>text &amp; more</p>" in html
    assert "<th>a</th><th>b</th>" in html and "<td>&lt;2&gt;</td>" in html
    assert "---" not in html

"""Stress recovery, equivalent stresses and turning points; the stress -> rainflow -> fatigue
chain through the CLI on a small mesh; the recovered stress of a simulated state against an
independent full-FE solve."""

from __future__ import annotations

import json

import meshio
import numpy as np
import pytest
import rainflow

from fe_meshes import beam_mesh_artifact
from models.config.params import PACKAGE_DATA, Params
from pipeline.artifacts import provenance, read_npz, write_npz
from pipeline.cli import main
from stages.fatigue import channel_damage, fatigue_material
from stages.stress import (
    TurningPointStream,
    equivalent_stress,
    normal_stress_coefficients,
    plane_normals,
    recover_turning_points,
    stress_history,
    vertex_normals,
)

METHODS = [
    ("signed-von-mises", "hydrostatic"),
    ("signed-von-mises", "abs-max-principal"),
    ("abs-max-principal", "hydrostatic"),
    ("max-principal", "hydrostatic"),
    ("tresca", "hydrostatic"),
]


def voigt(t: np.ndarray) -> np.ndarray:
    return np.array([t[0, 0], t[1, 1], t[2, 2], t[1, 2], t[0, 2], t[0, 1]])


def eq(t6, method, sign="hydrostatic"):
    return float(equivalent_stress(np.asarray(t6, float), method, sign))


@pytest.mark.parametrize("s", [100e6, -100e6])
def test_uniaxial(s):
    t = [s, 0, 0, 0, 0, 0]
    assert eq(t, "signed-von-mises") == pytest.approx(s, rel=1e-14)
    assert eq(t, "signed-von-mises", "abs-max-principal") == pytest.approx(s, rel=1e-14)
    assert eq(t, "abs-max-principal") == pytest.approx(s, rel=1e-12)
    assert eq(t, "max-principal") == pytest.approx(max(s, 0.0), abs=1e-6)
    assert eq(t, "tresca") == pytest.approx(abs(s), rel=1e-12)


def test_pure_shear():
    tau = 50e6
    for t in ([0, 0, 0, 0, 0, tau], [0, 0, 0, tau, 0, 0], [0, 0, 0, 0, -tau, 0]):
        assert abs(eq(t, "signed-von-mises")) == pytest.approx(np.sqrt(3) * tau, rel=1e-14)
        assert abs(eq(t, "abs-max-principal")) == pytest.approx(tau, rel=1e-12)
        assert eq(t, "max-principal") == pytest.approx(tau, rel=1e-12)
        assert eq(t, "tresca") == pytest.approx(2 * tau, rel=1e-12)


def test_hydrostatic_state_and_the_signs():
    p = -80e6  # pure pressure: no von Mises, both principal extremes = p
    assert eq([p, p, p, 0, 0, 0], "signed-von-mises") == pytest.approx(0.0, abs=1e-6)
    assert eq([p, p, p, 0, 0, 0], "abs-max-principal") == pytest.approx(p, rel=1e-14)
    assert eq([p, p, p, 0, 0, 0], "tresca") == pytest.approx(0.0, abs=1e-6)
    # diag(100, -90, -20) MPa: trace -10 MPa (hydrostatic sign -), abs-max principal +100 MPa
    t = [100e6, -90e6, -20e6, 0, 0, 0]
    vm = np.sqrt(0.5 * ((190e6) ** 2 + (70e6) ** 2 + (120e6) ** 2))
    assert eq(t, "signed-von-mises", "hydrostatic") == pytest.approx(-vm, rel=1e-14)
    assert eq(t, "signed-von-mises", "abs-max-principal") == pytest.approx(vm, rel=1e-14)


def test_principal_stresses_of_rotated_tensors_equal_numpy_eigenvalues():
    """Closed-form roots from the invariants: ~1e-15 relative for distinct eigenvalues, but at
    (near-)repeated ones the pair loses half the digits (sqrt(eps) ~ 1.5e-8 of the largest
    magnitude), immaterial for fatigue; LAPACK's eigvalsh is the reference."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        a = rng.standard_normal((3, 3)) * 100e6
        a = 0.5 * (a + a.T)
        if rng.random() < 0.3:  # near-repeated eigenvalues, the closed form's hard case
            w, v = np.linalg.eigh(a)
            a = v @ np.diag([w[0], w[0] * (1 + 1e-9), w[2]]) @ v.T
        w = np.linalg.eigvalsh(a)
        distinct = np.diff(w).min() > 1e-3 * np.abs(w).max()
        scale = np.abs(w).max() * (1e-3 if distinct else 30.0)  # tolerance 1e-12 or 3e-8
        t6 = voigt(a)
        assert eq(t6, "max-principal") == pytest.approx(w[2], abs=1e-9 * scale)
        assert eq(t6, "tresca") == pytest.approx(w[2] - w[0], abs=1e-9 * scale)
        absmax = w[2] if abs(w[2]) >= abs(w[0]) else w[0]
        assert eq(t6, "abs-max-principal") == pytest.approx(absmax, abs=1e-9 * scale)


def test_normal_stress_on_a_plane():
    rng = np.random.default_rng(2)
    a = rng.standard_normal((3, 3))
    a = a + a.T
    n = rng.standard_normal((10, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    np.testing.assert_allclose(
        normal_stress_coefficients(n) @ voigt(a), np.einsum("ni,ij,nj->n", n, a, n), rtol=1e-13
    )


def test_turning_points_with_a_gate_across_blocks():
    x = np.array([0, 5, 4, 10, 0, 0.5, -3, -3, 1])
    # gate 2: the 1-unit dip after 5 and the 0.5 rise after 0 are not reversals
    for split in ([9], [1, 8], [2, 2, 2, 3], [1] * 9):
        s = TurningPointStream(1, gate=2.0, capacity=1)
        t0 = 0
        for k in split:
            s.feed(x[None, t0 : t0 + k], 0, 1)
            t0 += k
        tp, off = s.result()
        assert tp.tolist() == [0, 10, -3, 1] and off.tolist() == [0, 4]


def test_turning_points_without_gate_equal_the_reversals():
    rng = np.random.default_rng(4)
    h = np.round(np.cumsum(rng.standard_normal((5, 700)), axis=1))  # ties and flats
    s = TurningPointStream(5, gate=0.0, capacity=4)
    for t0 in range(0, 700, 97):
        s.feed(np.ascontiguousarray(h[:, t0 : t0 + 97]), 0, 1)
    tp, off = s.result()
    for c in range(5):
        assert tp[off[c] : off[c + 1]].tolist() == [v for _, v in rainflow.reversals(h[c])]


@pytest.mark.parametrize("method, sign", METHODS)
def test_recovery_in_small_blocks_equals_the_direct_product(method, sign):
    rng = np.random.default_rng(11)
    modes = rng.standard_normal((40, 6, 7)) * 1e7
    q = np.cumsum(rng.standard_normal((900, 7)), axis=0) * 1e-2
    surf = np.arange(3, 40, 3)
    res = recover_turning_points(
        modes, q, surf, equivalent=method, sign=sign, block_rows=13, block_time=101
    )  # blocks of 2 nodes x 101 steps
    for c, node in enumerate(surf):
        h = equivalent_stress(stress_history(modes, q, node), method, sign)
        ref = np.array([v for _, v in rainflow.reversals(h)])
        got = res.turning_points[res.offsets[c] : res.offsets[c + 1]]
        assert got.size == ref.size
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-6)
        assert res.max_abs_equivalent[c] == pytest.approx(np.abs(h).max(), rel=1e-12)


def test_critical_plane_on_a_uniaxial_surface_state():
    mesh = beam_mesh_artifact(0.4, 0.04, 0.03, 8, 2, 2, element_type="tet4")
    nodes, tris = mesh["nodes"], mesh["surface_triangles"]
    normals = vertex_normals(nodes, tris)
    top = np.flatnonzero(
        (np.abs(nodes[:, 2] - 0.03) < 1e-12)
        & (nodes[:, 0] > 0.01)
        & (nodes[:, 0] < 0.39)
        & (np.abs(nodes[:, 1] - 0.02) < 1e-12)
    )
    np.testing.assert_allclose(normals[top], np.tile([0, 0, 1.0], (top.size, 1)), atol=1e-12)
    # one mode: sigma_xx = 200 MPa per unit q at every node; q(t) a sine
    modes = np.zeros((nodes.shape[0], 6, 1))
    modes[:, 0, 0] = 200e6
    q = np.sin(np.linspace(0, 4 * np.pi, 401))[:, None]
    res = recover_turning_points(
        modes, q, top, equivalent="critical-plane", n_planes=12, nodes=nodes, surface_triangles=tris
    )
    dirs, theta = plane_normals(normals[top], 12)
    assert res.channel_plane.tolist() == list(range(12)) * top.size
    amp = res.max_abs_equivalent.reshape(top.size, 12)
    # sigma_n = sigma_xx (n.x)^2 on each plane; the plane with normal x carries the whole stress
    np.testing.assert_allclose(
        amp, 200e6 * dirs[..., 0] ** 2 * np.abs(q).max(), rtol=1e-12, atol=1e-3
    )
    assert np.allclose(amp.max(axis=1), 200e6 * np.abs(q).max(), rtol=1e-12)
    assert theta.size == 12


# -- the compiled kernels against plain numpy references of the former code ---------------------


def principal_extremes_reference(t6):
    """The former closed form in numpy: phi = arccos(r) / 3, s1 = q + 2 p cos(phi),
    s3 = q - p (cos(phi) + sqrt(3) sqrt(1 - cos^2))."""
    xx, yy, zz, yz, xz, xy = np.moveaxis(np.asarray(t6, float), -1, 0)
    q = (xx + yy + zz) / 3.0
    a, b, c = xx - q, yy - q, zz - q
    p = np.sqrt((a * a + b * b + c * c + 2.0 * (yz * yz + xz * xz + xy * xy)) / 6.0)
    det = a * (b * c - yz * yz) - xy * (xy * c - yz * xz) + xz * (xy * yz - b * xz)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.clip(np.where(p > 0, 0.5 * det / np.where(p > 0, p, 1.0) ** 3, 0.0), -1.0, 1.0)
    cp = np.cos(np.arccos(r) / 3.0)
    s1 = q + 2.0 * p * cp
    s3 = q - p * (cp + np.sqrt(3.0) * np.sqrt(np.maximum(0.0, 1.0 - cp * cp)))
    return np.where(p > 0, s1, q), np.where(p > 0, s3, q)


def equivalent_reference(t6, method, sign="hydrostatic"):
    xx, yy, zz, yz, xz, xy = np.moveaxis(np.asarray(t6, float), -1, 0)
    vm = np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2)
        + 3.0 * (yz * yz + xz * xz + xy * xy)
    )
    if method == "signed-von-mises" and sign == "hydrostatic":
        return np.where(xx + yy + zz >= 0.0, vm, -vm)
    s1, s3 = principal_extremes_reference(t6)
    absmax = np.where(np.abs(s1) >= np.abs(s3), s1, s3)
    return {
        "signed-von-mises": np.where(absmax >= 0.0, vm, -vm),
        "abs-max-principal": absmax,
        "max-principal": s1,
        "tresca": s1 - s3,
    }[method]


def peak_valley_reference(x, gate):
    """The hysteresis peak-valley filter as the former stream ran it, sample by sample."""
    out = [x[0]]
    last = cand = x[0]
    direction = 0
    for v in x[1:]:
        if direction == 0:
            if v - last > gate:
                direction, cand = 1, v
            elif last - v > gate:
                direction, cand = -1, v
        elif direction > 0:
            if v > cand:
                cand = v
            elif cand - v > gate:
                out.append(cand)
                last, direction, cand = cand, -1, v
        else:
            if v < cand:
                cand = v
            elif v - cand > gate:
                out.append(cand)
                last, direction, cand = cand, 1, v
    if direction != 0:
        out.append(cand)
    return np.array(out)


@pytest.mark.parametrize("method, sign", METHODS)
def test_compiled_equivalent_equals_the_former_closed_form(method, sign):
    """The SIMD kernel (Newton cube root, no acos/cos) against the former arccos/cos form on
    random tensors of mixed scales, hydrostatic states and uniaxial states: 1e-12 of the
    tensor's largest principal magnitude where the principal stresses are distinct; where two
    are (nearly) equal, as in a uniaxial state, both forms carry the closed form's sqrt(eps)
    error in the repeated pair (measured up to 6e-9 there for max-principal and tresca) and
    agree to 3e-8, the bound tested against LAPACK above."""
    rng = np.random.default_rng(8)
    t = rng.standard_normal((50_000, 6)) * 10.0 ** rng.uniform(4, 9, (50_000, 1))
    t[:100, 3:] = 0.0
    t[:100, 1:3] = t[:100, :1]  # hydrostatic
    t[100:200, 1:] = 0.0  # uniaxial
    ref = equivalent_reference(t, method, sign)
    s1, s3 = principal_extremes_reference(t)
    scale = np.maximum(np.abs(s1), np.abs(s3))
    w = np.linalg.eigvalsh(np.stack([t[:, [0, 5, 4]], t[:, [5, 1, 3]], t[:, [4, 3, 2]]], axis=1))
    distinct = np.diff(w, axis=1).min(axis=1) > 1e-3 * np.abs(w).max(axis=1)
    assert distinct.sum() > 49_000
    got = equivalent_stress(t, method, sign)
    err = np.abs(got - ref)
    assert np.all(err[distinct] <= 1e-12 * scale[distinct])
    assert np.all(err <= 3e-8 * scale + 1e-300)
    # and the compiled rows of the recovery give the same values as the vectorised call
    from stages.stress.equivalent import equivalent_rows, method_code

    rows = np.ascontiguousarray(t[:1000].T)
    out = np.empty(1000)
    equivalent_rows(method_code(method, sign), rows, 0, out, np.empty((4, 1000)))
    np.testing.assert_array_equal(out, got[:1000])


def test_cube_root_cos_sin_to_a_few_ulp():
    """cos(acos(r)/3) and sin(acos(r)/3) of the kernel against long-double numpy, r uniform and
    clustered at +-1 (where sqrt(1 - cos^2) would lose sin's digits)."""
    import numba

    from stages.stress.equivalent import cos_sin_third_acos

    @numba.njit
    def both(r, c, s):
        for i in range(r.size):
            c[i], s[i] = cos_sin_third_acos(r[i])

    rng = np.random.default_rng(1)
    r = np.clip(
        np.concatenate(
            [
                rng.uniform(-1, 1, 100_000),
                1 - 10 ** rng.uniform(-17, -1, 20_000),
                -1 + 10 ** rng.uniform(-17, -1, 20_000),
                [-1.0, 0.0, 1.0],
            ]
        ),
        -1,
        1,
    )
    c, s = np.empty_like(r), np.empty_like(r)
    both(r, c, s)
    phi = np.arccos(r.astype(np.longdouble)) / 3
    ulp = np.finfo(float).eps
    assert np.abs(c / np.cos(phi) - 1).max() < 4 * ulp
    pos = np.sin(phi) > 0
    assert np.abs(s[pos] / np.sin(phi[pos]) - 1).max() < 4 * ulp
    assert np.all(s[~pos] == 0.0)


def test_turning_point_kernel_equals_the_former_filter_in_any_blocks():
    """The one peak-valley kernel (models.signal.turning_points) streamed in random blocks against the
    former sample-by-sample filter: identical points, with and without a gate, on signals with
    ties and flats."""
    rng = np.random.default_rng(9)
    for trial in range(60):
        n = int(rng.integers(1, 400))
        x = (
            np.round(np.cumsum(rng.standard_normal(n)))
            if trial % 2
            else rng.standard_normal(n) * 1e8
        )
        gate = float(rng.choice([0.0, 0.5, 2.0, 3e7]))
        ref = peak_valley_reference(x, gate)
        s = TurningPointStream(1, gate=gate, capacity=1)
        t0 = 0
        while t0 < n:
            k = int(rng.integers(1, 50))
            s.feed(np.ascontiguousarray(x[None, t0 : t0 + k]), 0, 1)
            t0 += k
        tp, off = s.result()
        np.testing.assert_array_equal(tp, ref)


@pytest.mark.parametrize("method, sign", METHODS)
def test_recovery_equals_the_former_numpy_chain(method, sign):
    """The fused, blocked recovery against the former chain in plain numpy (the whole history's
    product, the arccos/cos equivalent, the sample-by-sample hysteresis filter) on random modes
    and band-limited coordinates, with the stage's default gate: the same turning points to
    1e-12 of the channel's peak."""
    rng = np.random.default_rng(17)
    modes = rng.standard_normal((30, 6, 9)) * 3e7
    spec = np.fft.rfft(rng.standard_normal((3000, 9)), axis=0)
    spec[300:] = 0.0
    q = np.fft.irfft(spec, n=3000, axis=0) * 5.0
    surf = np.arange(0, 30, 2)
    res = recover_turning_points(
        modes, q, surf, equivalent=method, sign=sign, gate=1e6, block_rows=24, block_time=256
    )
    for c, node in enumerate(surf):
        h = equivalent_reference(q @ modes[node].T, method, sign)
        ref = peak_valley_reference(h, 1e6)
        got = res.turning_points[res.offsets[c] : res.offsets[c + 1]]
        assert got.size == ref.size
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(h).max())


def miner_reference(cycle_range, cycle_mean, count, offsets, m):
    """Miner sums per channel in a few lines of arithmetic: FKM mean-stress factor (FKM
    guideline 2012, 4.4.2.2, the four R regimes), Haibach's S-N curve (k2 = 2k - 1 below the
    component's knee S_D = S_D,material K_R K_d), damage = count / N."""
    sa, sm, M = 0.5 * cycle_range, cycle_mean, m.mean_stress_sensitivity
    sa_eq = np.select(
        [sm < -sa, sm <= sa, sm < 3 * sa],
        [sa * (1 - M), sa + M * sm, (1 + M) * (sa + M * sm / 3) / (1 + M / 3)],
        3 * sa * (1 + M) ** 2 / (3 + M),
    )
    s = sa_eq / (m.fatigue_strength * m.surface_factor * m.size_factor)
    k = m.basquin_slope
    with np.errstate(divide="ignore"):
        n = m.knee_cycles * np.where(s >= 1, s**-k, s ** -(2 * k - 1))
    d = np.where(s > 0, count / n, 0.0)
    return np.array([d[a:b].sum() for a, b in zip(offsets[:-1], offsets[1:])])


def test_channel_damage_in_chunks_equals_the_whole_array_sum_and_the_arithmetic():
    """The chunked, threaded Miner sum against the former whole-array path (every cycle's
    damage, then np.bincount over the owners: 1e-14, the compiled kernel raises the integer
    slope by repeated products) and against the arithmetic above (1e-12), on channels of 0
    to 3 chunks of cycles."""
    from stages.fatigue.damage import CHUNK_CYCLES, cycle_damage

    steel = fatigue_material(Params.load(PACKAGE_DATA / "materials.toml"), "steel")
    rng = np.random.default_rng(13)
    sizes = rng.integers(0, 400, 600)
    sizes[[5, 77, 300]] = [0, 3 * CHUNK_CYCLES + 7, CHUNK_CYCLES]
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    n = int(offsets[-1])
    r = np.abs(rng.standard_normal(n)) * 300e6
    mean = rng.standard_normal(n) * 200e6
    cnt = np.where(rng.random(n) < 0.3, 0.5, 1.0)
    got = channel_damage(r, mean, cnt, offsets, steel, miner="haibach", mean_stress="fkm")
    owner = np.repeat(np.arange(sizes.size), sizes)
    former = np.bincount(
        owner,
        weights=cycle_damage(r, mean, cnt, steel, miner="haibach", mean_stress="fkm"),
        minlength=sizes.size,
    )
    np.testing.assert_allclose(got, former, rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(got, miner_reference(r, mean, cnt, offsets, steel), rtol=1e-12)
    assert got[5] == 0.0 and np.all(got[sizes > 0] > 0)


# -- the chain through the CLI ------------------------------------------------------------------


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    d = tmp_path_factory.mktemp("chain")
    rng = np.random.default_rng(21)
    mesh = beam_mesh_artifact(0.4, 0.04, 0.03, 6, 1, 1, element_type="tet10")
    n_modes = 5
    flex = dict(mesh, stress_modes=rng.standard_normal((mesh["nodes"].shape[0], 6, n_modes)) * 40e6)
    write_npz(d / "flex.npz", flex, provenance("test", {}, {}))
    t = np.arange(0, 2.0, 1e-3)
    for event, amp in (("kerb", 1.0), ("pothole", 2.0), ("pave", 0.5)):
        q = amp * np.cumsum(rng.standard_normal((t.size, n_modes)), axis=0) * 0.02
        write_npz(
            d / f"mpv-fvm-{event}.npz",
            {"time": t, "arm.modal_q": q},
            provenance("test", {}, {"flex": d / "flex.npz"}),
        )
    mission = d / "mission.toml"
    mission.write_text(
        'description = "test mission"\n'
        'distance = { value = 100, unit = "km", source = "test" }\n'
        '[events.kerb]\ncount = { value = 10, unit = "1", source = "test" }\n'
        '[events.pothole]\ncount = { value = 2, unit = "1", source = "test" }\n'
        '[events.pave]\ndistance = { value = 1, unit = "km", source = "test" }\n'
    )
    for event in ("kerb", "pothole", "pave"):
        stress, cycles = d / f"stress-{event}.npz", d / f"cycles-{event}.npz"
        sim = ["--flex", str(d / "flex.npz"), "--sim", str(d / f"mpv-fvm-{event}.npz")]
        assert main(["--quiet", "stress", *sim, "--out", str(stress)]) == 0
        assert main(["--quiet", "rainflow", "--stress", str(stress), "--out", str(cycles)]) == 0
    assert (
        main(
            ["--quiet", "fatigue", "--cycles"]
            + [str(d / f"cycles-{e}.npz") for e in ("kerb", "pothole", "pave")]
            + ["--stress"]
            + [str(d / f"stress-{e}.npz") for e in ("kerb", "pothole", "pave")]
            + [
                "--flex",
                str(d / "flex.npz"),
                "--mission",
                str(mission),
                "--method",
                "stress-life",
                "--out",
                str(d / "mpv-fvm.npz"),
            ]
        )
        == 0
    )
    return d, flex


def test_chain_damage_equals_damage_recomputed_from_the_stored_cycles(chain):
    d, flex = chain
    dmg = read_npz(d / "mpv-fvm.npz")
    steel = fatigue_material(Params.load(PACKAGE_DATA / "materials.toml"), "steel")
    # one pass of pave covers min(62 m, 11.11 m/s x 1.999 s) - 2 m of the pave road
    pave_pass = 40 / 3.6 * 1.999 - 2.0
    passes = {"kerb": 10.0, "pothole": 2.0, "pave": 1000.0 / pave_pass}
    total = 0.0
    for e, n in passes.items():
        c = read_npz(d / f"cycles-{e}.npz")
        per_pass = miner_reference(c["range"], c["mean"], c["count"], c["offsets"], steel)
        per_pass = per_pass / steel.allowable_damage_sum  # FKM D_M
        np.testing.assert_allclose(dmg[f"damage.{e}"], per_pass, rtol=1e-12)
        assert float(dmg[f"passes.{e}"]) == pytest.approx(n, rel=1e-12)
        total = total + n * per_pass
    np.testing.assert_allclose(dmg["damage"], total, rtol=1e-12)
    crit = int(np.argmax(total))
    assert int(dmg["critical_node"]) == int(flex["surface_nodes"][crit])
    np.testing.assert_allclose(dmg["life_km"], 100.0 / total, rtol=1e-12)
    summary = json.loads((d / "mpv-fvm.summary.json").read_text())
    assert summary["damage"] == pytest.approx(total[crit], rel=1e-12)
    assert summary["life_km"] == pytest.approx(100.0 / total[crit], rel=1e-12)
    assert summary["critical_node"] == int(dmg["critical_node"])
    # the critical node's turning points are those of its stress channel
    s = read_npz(d / "stress-kerb.npz")
    np.testing.assert_array_equal(
        dmg["critical.turning_points.kerb"],
        s["turning_points"][s["offsets"][crit] : s["offsets"][crit + 1]],
    )


def test_chain_vtu_holds_the_fields(chain):
    d, flex = chain
    vtu = meshio.read(d / "mpv-fvm.vtu")
    dmg = read_npz(d / "mpv-fvm.npz")
    assert vtu.points.shape == flex["nodes"].shape
    assert vtu.cells[0].type == "tetra10"
    for name, key in (
        ("damage", "damage"),
        ("life", "life_missions"),
        ("max_equivalent_stress", "max_equivalent_stress"),
    ):
        field = vtu.point_data[name]
        np.testing.assert_allclose(field[flex["surface_nodes"]], dmg[key], rtol=1e-15)
        interior = np.setdiff1d(np.arange(flex["nodes"].shape[0]), flex["surface_nodes"])
        assert np.all(np.isnan(field[interior]))


def test_stress_bad_modal_coordinates_exit_2_and_write_nothing(chain, tmp_path, capsys):
    d, _ = chain
    t = np.arange(0, 0.1, 1e-3)
    write_npz(
        tmp_path / "mpv-fvm-kerb.npz",
        {"time": t, "arm.modal_q": np.zeros((t.size, 3))},
        provenance("test", {}, {"flex": d / "flex.npz"}),
    )
    out = tmp_path / "out" / "s.npz"
    assert (
        main(
            [
                "--quiet",
                "stress",
                "--flex",
                str(d / "flex.npz"),
                "--sim",
                str(tmp_path / "mpv-fvm-kerb.npz"),
                "--out",
                str(out),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "arm.modal_q" in err[0]
    assert not out.parent.exists() or not any(out.parent.iterdir())


def test_fatigue_refuses_a_mission_without_cycles_for_its_events(chain, tmp_path, capsys):
    d, _ = chain
    out = tmp_path / "dmg.npz"
    assert (
        main(
            [
                "--quiet",
                "fatigue",
                "--cycles",
                str(d / "cycles-kerb.npz"),
                "--flex",
                str(d / "flex.npz"),
                "--out",
                str(out),
            ]
        )
        == 2
    )
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not any(tmp_path.iterdir())


# -- against an independent full-FE solve ----------------------------------------------------------

# Tet10 mid-edge nodes 4..9 on the corner pairs (VTK / Exudyn order, the contract's)
TET10_EDGE_PAIRS = ((0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3))


def tet10_nodal_stress(nodes, elements, u, E, nu):
    """Nodal stress (n_nodes, 6) of the displacement field u (n_nodes, 3) of straight-sided Tet10
    elements, by the element formula written out here: N_i = L_i (2 L_i - 1) at the corners,
    N_ij = 4 L_i L_j at the mid-edge nodes (L the barycentric coordinates of the affine element,
    grad L_i the columns of inv([1 x y z] of the corners)), eps = sym(grad u) at each of the
    element's ten nodes, Hooke sigma = lambda tr(eps) I + 2 mu eps, then averaged over the
    elements at each node (the recovery's definition)."""
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
    corners = nodes[elements[:, :4]]
    A = np.concatenate([np.ones(corners.shape[:2] + (1,)), corners], axis=2)
    grad_l = np.linalg.inv(A)[:, 1:, :].transpose(0, 2, 1)  # (ne, 4 L_i, 3)
    points = np.vstack(
        [np.eye(4), [0.5 * (np.eye(4)[i] + np.eye(4)[j]) for i, j in TET10_EDGE_PAIRS]]
    )  # the ten nodes' L
    ue = u[elements]  # (ne, 10, 3)
    acc = np.zeros((nodes.shape[0], 6))
    for a, lp in enumerate(points):
        dn = [(4 * lp[i] - 1) * grad_l[:, i] for i in range(4)]
        dn += [4 * (lp[j] * grad_l[:, i] + lp[i] * grad_l[:, j]) for i, j in TET10_EDGE_PAIRS]
        g = np.einsum("enk,eni->eik", np.stack(dn, axis=1), ue)  # du_i/dx_k
        eps = 0.5 * (g + g.transpose(0, 2, 1))
        sig = 2 * mu * eps + lam * np.trace(eps, axis1=1, axis2=2)[:, None, None] * np.eye(3)
        voigt6 = np.stack(
            [sig[:, 0, 0], sig[:, 1, 1], sig[:, 2, 2], sig[:, 1, 2], sig[:, 0, 2], sig[:, 0, 1]],
            axis=1,
        )
        np.add.at(acc, elements[:, a], voigt6)
    return acc / np.bincount(elements.ravel(), minlength=nodes.shape[0])[:, None]


def full_fe_static(K, nodes, root, tip, centre, force, torque):
    """Displacements (n_nodes, 3) of the full FE model: the root face held, the tip face tied
    rigidly (RBE2) to a master at ``centre`` loaded by ``force`` (N) and ``torque`` (N m):
    u_i = t + theta x (x_i - c) on the tip, a sparse direct solve of T^T K T y = f."""
    import scipy.sparse as sps
    from scipy.sparse.linalg import spsolve

    n = nodes.shape[0]
    tied = np.zeros(n, bool)
    tied[root] = tied[tip] = True
    free = np.flatnonzero(~tied)
    n_free = 3 * free.size
    rows, cols, vals = [], [], []
    for d in range(3):  # free nodes: their own three DoFs
        rows.append(3 * free + d)
        cols.append(3 * np.arange(free.size) + d)
        vals.append(np.ones(free.size))
    r = nodes[tip] - centre
    for d in range(3):  # tip nodes: t_d + (theta x r)_d
        rows.append(3 * tip + d)
        cols.append(np.full(tip.size, n_free + d))
        vals.append(np.ones(tip.size))
        e1, e2 = (d + 1) % 3, (d + 2) % 3  # (theta x r)_d = theta_e1 r_e2 - theta_e2 r_e1
        rows += [3 * tip + d, 3 * tip + d]
        cols += [np.full(tip.size, n_free + 3 + e1), np.full(tip.size, n_free + 3 + e2)]
        vals += [r[:, e2], -r[:, e1]]
    T = sps.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(3 * n, n_free + 6),
    )
    f = np.zeros(n_free + 6)
    f[n_free : n_free + 3] = force
    f[n_free + 3 :] = torque
    y = spsolve((T.T @ K @ T).tocsc(), f)
    return (T @ y).reshape(n, 3)


def test_recovered_stress_equals_a_full_fe_solve_of_a_simulated_static_state():
    """A Tet10 beam reduced by the reduce stage, held at the root in Exudyn and loaded at the
    tip interface; Exudyn's static solution gives the modal coordinates q.
    The stress stage's recovery (stress modes x q) against an independent full-FE solve of the
    same load case with scipy (the flex artifact's full stiffness, the tip tied rigidly as the
    reduction's RBE2 interfaces) and the stress from the Tet10 element formula written in this
    test. Craig-Bampton with interface constraint modes is exact for loads at the interfaces,
    so the two agree to the solvers' round-off."""
    import exudyn as exu
    from exudyn.FEM import ObjectFFRFreducedOrderInterface
    from exudyn.itemInterface import (
        LoadForceVector,
        MarkerBodyRigid,
        ObjectGround,
        ObjectJointGeneric,
    )

    from models.fe.assembly import Material
    from models.vehicle.flexible_body import (
        add_interface_markers,
        csr_from_arrays,
        fem_from_arrays,
        interface_centres,
    )
    from stages.reduce import reduce_body

    length, width, height = 0.4, 0.04, 0.03
    E, nu = 210e9, 0.3
    mesh = beam_mesh_artifact(length, width, height, 10, 2, 2, element_type="tet10")
    mesh["interface_names"] = np.array(["root", "tip"])
    flex = reduce_body(mesh, Material(E=E, nu=nu, rho=7850.0), 4, solver="superlu")
    # a force at the tip interface's centre (axial, both bending planes, transverse shear); a
    # torque is left out: Exudyn's rigid marker takes the face's rotation as a weighted mean,
    # which for torsion differs from the rigid tie in the 6th digit (a marker matter, not a
    # stress one)
    force, torque = np.array([300.0, 150.0, -2000.0]), np.zeros(3)

    fem = fem_from_arrays(flex)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    body = ObjectFFRFreducedOrderInterface(fem).AddObjectFFRFreducedOrder(
        mbs, positionRef=[0, 0, 0]
    )
    markers = add_interface_markers(mbs, body["oFFRFreducedOrder"], flex)
    centres = interface_centres(flex)
    ground = mbs.AddObject(ObjectGround())
    m_ground = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=centres["root"]))
    mbs.AddObject(
        ObjectJointGeneric(markerNumbers=[m_ground, markers["root"]], constrainedAxes=[1] * 6)
    )
    mbs.AddLoad(LoadForceVector(markerNumber=markers["tip"], loadVector=force.tolist()))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.solution.file.write = False
    settings.staticSolver.newton.relativeTolerance = 1e-12
    settings.staticSolver.newton.absoluteTolerance = 1e-12
    settings.staticSolver.verboseMode = 0
    mbs.SolveStatic(settings)
    q = np.asarray(mbs.GetNodeOutput(body["nGenericODE2"], exu.OutputVariableType.Coordinates))
    assert q.size == flex["stress_modes"].shape[2]

    nodes = flex["nodes"]
    K = csr_from_arrays(flex, "stiffness_matrix", 3 * nodes.shape[0])
    u = full_fe_static(
        K, nodes, flex["interface.root"], flex["interface.tip"], centres["tip"], force, torque
    )
    ref = tet10_nodal_stress(nodes, flex["elements"], u, E, nu)
    surf = flex["surface_nodes"]
    ours = np.stack([stress_history(flex["stress_modes"], q[None, :], int(n))[0] for n in surf])
    scale = np.abs(ref[surf]).max()
    err = np.abs(ours - ref[surf]).max() / scale
    assert scale > 50e6  # bending: tens of MPa, not round-off
    assert err < 1e-9, f"largest difference {err:.1e} of the peak"  # measured 2.7e-11
    # and the blocked recovery's equivalent stress of that state is the reference's
    res = recover_turning_points(
        flex["stress_modes"],
        np.vstack([0 * q, q]),
        surf,
        equivalent="abs-max-principal",
        block_rows=60,
        block_time=1,
    )
    np.testing.assert_allclose(
        res.max_abs_equivalent,
        np.abs(equivalent_stress(ref[surf], "abs-max-principal")),
        rtol=0,
        atol=1e-8 * scale,
    )

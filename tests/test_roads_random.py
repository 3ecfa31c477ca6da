"""Random roads against their definitions: ISO 8608 spectra and classes, the isotropic two-track
coherence against its defining integral, and the pavé's documented statistics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, signal, stats

from models.config.params import Params
from models.road.events import EVENTS_DIR, Event
from models.road.random_profiles import (
    iso8608_class,
    iso8608_psd,
    iso8608_tracks,
    isotropic_coherence,
    pave_layout,
    pave_surface,
    pave_tracks,
)
from models.runtime.errors import InputError

SPACING = 1.55  # m, about the MPV's front track
PAVE = dict(
    course_min=0.100,
    course_max=0.150,
    joint_min=0.010,
    joint_max=0.020,
    joint_depth=0.010,
    height_sd=0.005,
    height_limit=0.0125,
    crown=0.002,
)


def _welch(z: np.ndarray, dx: float, nperseg: int = 8192):
    return signal.welch(z, fs=1.0 / dx, nperseg=nperseg)  # one-sided, m^2/(cycles/m)


def class_tracks(cls, length: float, dx: float, seed: int):
    """Two tracks (``SPACING`` apart) of ``length`` m at ``dx`` of an ISO 8608 class over ISO's
    band 0.011-10 cycles/m, untapered: (x, z) as ``iso8608_tracks`` returns them."""
    return iso8608_tracks(
        length,
        dx,
        cls.gd_n0,
        n_min=0.011,
        n_max=10.0,
        spacing=SPACING,
        taper=0.0,
        seed=seed,
        n0=cls.n0,
        w=cls.w,
    )


@pytest.fixture(scope="module")
def class_c_road():
    cls = iso8608_class("C")
    dx = 0.05
    x, z = class_tracks(cls, 6000.0, dx, seed=8608)
    return cls, dx, x, z


@pytest.mark.parametrize("name", list("ABCDEFGH"))
def test_generated_psd_falls_in_its_class(name):
    """The Welch PSD of each class's road, reduced to Gd(n0) over ISO's band, lies within that
    class's limits, and within 10 % of the class's geometric mean."""
    cls = iso8608_class(name)
    dx = 0.05
    _, z = class_tracks(cls, 4000.0, dx, seed=7 + ord(name))
    for track in z:
        n, g = _welch(track, dx)
        band = (n >= 0.02) & (n <= cls.n_high)
        # Each bin's estimate referred to n0 with the standard's slope; the mean is unbiased.
        gd_n0 = float(np.mean(g[band] * (n[band] / cls.n0) ** cls.w))
        assert cls.lower < gd_n0 < cls.upper
        assert gd_n0 == pytest.approx(cls.gd_n0, rel=0.10)


def test_generated_psd_slope_is_iso_waviness(class_c_road):
    """The log-log slope of the PSD over ISO's band is -w = -2 within 0.05."""
    cls, dx, _, z = class_c_road
    n, g = _welch(z[0], dx)
    band = (n >= 0.02) & (n <= cls.n_high)
    slope = np.polyfit(np.log(n[band]), np.log(g[band]), 1)[0]
    assert slope == pytest.approx(-cls.w, abs=0.05)


def test_variance_equals_integral_of_psd():
    """Parseval: the profile's variance equals the integral of Gd over the synthesised band
    (analytic for w = 2: Gd(n0) n0^2 (1/n_min - 1/n_max)), within 6 % averaged over 12 seeds
    (the longest waves dominate the variance, so one realisation scatters by about 10 %)."""
    cls = iso8608_class("C")
    expected = cls.gd_n0 * cls.n0**2 * (1.0 / 0.011 - 1.0 / 10.0)
    var = [
        np.var(
            iso8608_tracks(
                2000.0, 0.05, cls.gd_n0, n_min=0.011, n_max=10.0, spacing=SPACING, taper=0.0, seed=s
            )[1],
            axis=1,
        )
        for s in range(12)
    ]
    assert np.mean(var) == pytest.approx(expected, rel=0.06)


@pytest.mark.parametrize("w", [2.0, 2.5, 3.0])
def test_isotropic_coherence_against_its_integral(w):
    """rho(n) of the closed form against the defining integral of an isotropic surface whose
    2-D spectrum falls as k^-(w+1): int S cos(ky B) dky / int S dky (quad), to 1e-6."""
    for n in (0.01, 0.05, 0.1, 0.3, 1.0):
        k = 2 * math.pi * n

        def f(ky, k=k):
            return (k * k + ky * ky) ** (-(w + 1) / 2)

        num = integrate.quad(f, 0, np.inf, weight="cos", wvar=SPACING)[0]
        den = integrate.quad(f, 0, np.inf)[0]
        assert isotropic_coherence(np.array([n]), SPACING, w)[0] == pytest.approx(
            num / den, abs=1e-6
        )


def test_two_tracks_have_isotropic_coherence(class_c_road):
    """The estimated coherence |G_LR|^2/(G_LL G_RR) of the two tracks equals rho^2 within 0.08
    averaged over octave bands; long waves common, short waves independent."""
    _, dx, _, z = class_c_road
    n, coh = signal.coherence(z[0], z[1], fs=1.0 / dx, nperseg=4096)
    rho2 = isotropic_coherence(n, SPACING) ** 2
    for lo in (0.02, 0.05, 0.1, 0.2, 0.5, 1.0):
        b = (n >= lo) & (n < 2 * lo)
        assert coh[b].mean() == pytest.approx(rho2[b].mean(), abs=0.08)
    assert rho2[(n > 0.01) & (n < 0.02)].min() > 0.9
    assert coh[(n > 1.0) & (n < 2.0)].mean() < 0.05


def test_iso_road_seeded_and_fades_in():
    cls = iso8608_class("D")
    kw = dict(n_min=0.011, n_max=5.0, spacing=SPACING, taper=5.0, n0=cls.n0, w=cls.w)
    x, a = iso8608_tracks(200.0, 0.05, cls.gd_n0, seed=1, **kw)
    _, b = iso8608_tracks(200.0, 0.05, cls.gd_n0, seed=1, **kw)
    _, c = iso8608_tracks(200.0, 0.05, cls.gd_n0, seed=2, **kw)
    assert np.array_equal(a, b) and not np.allclose(a, c)
    assert a.shape == (2, x.size) and x[-1] == pytest.approx(200.0)
    assert np.all(a[:, 0] == 0.0)
    # Fade-in is continuous: the first 0.5 m stay far below the road's rms.
    assert np.abs(a[:, x < 0.5]).max() < 0.05 * np.std(a[:, x > 5.0])


def test_psd_formula_at_reference():
    assert iso8608_psd(np.array([0.1, 0.2, 1.0]), 256e-6) == pytest.approx([256e-6, 64e-6, 2.56e-6])
    with pytest.raises(InputError):
        iso8608_class("Z")


# --- pavé -------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def long_pave():
    return pave_layout(
        2000.0, seed=42, **{k: v for k, v in PAVE.items() if k not in ("joint_depth", "crown")}
    )


def test_pave_stone_sizes_as_documented(long_pave):
    """Stones 100-150 mm long, uniform: mean 125 mm, sd 50/sqrt(12) mm, within 3 standard errors;
    joints 10-20 mm; courses tile the track without gaps or overlaps."""
    lay = long_pave
    n = lay.stone.size
    assert lay.stone.min() >= 0.100 and lay.stone.max() <= 0.150
    assert lay.joint.min() >= 0.010 and lay.joint.max() <= 0.020
    sd = 0.050 / math.sqrt(12)
    assert abs(lay.stone.mean() - 0.125) < 3 * sd / math.sqrt(n)
    assert lay.stone.std() == pytest.approx(sd, rel=0.05)
    assert np.allclose(np.diff(lay.start), (lay.stone + lay.joint)[:-1])
    assert n == pytest.approx(2000.0 / (0.125 + 0.015), rel=0.01)


def test_pave_heights_as_documented(long_pave):
    """Heights: normal, sd 5 mm, clipped at 12.5 mm: the sample sd equals the clipped normal's
    (computed from the normal distribution) within 4 %, the clip holds, and the two tracks'
    stones are independent (correlation within 4 standard errors of 0)."""
    h = long_pave.height
    a = PAVE["height_limit"] / PAVE["height_sd"]
    tail = stats.norm.sf(a)
    clipped_var = PAVE["height_sd"] ** 2 * (
        (1 - 2 * tail) - 2 * a * stats.norm.pdf(a) + 2 * a * a * tail
    )
    assert np.abs(h).max() <= PAVE["height_limit"]
    for track in h:
        assert track.std() == pytest.approx(math.sqrt(clipped_var), rel=0.04)
        assert abs(track.mean()) < 4 * PAVE["height_sd"] / math.sqrt(track.size)
    assert abs(np.corrcoef(h[0], h[1])[0, 1]) < 4 / math.sqrt(h.shape[1])


def test_pave_surface_shape():
    """At a stone's middle the surface is its height + 2/3 crown, at its edges height - crown/3
    ... shifted by the zero-mean crown; in a joint joint_depth below the lower neighbour's edge;
    the joints are at the same x in both tracks."""
    x, z, lay = pave_tracks(5.0, 0.001, seed=3, **PAVE)
    c, d = PAVE["crown"], PAVE["joint_depth"]
    mid = lay.start + lay.stone / 2
    zm = pave_surface(lay, mid, crown=c, joint_depth=d)
    assert np.allclose(zm, lay.height + c / 3.0)
    edge = pave_surface(lay, lay.start, crown=c, joint_depth=d)
    assert np.allclose(edge, lay.height - 2 * c / 3.0)
    jx = (lay.start + lay.stone + lay.joint / 2)[:-1]
    zj = pave_surface(lay, jx, crown=c, joint_depth=d)
    lower = np.minimum(lay.height[:, :-1], lay.height[:, 1:]) - 2 * c / 3.0 - d
    assert np.allclose(zj, lower)
    # Mean over each stone of the surface equals the stone's height (zero-mean crown).
    on = (x >= lay.start[5]) & (x < lay.start[5] + lay.stone[5])
    assert z[:, on].mean(axis=1) == pytest.approx(lay.height[:, 5], abs=2e-5)


def test_pave_seeded():
    a = pave_tracks(10.0, 0.002, seed=11, **PAVE)[1]
    b = pave_tracks(10.0, 0.002, seed=11, **PAVE)[1]
    c = pave_tracks(10.0, 0.002, seed=12, **PAVE)[1]
    assert np.array_equal(a, b) and not np.allclose(a, c)


# --- event files: the registered kinds, the shipped events, the tyre's envelope ------------------
def test_shipped_events_load_and_are_enveloped():
    """Every shipped pavé / ISO event builds through the road registry; level before its
    ``position``; both tracks go through the rolling-disc envelope, which never lies below the
    profile and bridges the pavé's joints."""
    names = ["pave"] + [f"iso8608-{c}" for c in "abcdefgh"]
    for name in names:
        ev = Event.load(name)
        p = Params.load(ev.file).section("profile")
        x, z = ev.profile.x, ev.profile.z
        assert z.shape == (2, x.size)
        assert np.all(z[:, x < p.quantity("position", "m")] == 0.0)
        assert ev.speed > 0 and ev.duration * ev.speed <= x[-1]
    pave = Event.load("pave")
    x, z = pave.profile.x, pave.profile.z
    env = pave.path(0.30).z
    assert env.shape == z.shape and np.all(env >= z - 1e-12)
    # In a 10-20 mm joint 10 mm deep the disc sags at most R - sqrt(R^2 - (w/2)^2) = 0.17 mm
    # below the stones' edges, so the joints' depth is gone from the input.
    lay = pave_layout(
        60.0, seed=[1342, 0], **{k: v for k, v in PAVE.items() if k not in ("joint_depth", "crown")}
    )
    jx = 2.0 + (lay.start + lay.stone + lay.joint / 2)[:-1]
    edge = np.minimum(lay.height[:, :-1], lay.height[:, 1:]) - 2 * PAVE["crown"] / 3
    z_env = np.array([np.interp(jx, x, env[k]) for k in range(2)])
    sag = 0.30 - math.sqrt(0.30**2 - 0.010**2)
    assert np.all(z_env >= edge - sag - 1e-6)


def test_event_seed_and_fields(tmp_path):
    """The file's seed makes the road; the caller's seed draws another realisation; bad fields
    are refused naming the field."""
    a, b = Event.load("iso8608-c"), Event.load("iso8608-c")
    c = Event.load("iso8608-c", seed=1)
    assert np.array_equal(a.profile.z, b.profile.z)
    assert not np.allclose(a.profile.z, c.profile.z)
    text = (EVENTS_DIR / "pave.toml").read_text()
    for old, new, field in [
        ("course_max = { value = 150", "course_max = { value = 50", "course_max"),
        ("seed = { value = 1342,", "seed = { value = 13.5,", "seed"),
        ("position = { value = 2,", "position = { value = 62,", "position"),
    ]:
        f = tmp_path / "bad.toml"
        f.write_text(text.replace(old, new))
        with pytest.raises(InputError, match=field):
            Event.load(f)
    iso = (EVENTS_DIR / "iso8608-c.toml").read_text()
    f = tmp_path / "bad_iso.toml"
    f.write_text(
        iso.replace('spacing = { value = 10, unit = "mm"', 'spacing = { value = 100, unit = "mm"')
    )
    with pytest.raises(InputError, match="n_max"):
        Event.load(f)

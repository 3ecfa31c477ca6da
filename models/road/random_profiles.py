"""Random road profiles: ISO 8608 roads of class A to H, and a pavé (cobbled) test track.

Both give a sampled profile ``x`` (m, uniform step) and ``z`` of shape (2, n): the left and the
right wheel tracks, in m, positive up. Both are seeded (``numpy.random.default_rng(seed)``) and
deterministic. They are profiles of the ground; the tyre's envelope (``models.road.events``) is applied
afterwards, like for every other profile.

**ISO 8608** (road surface profiles, reporting of measured data): the displacement PSD of a
class is ``Gd(n) = Gd(n0) (n / n0)^-w``, one-sided, in m^3 (m^2 per cycle/m), with n0 = 0.1
cycles/m and w = 2; the class table lives in ``models/iso8608.toml``. A track is synthesised as a
stationary Gaussian process by the spectral method: independent complex Gaussian Fourier
coefficients whose mean square is ``Gd(n_k) dn`` per bin (Cebon, *Handbook of vehicle-road
interaction*, 1999, ch. 3; ISO 8608 Annex on simulated profiles), inverse FFT, on a periodic length
of at least 1 / n_min so the longest wavelength asked for has a bin.

The two tracks are **partially correlated as on an isotropic road surface**: their cross-spectral
density is ``rho(n) Gd(n)`` with the coherence function of an isotropic surface
``rho(u) = 2^(1-nu) / Gamma(nu) u^nu K_nu(u)``, ``u = 2 pi n B``, ``nu = w / 2``, B the track
spacing (Kamash & Robson, J. Sound Vib. 57(1), 1978; for w = 2, ``rho = u K_1(u)``: Dodds &
Robson, J. Sound Vib. 31(2), 1973). Long waves are common to both wheels (the road heaves the
body), short waves independent (they roll it). The right track's coefficients are
``rho C_left + sqrt(1 - rho^2) C_independent``, which gives exactly that cross spectrum.

**Pavé**: setts laid in courses across the lane, the usual laying pattern of a cobbled track.
Along the direction of travel each course is one stone long, uniform in [course_min, course_max]
(about 100-150 mm), followed by a joint of width uniform in [joint_min, joint_max]; the joints
across the lane are therefore at the same x in both tracks. Each stone has its own height (a
different sett under each wheel): normal with standard deviation ``height_sd`` about the mean
surface, clipped at ``+-height_limit`` (a sett sits in its sand bed within that tolerance), and a
parabolic crown rising ``crown`` from its edges to its middle (worn, rounded setts), with zero
mean over the stone. A joint is ``joint_depth`` below
the lower of its two neighbours. The tyre's envelope then bridges the joints and rounds the
stones' edges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from models.config.params import PACKAGE_DATA, Params
from models.road.profile import PROFILE_KINDS, SampledProfile
from models.runtime.errors import InputError

ISO8608_TABLE = PACKAGE_DATA / "iso8608.toml"


# --- ISO 8608 -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Iso8608Class:
    """One roughness class: geometric mean Gd(n0) and the class limits, m^3; n0 in cycles/m."""

    name: str
    gd_n0: float
    lower: float
    upper: float
    n0: float
    w: float
    n_low: float
    n_high: float


def iso8608_class(name: str, table: str | Path = ISO8608_TABLE) -> Iso8608Class:
    """The class ``name`` (A to H) from the ISO 8608 table file."""
    from models.config.schemas import ISO8608

    params = Params.load(table, ISO8608)
    classes = params.section("classes")
    if not classes.has(name):
        raise InputError(table, "classes", f"one of the classes {', '.join(classes.keys())}", name)
    c = classes.section(name)
    ref = params.section("reference")
    return Iso8608Class(
        name=name,
        gd_n0=c.quantity("gd_n0", "m^3", positive=True),
        lower=c.quantity("lower", "m^3", positive=True),
        upper=c.quantity("upper", "m^3", positive=True),
        n0=ref.quantity("n0", "1/m", positive=True),
        w=ref.number("w", positive=True),
        n_low=ref.quantity("n_low", "1/m", positive=True),
        n_high=ref.quantity("n_high", "1/m", positive=True),
    )


def iso8608_psd(n: np.ndarray, gd_n0: float, n0: float = 0.1, w: float = 2.0) -> np.ndarray:
    """ISO 8608 displacement PSD Gd(n) = Gd(n0) (n/n0)^-w, one-sided, m^3; n in cycles/m."""
    return gd_n0 * (np.asarray(n, dtype=float) / n0) ** (-w)


def isotropic_coherence(n: np.ndarray, spacing: float, w: float = 2.0) -> np.ndarray:
    """Cross-spectral ratio rho(n) = G_LR(n) / Gd(n) of two parallel tracks ``spacing`` m apart
    on an isotropic surface whose track PSD falls as n^-w (Kamash & Robson 1978):
    rho(u) = 2^(1-nu)/Gamma(nu) u^nu K_nu(u), u = 2 pi n spacing, nu = w/2; rho(0) = 1."""
    # imported here: scipy.special would cost every simulation 0.3 s of start-up
    from scipy.special import gamma, kv

    nu = 0.5 * w
    u = 2.0 * math.pi * np.asarray(n, dtype=float) * spacing
    rho = np.ones_like(u)
    pos = u > 0
    # u^nu K_nu(u) underflows to 0 * inf beyond u ~ 700; the coherence is 0 there anyway.
    up = np.minimum(u[pos], 700.0)
    rho[pos] = 2.0 ** (1.0 - nu) / gamma(nu) * up**nu * kv(nu, up)
    return rho


def iso8608_tracks(
    length: float,
    dx: float,
    gd_n0: float,
    *,
    n_min: float,
    n_max: float,
    spacing: float,
    taper: float,
    seed: int | list[int],
    n0: float = 0.1,
    w: float = 2.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Left and right tracks of an ISO 8608 road: x (n,) m and z (2, n) m.

    ``gd_n0`` m^3 at ``n0`` cycles/m; the spectrum is synthesised between ``n_min`` and
    ``n_max`` cycles/m; ``spacing`` is the distance between the tracks (m); the first ``taper``
    metres fade in with a raised cosine so the road starts level at z = 0.
    """
    n_samples = int(round(length / dx)) + 1
    if n_max > 0.5 / dx:
        raise ValueError(f"n_max {n_max} cycles/m is above the sampling's Nyquist {0.5 / dx}")
    # Periodic synthesis length: at least the road and one longest wavelength; even for rfft.
    n_gen = max(n_samples, int(math.ceil(1.0 / (n_min * dx))))
    n_gen += n_gen % 2
    span = n_gen * dx
    freqs = np.fft.rfftfreq(n_gen, d=dx)  # cycles/m
    band = (freqs >= n_min) & (freqs <= n_max)
    dn = 1.0 / span
    # E|C_k|^2 = (N/2)^2 * 2 Gd dn gives a one-sided PSD Gd (irfft divides by N).
    scale = np.zeros_like(freqs)
    scale[band] = 0.5 * n_gen * np.sqrt(iso8608_psd(freqs[band], gd_n0, n0, w) * dn)
    rng = np.random.default_rng(seed)
    shape = (2, freqs.size)
    left = scale * (rng.standard_normal(freqs.size) + 1j * rng.standard_normal(freqs.size))
    indep = scale * (rng.standard_normal(freqs.size) + 1j * rng.standard_normal(freqs.size))
    rho = isotropic_coherence(freqs, spacing, w)
    right = rho * left + np.sqrt(1.0 - rho**2) * indep
    coeffs = np.empty(shape, dtype=complex)
    coeffs[0], coeffs[1] = left, right
    z = np.fft.irfft(coeffs, n=n_gen, axis=1)[:, :n_samples]
    x = np.arange(n_samples) * dx
    return x, z * _fade_in(x, taper)


def _fade_in(x: np.ndarray, taper: float) -> np.ndarray:
    """Raised-cosine window from 0 at x = 0 to 1 at x = taper (1 beyond)."""
    if taper <= 0:
        return np.ones_like(x)
    s = np.clip(x / taper, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(math.pi * s)


# --- pavé -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PaveLayout:
    """The setts of a pavé track: course starts and stone lengths along x (m, common to both
    tracks), joint widths (m), stone heights (2, n_courses) m about the mean surface."""

    start: np.ndarray
    stone: np.ndarray
    joint: np.ndarray
    height: np.ndarray


def pave_layout(
    length: float,
    *,
    course_min: float,
    course_max: float,
    joint_min: float,
    joint_max: float,
    height_sd: float,
    height_limit: float,
    seed: int | list[int],
) -> PaveLayout:
    """Draw the courses of setts that cover ``length`` m (documented in the module docstring)."""
    if not (0 < course_min <= course_max and 0 <= joint_min <= joint_max):
        raise ValueError(
            "pavé sizes must satisfy 0 < course_min <= course_max, 0 <= joint_min <= joint_max"
        )
    rng = np.random.default_rng(seed)
    n = int(math.ceil(length / (course_min + joint_min))) + 1  # enough courses, never short
    stone = rng.uniform(course_min, course_max, n)
    joint = rng.uniform(joint_min, joint_max, n)
    height = np.clip(rng.normal(0.0, height_sd, (2, n)), -height_limit, height_limit)
    start = np.concatenate(([0.0], np.cumsum(stone + joint)[:-1]))
    keep = start < length
    return PaveLayout(
        start=start[keep], stone=stone[keep], joint=joint[keep], height=height[:, keep]
    )


def pave_surface(
    layout: PaveLayout, x: np.ndarray, *, crown: float, joint_depth: float
) -> np.ndarray:
    """Height (2, n) m of the pavé at ``x``: crowned stone tops, joints below their neighbours."""
    i = np.clip(np.searchsorted(layout.start, x, side="right") - 1, 0, layout.start.size - 1)
    s = (x - layout.start[i]) / layout.stone[i]  # 0..1 on the stone, > 1 in joint
    on_stone = s <= 1.0
    # Parabolic crown rising ``crown`` from the edges to the middle, shifted so that its mean
    # over the stone is zero (the mean of 1 - 4 (s - 1/2)^2 over a stone is 2/3).
    bulge = crown * (1.0 - 4.0 * (s - 0.5) ** 2) - 2.0 * crown / 3.0
    h = layout.height
    nxt = np.minimum(i + 1, layout.start.size - 1)
    z_stone = h[:, i] + bulge
    # In a joint: ``joint_depth`` below the lower edge of its two neighbouring stones.
    z_joint = np.minimum(h[:, i], h[:, nxt]) - 2.0 * crown / 3.0 - joint_depth
    return np.where(on_stone, z_stone, z_joint)


def pave_tracks(
    length: float,
    dx: float,
    *,
    course_min: float,
    course_max: float,
    joint_min: float,
    joint_max: float,
    joint_depth: float,
    height_sd: float,
    height_limit: float,
    crown: float,
    seed: int | list[int],
) -> tuple[np.ndarray, np.ndarray, PaveLayout]:
    """Left and right tracks of a pavé: x (n,) m, z (2, n) m, and the layout of its setts."""
    layout = pave_layout(
        length,
        course_min=course_min,
        course_max=course_max,
        joint_min=joint_min,
        joint_max=joint_max,
        height_sd=height_sd,
        height_limit=height_limit,
        seed=seed,
    )
    x = np.arange(int(round(length / dx)) + 1) * dx
    return x, pave_surface(layout, x, crown=crown, joint_depth=joint_depth), layout


# --- the registry's builders: an event's [profile] table -> sampled profile -----------------------
def _layout(p: Params) -> tuple[np.ndarray, float]:
    """The profile's uniform abscissa 0..``length`` at ``spacing`` (m) and where the random road
    begins (``position``, m; level road before it, so the response starts from rest)."""
    length = p.quantity("length", "m", positive=True)
    dx = p.quantity("spacing", "m", positive=True)
    start = p.quantity("position", "m", nonnegative=True)
    if start >= length - 10 * dx:
        raise InputError(
            p.file, f"{p.prefix}.position", f"a position well before the end ({length:g} m)", start
        )
    return np.arange(int(round(length / dx)) + 1) * dx, start


def _rng_seed(p: Params, seed: int) -> list[int]:
    """The event's own ``seed`` (a whole number in the file, so the event is fully defined by its
    file) combined with the caller's ``seed`` (0 by default; a campaign varies it to draw other
    realisations of the same road)."""
    own = p.number("seed", nonnegative=True)
    if own != int(own):
        raise InputError(p.file, f"{p.prefix}.seed", "a whole number", own)
    return [int(own), int(seed)]


def _shifted(x: np.ndarray, start: float, z: np.ndarray, x_road: np.ndarray) -> np.ndarray:
    """Two tracks (2, n) on the grid ``x``: level before ``start``, then ``z`` sampled at
    ``x_road`` = x - start."""
    out = np.zeros((2, x.size))
    on = x >= start
    for k in range(2):
        out[k, on] = np.interp(x[on] - start, x_road, z[k])
    return out


@PROFILE_KINDS.register("iso8608")
def iso8608_profile(p: Params, seed: int) -> SampledProfile:
    """Profile kind ``iso8608``: ``class`` (A..H), ``length``, ``spacing``, ``position``,
    ``n_min``, ``n_max``, ``track_spacing``, ``taper``, ``seed``."""
    cls = iso8608_class(p.text("class"))
    x, start = _layout(p)
    dx = x[1] - x[0]
    n_min = p.quantity("n_min", "1/m", positive=True)
    n_max = p.quantity("n_max", "1/m", positive=True)
    if n_max <= n_min or n_max > 0.5 / dx:
        raise InputError(
            p.file,
            f"{p.prefix}.n_max",
            f"a frequency above n_min and at most the Nyquist 1/(2 spacing) = "
            f"{0.5 / dx:g} cycles/m",
            n_max,
        )
    x_road, z = iso8608_tracks(
        x[-1] - start,
        dx,
        cls.gd_n0,
        n_min=n_min,
        n_max=n_max,
        spacing=p.quantity("track_spacing", "m", positive=True),
        taper=p.quantity("taper", "m", nonnegative=True),
        seed=_rng_seed(p, seed),
        n0=cls.n0,
        w=cls.w,
    )
    return SampledProfile(x, _shifted(x, start, z, x_road))


@PROFILE_KINDS.register("pave")
def pave_profile(p: Params, seed: int) -> SampledProfile:
    """Profile kind ``pave``: ``length``, ``spacing``, ``position``, ``course_min``,
    ``course_max``, ``joint_min``, ``joint_max``, ``joint_depth``, ``height_sd``,
    ``height_limit``, ``crown``, ``seed``."""
    q = {
        name: p.quantity(name, "m", nonnegative=True)
        for name in (
            "course_min",
            "course_max",
            "joint_min",
            "joint_max",
            "joint_depth",
            "height_sd",
            "height_limit",
            "crown",
        )
    }
    for lo, hi in (("course_min", "course_max"), ("joint_min", "joint_max")):
        if q[hi] < q[lo]:
            raise InputError(p.file, f"{p.prefix}.{hi}", f"at least {lo}", q[hi])
    if q["course_min"] <= 0:
        raise InputError(p.file, f"{p.prefix}.course_min", "a positive length", q["course_min"])
    x, start = _layout(p)
    x_road, z, _ = pave_tracks(x[-1] - start, x[1] - x[0], seed=_rng_seed(p, seed), **q)
    # Level road meets the pavé at the mean surface (heights are about 0).
    return SampledProfile(x, _shifted(x, start, z, x_road))

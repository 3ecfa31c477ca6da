"""The strength cases' FE solutions (``durability static --case``) of the I-section arm family
(meshes/i_section.py) against an independent frame and beam model of its legs
(tests/beam_model.py): on ``meshes/lower_arm_i_section_legs_best.toml`` meshed in the test's
folder at its own size, and on the shipped arm (``meshes/lower_arm.toml`` / ``.msh``) once it
is an I-section.

The reference:

* the legs' sections: each leg cut at right angles to its centreline (eye to ball joint, the
  hardpoints) at mid-groove from the Tet10 mesh (area, second moments of the exact plane cut of
  the straight-edged elements), against the generator's nominal I-section (the geometry file's
  leg height, flange, flange thickness, web and root radius): between the section with its root
  fillets' true arcs and with their chords (a straight-edged element spanning a fillet);
* the frame: the rigid arm on its bushings' springs (tests/test_beam_reference.py) misses the
  split of the eyes' reactions along the pivot axis by up to 11 % here: the eyes are joined only
  through the legs, which bend in the arm's plane (3 E I / L^3 about 400 N/mm) against bushings
  of 600 and 300 N/mm axially. So the legs and the bridge are Euler-Bernoulli beams (10 mm
  elements, each with the area and second moments of the mesh's cut at its middle, the torsion
  constant by Saint-Venant's approximation), rigid inside the eyes' walls and the ball joint's
  seat, on the bushings' six rates (``stages.static.strength.bushing_springs``) at the eyes,
  under the case's loads (``corner_forces``), solved by the stiffness method in numpy;
* the nominal stress at mid-leg: the free body from the eye to the cut carries the eye's
  reaction from the frame only (in every case: the pad, the damper mount and the ball joint are
  beyond the bridge), and the unsymmetric bending formula on the nominal I-section.

Plane sections at mid-leg hold for two of the stop cases too (jounce-3g, pothole-braking),
unlike on the H-plate: the I-section's web stands across the arm's plane, so its flanges bend
together under the vertical loads (the H-plate's in-plane web let its two ribs bend unequally).
Top-out's rebound stop twists the legs (a torque 15-27 % of the bending moment at mid-leg), and
an I-section's restrained warping then adds a normal stress no Euler-Bernoulli beam has: its
stress comparison is skipped with that reason (its eye reactions are checked). The stop cases'
peaks are elsewhere (at the groove ends by the pad's land), where no beam comparison exists.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from beam_model import (
    cut,
    frame_on_springs,
    i_section,
    normal_stress,
    saint_venant_torsion,
    section_resultant,
)
from test_beam_reference import CASES, EYES, VEHICLE, _solved

from meshes.arm_checks import family
from models.config import schemas
from models.config.params import PACKAGE_DATA, Params
from models.fe.stress_tensor import tensors, von_mises
from models.runtime.paths import PROJECT_ROOT

LEGS_BEST = PROJECT_ROOT / "meshes" / "lower_arm_i_section_legs_best.toml"
SHIPPED = PROJECT_ROOT / "meshes" / "lower_arm.toml"
SHIPPED_IS_I = family(Params.load(SHIPPED, schemas.LOWER_ARM_GEOMETRY)) == "i_section"
ELEMENT = 0.010  # m, the frame's beam elements along the members
KEEP = 0.035  # m, a member's cut keeps the part within this of its centreline's point (the
# 42 x 28 mm leg's half-diagonal 25 mm and a margin; the reactions move by 0.4 % between 30
# and 45 mm, measured 24 Dec 2026)


@pytest.fixture(
    scope="module",
    params=[
        pytest.param("legs_best", id="legs_best"),
        pytest.param(
            "shipped",
            id="shipped",
            marks=pytest.mark.skipif(
                not SHIPPED_IS_I, reason="the shipped arm is not an I-section (the H-plate)"
            ),
        ),
    ],
)
def arm(request, tmp_path_factory):
    """(geometry, FE model and every case solved, the frame's reactions per case, the
    mid-leg cuts) of the committed legs_best geometry meshed here at its own size (about 55 s
    at load 6) or of the shipped arm."""
    if request.param == "shipped":
        geometry, msh = SHIPPED, SHIPPED.with_suffix(".msh")
    else:
        from meshes.generate import generate_arm

        geometry, msh = LEGS_BEST, tmp_path_factory.mktemp("i-section") / "arm.msh"
        generate_arm(msh, None, arm_file=geometry)
    solved = _solved(msh)
    geo = Params.load(geometry, schemas.LOWER_ARM_GEOMETRY)
    return geo, solved, _I_frame(geo, solved)


class _I_frame:
    """The arm's frame and its legs' mid-groove cuts (module doc), in vehicle axes."""

    def __init__(self, geo: Params, solved):
        flex, names, forces, springs, _, frame = solved
        self.nodes, self.elements = np.asarray(flex["nodes"]), np.asarray(flex["elements"])
        self.frame, self.up = frame, frame.rot[:, 2]
        steel = Params.load(PACKAGE_DATA / "materials.toml").section("steel")
        self.E = steel.quantity("E", "Pa")
        self.G = self.E / (2 * (1 + steel.number("nu")))
        hp = VEHICLE.section("hardpoints.lower_arm")
        loc = {k: frame.local(hp.quantity(k, "m")) for k in ("ball_joint", "damper_mount")}
        hub, bridge_y = loc["ball_joint"][:2], loc["damper_mount"][1]
        q = lambda k: geo.quantity(k, "m")  # noqa: E731
        has = lambda k, v: q(f"i_section.{k}") if geo.has(f"i_section.{k}") else v  # noqa: E731
        self.height = has("leg_height", q("i_section.height"))
        self.web, self.root = q("i_section.web"), q("i_section.root")
        b, t = q("i_section.flange"), q("i_section.flange_thickness")
        self.flanges = {
            "front_bushing": (b, t),
            "rear_bushing": (has("rear_flange", b), has("rear_flange_thickness", t)),
        }
        self.points: list[np.ndarray] = []
        self.members: list[tuple[int, int, dict]] = []
        self.mid: dict[str, object] = {}
        on_leg = {}
        for eye in EYES:
            e = frame.local(np.asarray(flex[f"interface_centre.{eye}"]))[:2]
            a = (hub - e) / np.linalg.norm(hub - e)
            width = self.flanges[eye][0]
            # the leg leaves the eye's wall (radius outer / 2 across the pivot axis) here
            wall = (q(f"{eye}.outer") / 2 + width / 2 * abs(a[0])) / abs(a[1])
            junction = (bridge_y - e[1]) / a[1]  # the bridge's centreline
            self._member(e, hub, wall, q("ball_joint.outer") / 2, [junction])
            on_leg[eye] = (e + junction * a, width / 2 / abs(a[1]))
            # mid-groove: halfway between the eye's land and the bridge's (the lands'
            # clearance and the bridge's half width and the leg's from the junction)
            clear = q("section.boss_clearance")
            land = q("i_section.bridge_flange") / 2 + width / 2 + clear
            self.mid[eye] = self._cut(e + 0.5 * (wall + clear + junction - land) * a, a)
        (pf, rf), (pr, rr) = on_leg["front_bushing"], on_leg["rear_bushing"]
        self._member(pr, pf, rr, rf, [])
        # the legs meet at the hub, the bridge's ends lie on the legs: one node each
        pts, inverse = np.unique(np.round(self.points, 9), axis=0, return_inverse=True)
        inverse = inverse.ravel()
        self.points = pts
        self.members = [(inverse[i], inverse[j], p) for i, j, p in self.members]
        eye_node = {
            e: int(np.argmin(np.linalg.norm(pts - flex[f"interface_centre.{e}"], axis=1)))
            for e in EYES
        }
        self.reactions = {}
        for n in names:
            loads = [
                (v[:3], np.asarray(flex[f"interface_centre.{k}"]))
                for k, v in forces[n].arm_loads().items()
            ]
            r, _ = frame_on_springs(
                pts, self.members, {eye_node[e]: springs[e] for e in EYES}, loads
            )
            self.reactions[n] = {e: r[eye_node[e]] for e in EYES}

    def _vehicle(self, x: np.ndarray) -> np.ndarray:
        return self.frame.origin + self.frame.rot @ np.r_[x, 0.0]

    def _cut(self, centre, along):
        c, n = self._vehicle(centre), self.frame.rot @ np.r_[along, 0.0]
        return cut(self.nodes, self.elements, c, n, self.up, lambda x: np.linalg.norm(x - c) < KEEP)

    def _member(self, p0, p1, rigid0: float, rigid1: float, stations: list[float]):
        """Beams from p0 to p1 (arm plane, m), rigid (100 times the stiffness of the cut where
        the flexible part begins) within ``rigid0`` of p0 and ``rigid1`` of p1, with nodes at
        ``stations`` (m from p0) too."""
        length = float(np.linalg.norm(p1 - p0))
        a = (p1 - p0) / length
        ts = np.unique(
            np.r_[
                0.0,
                rigid0,
                length - rigid1,
                length,
                np.arange(rigid0, length - rigid1, ELEMENT),
                stations,
            ]
        )
        first = len(self.points)
        self.points += [self._vehicle(p0 + t * a) for t in ts]
        for k, (t0, t1) in enumerate(zip(ts[:-1], ts[1:])):
            mid = float(np.clip(0.5 * (t0 + t1), rigid0, length - rigid1))
            s = self._cut(p0 + mid * a, a)
            rigid = 100.0 if not rigid0 < 0.5 * (t0 + t1) < length - rigid1 else 1.0
            p = {"A": s.area, "Iy": s.I11, "Iz": s.I22, "J": saint_venant_torsion(s)}
            p = {k2: rigid * v for k2, v in p.items()}
            self.members.append(
                (first + k, first + k + 1, {**p, "E": self.E, "G": self.G, "up": self.up})
            )

    def nominal(self, eye: str, chord: bool = False):
        b, t = self.flanges[eye]
        return i_section(self.height, b, t, self.web, self.root, chord=chord)


def test_the_frame_of_a_cantilever_is_its_formulas():
    """A 1 m cantilever along (1, 1, 0) / sqrt 2 in ten beams, held at its root by a spring
    1e16 times the unit rates: its tip moves under a force across it by P L^3 / (3 E I) about
    either axis, under one along it by P L / (E A), and turns under a couple about its axis by
    T L / (G J) (Gere & Goodno, Mechanics of Materials, 8th ed., eqs. 2-3 and 3-17 and its
    appendix's table of beam deflections, the cantilever's tip load); the root's reaction
    balances the load."""
    E, G, A, Iy, Iz, J, L, P = 200e9, 80e9, 1e-3, 2e-6, 3e-6, 1e-6, 1.0, 1000.0
    x = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    z = np.array([0.0, 0.0, 1.0])
    y = np.cross(z, x)
    points = np.outer(np.linspace(0, L, 11), x)
    props = {"E": E, "G": G, "A": A, "Iy": Iy, "Iz": Iz, "J": J, "up": z}
    members = [(i, i + 1, props) for i in range(10)]
    tip, d = points[-1], 0.01
    for loads, motion, expected in (
        ([(P * z, tip)], lambda u: u[:3] @ z, P * L**3 / (3 * E * Iy)),
        ([(P * y, tip)], lambda u: u[:3] @ y, P * L**3 / (3 * E * Iz)),
        ([(P * x, tip)], lambda u: u[:3] @ x, P * L / (E * A)),
        (
            [(P * z, tip + d * y), (-P * z, tip - d * y)],
            lambda u: u[3:] @ x,
            2 * d * P * L / (G * J),
        ),
    ):
        reactions, u = frame_on_springs(points, members, {0: 1e16 * np.eye(6)}, loads)
        assert motion(u[-1]) == pytest.approx(expected, rel=1e-9)
        np.testing.assert_allclose(reactions[0][:3], -sum(f for f, _ in loads), atol=1e-9 * P)


@pytest.mark.parametrize("eye", sorted(EYES))
def test_leg_sections_cut_from_the_mesh_are_the_generators_i_section(arm, eye):
    """The cut lies between the nominal I-section with its root fillets' arcs (the geometry;
    a fine mesh) and with their chords (the straight-edged cut of elements that span a fillet
    in one edge): measured 24 Dec 2026 on legs_best at 12 mm, area / I11 / I22 at the chords'
    bound to 1e-4 (front 693.1 mm^2, 6.3 % over the arcs', rear 420.1, 10.8 %)."""
    _, _, model = arm
    s = model.mid[eye]
    for got, arcs, chords in zip(
        (s.area, s.I11, s.I22), model.nominal(eye), model.nominal(eye, chord=True)
    ):
        assert arcs * 0.995 <= got <= chords * 1.005
    # principal axes: measured up to 1.6e-3 on the shipped aluminium arm's rear leg (25 Dec 2026)
    assert abs(s.I12) < 2e-3 * s.I22


@pytest.mark.parametrize("name", sorted(CASES))
def test_eye_reactions_against_the_frame_of_the_legs(arm, name):
    """Measured 24 Dec 2026 on legs_best at 12 mm: 0.04-1.25 % of the reaction (the most at
    lateral and kerb-strike's rear eye, where the legs splay the eyes apart along the pivot
    axis: FE 431 N, frame 390 N, the rigid arm 57 N); the torsion constant halved, doubled or
    ten times over moves it by less than 0.01 %."""
    _, (_, names, _, _, res, _), model = arm
    k = names.index(name)
    for eye in EYES:
        fe = res.reaction[eye][k][:3]
        assert np.linalg.norm(model.reactions[name][eye][:3] - fe) <= 0.02 * np.linalg.norm(fe)


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("eye", sorted(EYES))
def test_mid_leg_stress_against_beam_theory_of_the_i_section(arm, name, eye):
    """Beam theory on the nominal section (its fillets' arcs, which the Tet10's curved edges
    carry and a finer mesh's cut approaches) against the FE's normal stress at the cut's
    points, where the section's torque is below 15 % of its bending moment (every case but
    top-out): the peak within the issue's 10 %, plane sections (the FE's normal stress within
    18 % of the peak from its least-squares plane over the section; the H-plate's ribs were 80 %
    off) and the von Mises at the nominal peak's point (a flange's free corner, where beam
    theory's shear vanishes) within 10 %. Measured 24 Dec 2026, the peak beam against the FE's
    at 12 / 7 / 5 mm: legs_best +0.4..+6.8 / -1.9..+8.9 / -2.2..+3.5 % (off the plane 2.2-5.1 /
    1.3-10.1 / 0.4-2.6 %); lower_arm_i_section_light.toml -2.6..+7.1 % at 7 mm, -2.2..+3.8 % at
    5 mm, but at 12 mm its rear leg's FE reads 15-21 % under the beam (3.5 mm flanges, one
    element through them: the FE converges onto the beam as the mesh is refined). Top-out's
    rebound stop twists the legs (torque / bending moment 0.15-0.27) and an open section's
    restrained warping adds a normal stress that is not plane (Vlasov's bimoment), which this
    beam lacks: on the light arm the front leg's FE peak is 17 % over the beam's and 20-23 % of
    it off the plane at 12, 7 and 5 mm alike (on legs_best the peak is within 1.4 % at every
    size, off the plane 22 / 12 / 2.5 %), so there the comparison is skipped with its reason."""
    _, (flex, names, _, _, res, _), model = arm
    k = names.index(name)
    s = model.mid[eye]
    reaction = model.reactions[name][eye]
    centre = np.asarray(flex[f"interface_centre.{eye}"])
    F, M = section_resultant(s, [(reaction[:3], centre, reaction[3:])])
    torque, bending = M @ s.n, np.hypot(M @ s.e1, M @ s.e2)
    if abs(torque) >= 0.15 * bending:
        pytest.skip(f"the leg twists (torque / bending moment {torque / bending:.2f}): warping")
    area, i11, i22 = model.nominal(eye)
    nominal = dataclasses.replace(s, area=area, I11=i11, I22=i22, I12=0.0)
    sigma = normal_stress(nominal, F, M, s.points)
    stress = s.interpolate(res.stress[k])
    fe_sigma = np.einsum("i,kij,j->k", s.n, tensors(stress), s.n)
    assert np.abs(sigma).max() == pytest.approx(np.abs(fe_sigma).max(), rel=0.10)
    p = s.local(s.points)
    fit, *_ = np.linalg.lstsq(np.column_stack([np.ones(len(p)), p]), fe_sigma, rcond=None)
    # off the plane: up to 15.6 % on the shipped aluminium arm (its front leg's 10 mm flanges
    # about one quadratic element thick at the 12.5 mm bulk; braking, 25 Dec 2026)
    assert np.abs(fe_sigma - fit[0] - p @ fit[1:]).max() <= 0.18 * np.abs(fe_sigma).max()
    at = np.argmax(np.abs(sigma))
    assert abs(sigma[at]) == pytest.approx(von_mises(stress, axis=-1)[at], rel=0.10)

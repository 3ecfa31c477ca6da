"""The forged I-section lower arm (the generator's second family) as an OpenCASCADE solid.

Three members, each an I-section (flanges at the top and bottom, a vertical web): the front and
the rear leg from the bushing eyes to the ball-joint hub, and a bridge across them through the
damper mount, in the arm's plane (:class:`meshes.arm.ArmFrame` axes). Why an I-section: the legs
carry the vertical loads (the bump stop's pad, the damper's rebound stop, the ball joint) in
bending, and for bending about the section's horizontal axis the flanges at the extreme fibres
carry it at a fraction of the mass of the H-plate's ribs (second moment of area per area of an I
of height h with thin flanges about h^2 / 4 against h^2 / 12 of a solid rectangle: Roark's
Formulas for Stress and Strain, 8th ed., table A.1, cases 1 and 7).

Built as the forged blank and its machined-as-forged grooves: a full-height plate whose plan is
the three members' strips with round lands at the hub, the damper boss and the pad, fused with
the bosses, every re-entrant edge filleted (:func:`meshes.fillets.fillet_concave`); then each
member's two side grooves cut between its lands, leaving the flanges and the web, the grooves'
inner edges rounded (the root radius, made on the tool before the cut: a box whose edges inside
the part are filleted, the easy case for OpenCASCADE); then the bores.
"""

from __future__ import annotations

import math

import numpy as np

from meshes.arm import ArmFrame, bored_and_placed
from meshes.fillets import concave_sharp_edges, fillet_concave, midpoint
from meshes.sketch import disk
from models.config.params import Params


def _prism(occ, faces: list[int], height: float) -> int:
    """The plan fused from ``faces`` (one face, or an error) extruded up by ``height`` (m)."""
    plan, _ = occ.fuse([(2, faces[0])], [(2, f) for f in faces[1:]])
    if len(plan) != 1:
        raise RuntimeError(f"generator: the I-section arm's plan fell apart into {len(plan)}")
    return [t for d, t in occ.extrude(plan, 0, 0, height) if d == 3][0]


def _strip(occ, p0: np.ndarray, p1: np.ndarray, width: float, z: float) -> int:
    """A rectangle of ``width`` along the segment p0 -> p1 (plan, local axes) at height z."""
    a = (p1 - p0) / np.linalg.norm(p1 - p0)
    s = np.array([-a[1], a[0]]) * width / 2
    pts = [occ.addPoint(*q, z) for q in (p0 - s, p1 - s, p1 + s, p0 + s)]
    lines = [occ.addLine(pts[i], pts[(i + 1) % 4]) for i in range(4)]
    return occ.addPlaneSurface([occ.addCurveLoop(lines)])


def free_intervals(
    p0: np.ndarray,
    p1: np.ndarray,
    side: tuple[float, float],
    lands: list[tuple[np.ndarray, float]],
) -> list[tuple[float, float]]:
    """The stretches (distances from p0, m) of the member p0 -> p1 whose band ``side`` = (lo,
    hi) of signed distances from its centreline (m, positive to the left of p0 -> p1) keeps
    clear of every land (plan centre, radius): where a groove on that side may run."""
    length = float(np.linalg.norm(p1 - p0))
    a = (p1 - p0) / length
    blocked = []
    for c, r in lands:
        t = float((c - p0) @ a)
        s = float(np.cross(a, c - p0))  # signed offset of the land's centre
        gap = max(side[0] - s, s - side[1], 0.0)  # from the centre to the band
        if gap < r:
            reach = math.sqrt(r * r - gap * gap)
            blocked.append((t - reach, t + reach))
    free, start = [], 0.0
    for lo, hi in sorted(blocked):
        if lo > start:
            free.append((start, min(lo, length)))
        start = max(start, hi)
    if start < length:
        free.append((start, length))
    return [(lo, hi) for lo, hi in free if hi > lo]


def _flared_column(gmsh, centre: np.ndarray, z_face: float, top: float, r: float, fillet: float):
    """A column of radius ``r`` (m) standing on the face z = ``z_face`` up to ``top``, with its
    foot's concave fillet: made on a plate under it (OpenCASCADE's easy case), then the plate
    cut away at the face, so that it fuses onto the face tangentially."""
    occ = gmsh.model.occ
    m = 3 * fillet
    column = [
        t
        for d, t in occ.extrude([(2, disk(occ, centre, z_face - m, r))], 0, 0, top - z_face + m)
        if d == 3
    ][0]
    plate = occ.addCylinder(centre[0], centre[1], z_face - m, 0, 0, m, r + 3 * fillet)
    solid = fillet_concave(gmsh, occ.fuse([(3, column)], [(3, plate)])[0][0][1], fillet)
    return _above(occ, solid, z_face)


def _flared_boss(gmsh, d: np.ndarray, r: float, half: float, z_face: float, fillet: float):
    """The damper boss (radius ``r``, axis along x through ``d``, length 2 ``half``; m) on its
    pedestal (a block as wide as the boss from the face z = ``z_face`` up to the axis: the
    boss meets the face along plane walls), with the pedestal's foot filleted as in
    :func:`_flared_column`."""
    occ = gmsh.model.occ
    m = 3 * fillet
    x0, bottom = d[0] - half, z_face - m
    cyl = occ.addCylinder(x0, d[1], d[2], 2 * half, 0, 0, r)
    below = occ.addBox(x0 - 0.01, d[1] - r - 0.01, bottom, 2 * half + 0.02, 2 * r + 0.02, 1.0)
    cyl = occ.intersect([(3, cyl)], [(3, below)])[0][0][1]  # nothing under the plate
    pedestal = occ.addBox(x0, d[1] - r, bottom, 2 * half, 2 * r, d[2] - bottom)
    plate = occ.addBox(x0 - m, d[1] - r - m, bottom, 2 * (half + m), 2 * (r + m), m)
    solid = occ.fuse([(3, cyl)], [(3, pedestal), (3, plate)])[0][0][1]
    solid = fillet_concave(gmsh, solid, fillet)
    return _above(occ, solid, z_face)


def _round_land_corners(gmsh, prism: int, centre: np.ndarray, r_land: float, radius: float) -> int:
    """The blank's prism ``prism`` with its vertical re-entrant edges on the round land of
    radius ``r_land`` (m) about ``centre`` (plan, m) filleted at ``radius`` (m), in one call:
    straight edges through a prism, OpenCASCADE's easy case, before the blank's other fillets."""
    occ = gmsh.model.occ
    occ.synchronize()
    edges = [
        c
        for c in concave_sharp_edges(gmsh, prism)
        if abs(np.linalg.norm(midpoint(gmsh, c)[:2] - centre) - r_land) < 1e-6
    ]
    if not edges:
        raise RuntimeError("generator: no re-entrant edge where the pad's land meets the leg")
    return occ.fillet([prism], edges, [radius])[0][1]


def _above(occ, solid: int, z_face: float) -> int:
    """The part of ``solid`` above z = ``z_face``: a flared boss without its plate, its
    fillet's outer edge on the face (no sliver of the plate left round it to mesh)."""
    keep = occ.addBox(-1.0, -1.0, z_face, 2.0, 2.0, 1.0)
    return occ.intersect([(3, solid)], [(3, keep)])[0][0][1]


def _crotch(f: np.ndarray, r: np.ndarray, b: np.ndarray, half_width: float) -> float:
    """Distance (m) from the hub's centre ``b`` to where the two legs' inner edges meet (legs
    from the eyes ``f`` and ``r`` to ``b``, strips of ``half_width``): half_width / sin of
    half the angle between the legs."""
    u, v = (f - b) / np.linalg.norm(f - b), (r - b) / np.linalg.norm(r - b)
    half = 0.5 * math.acos(float(np.clip(u @ v, -1.0, 1.0)))
    return half_width / math.sin(half)


def _groove_tool(
    gmsh, length: float, inner: float, outer: float, height: float, root: float, taper: float
):
    """One side groove in canonical axes (x along the member from 0, y across from the web's
    face ``inner`` to beyond the flange's edge ``outer``, z about the mid-plane over
    ``height``), its edges inside the part rounded by ``root``; returns the volume tag.

    ``taper`` > 0 (m) runs each end out over that length: in plan the groove is a trapezoid,
    its floor (the web's face) that much shorter at each end than its mouth at the flanges'
    edges, so the web thickens gradually into the land instead of ending at a wall across the
    member (a gradual change of section: Peterson's Stress Concentration Factors, 3rd ed.,
    ch. 3, the shoulder's factor falls as its transition lengthens)."""
    occ = gmsh.model.occ
    if taper > 0:
        plan = [(0.0, outer), (taper, inner), (length - taper, inner), (length, outer)]
        pts = [occ.addPoint(x, y, -height / 2) for x, y in plan]
        lines = [occ.addLine(pts[i], pts[(i + 1) % 4]) for i in range(4)]
        face = occ.addPlaneSurface([occ.addCurveLoop(lines)])
        box = [t for d, t in occ.extrude([(2, face)], 0, 0, height) if d == 3][0]
    else:
        box = occ.addBox(0.0, inner, -height / 2, length, outer - inner, height)
    occ.synchronize()
    edges = []
    for _, c in gmsh.model.getBoundary([(3, box)], combined=False, oriented=False):
        for _, e in gmsh.model.getBoundary([(2, abs(c))], oriented=False):
            y0, y1 = gmsh.model.getBoundingBox(1, abs(e))[1::3]
            if min(y0, y1) < outer - 1e-6 and abs(e) not in edges:  # not on the outside face
                edges.append(abs(e))
    return occ.fillet([box], sorted(edges), [root])[0][1]


def build_i_section_arm(gmsh, vehicle: Params, arm: Params) -> tuple[int, ArmFrame, dict]:
    """The I-section arm's solid in vehicle axes; returns (volume tag, frame, features), as
    :func:`meshes.arm.build_arm` (the features: each bore's centre, axis, radius, length, and
    the pad's face)."""
    occ = gmsh.model.occ
    hp = vehicle.section("hardpoints.lower_arm")
    front, rear = hp.quantity("front_pivot", "m"), hp.quantity("rear_pivot", "m")
    ball, damper = hp.quantity("ball_joint", "m"), hp.quantity("damper_mount", "m")
    pad = hp.quantity("bumpstop_pad", "m")
    frame = ArmFrame(front, rear, ball)
    q = lambda f: arm.quantity(f, "m", positive=True)  # noqa: E731
    H, flange, tf = q("i_section.height"), q("i_section.flange"), q("i_section.flange_thickness")
    # the legs, the hub and the pad's land may stand taller than the bridge and the damper
    # mount's land, whose height the damper boss's axis bounds (meshes/arm_checks.py)
    HL = q("i_section.leg_height") if arm.has("i_section.leg_height") else H
    # the rear leg may be slimmer than the front one (the front eye takes most of the bump
    # stop's load: docs/validation.md)
    rear_of = lambda k, v: q(f"i_section.rear_{k}") if arm.has(f"i_section.rear_{k}") else v  # noqa: E731
    flange_r, tf_r = rear_of("flange", flange), rear_of("flange_thickness", tf)
    web, root, bridge_w = q("i_section.web"), q("i_section.root"), q("i_section.bridge_flange")
    opt = lambda k: q(k) if arm.has(k) else 0.0  # noqa: E731  (optional lengths, none if absent)
    taper = opt("i_section.groove_taper")
    # the rear leg's grooves may run out over their own length (its run-out at the bridge)
    taper_r = q("i_section.rear_groove_taper") if arm.has("i_section.rear_groove_taper") else taper
    clear, fillet = q("section.boss_clearance"), q("section.boss_fillet")
    # the damper mount's land round the boss (the damper's force enters the bridge there): the
    # boss clearance unless the file gives it
    margin_dm = q("damper_mount.land_margin") if arm.has("damper_mount.land_margin") else clear
    # the bridge and the mount's land may reach below the mount's height (i_section.mount_drop,
    # down to the legs' bottom face): the damper mount's face stays where the damper's axis
    # bounds it, the section under it deepens
    drop = opt("i_section.mount_drop")
    f_l, r_l, b_l = frame.local(front)[:2], frame.local(rear)[:2], frame.local(ball)[:2]
    d_l, p_l = frame.local(damper), frame.local(pad)
    up = frame.local_dir(np.array([0.0, 0.0, 1.0]))

    # the bridge: along the pivot axis through the damper mount, leg centreline to centreline
    def on_leg(eye: np.ndarray, y: float) -> np.ndarray:
        return eye + (b_l - eye) * (y - eye[1]) / (b_l[1] - eye[1])

    bf, br = on_leg(f_l, d_l[1]), on_leg(r_l, d_l[1])
    members = [(f_l, b_l, flange), (r_l, b_l, flange_r), (br, bf, bridge_w)]
    thickness, tapers = [tf, tf_r], [taper, taper_r]  # the legs' flanges' and run-outs'
    widths = {"front_bushing": flange, "rear_bushing": flange_r}

    # the bosses (as meshes/arm.py): eyes along the pivot axis, the vertical seat, the damper
    # boss on its pedestal, the pad's column; their lands in plan (centre, radius) stop the
    # grooves
    ex = np.array([1.0, 0.0, 0.0])
    solids, bores, lands = [], {}, []
    for name, centre in (("front_bushing", f_l), ("rear_bushing", r_l)):
        r_out, half = q(f"{name}.outer") / 2, q(f"{name}.length") / 2
        c = np.array([centre[0] - half, centre[1], 0.0])
        solids.append(occ.addCylinder(*c, *(2 * half * ex), r_out))
        bores[name] = (c - 0.01 * ex, 2 * half * ex + 0.02 * ex, q(f"{name}.bore") / 2)
        # the leg leaves the eye's wall (radius r_out across the pivot axis) at this distance
        a = (b_l - centre) / np.linalg.norm(b_l - centre)
        lands.append((centre, (r_out + widths[name] / 2 * abs(a[0])) / abs(a[1]) + clear))
    # the seat is the hub's land itself, the section's full height (a seat standing out of the
    # land met the legs' fillets in faces gmsh could not mesh); its housing's length
    # ball_joint.height fits inside (meshes/arm_checks.py), the bore runs through the land
    r_bj = q("ball_joint.outer") / 2
    through = 2 * HL  # along the tilted axis, past both faces
    c = np.array([b_l[0], b_l[1], 0.0]) - up * through / 2
    bores["ball_joint"] = (c, through * up, q("ball_joint.bore") / 2)
    # the hub's land round the seat reaches past the crotch where the legs' inner edges meet
    # (a crotch at the land's rim leaves a sliver no fillet can round)
    # and leaves a land of clear + fillet round the seat, so that the seat's fillet and those of
    # the legs' corners at the land's rim do not meet
    r_hub = max(r_bj + fillet, _crotch(f_l, r_l, b_l, max(flange, flange_r) / 2)) + clear + fillet
    lands.append((b_l, r_hub + clear))
    r_dm, half_dm = q("damper_mount.outer") / 2, q("damper_mount.length") / 2
    c = d_l - half_dm * ex
    # the boss on its pedestal, its foot's fillet made on it alone (:func:`_flared_boss`: made
    # on the arm, OpenCASCADE's fillet dropped the boss of a 29 mm arm without an error)
    boss = _flared_boss(gmsh, d_l, r_dm, half_dm, H / 2, fillet)
    # the bore runs past the boss's ends (10 mm unless damper_mount.overrun says): on a land
    # taller than twice the bore's bottom it cuts a channel there, whose end is a notch
    run = q("damper_mount.overrun") if arm.has("damper_mount.overrun") else 0.01
    r_bore = q("damper_mount.bore") / 2
    # or (damper_mount.relief) the bore is cut along the boss alone, and at each end a sphere of
    # that radius, larger than the bore's, centred on the axis in the end face, relieves the
    # land: the bore dips below the land's face (the axis is the clearance, 3.9 mm, above it:
    # meshes/arm_checks.py), and a channel cut square there ends in a re-entrant edge across it
    # with the damper interface's (rigid) rim along it, whose corners on the foot fillet were
    # the FVM's critical spot and did not converge; a channel with a ball end left the rim on
    # the smooth channel, no better (docs/validation.md). The sphere meets the bore, the end
    # face, the foot fillet and the land each in a convex edge, the rim inside the bore, clear
    # of the land by the sphere's radius
    reliefs = []
    if arm.has("damper_mount.relief"):  # not with overrun (meshes/arm_checks.py)
        run = 0.0
        for end in (c, c + 2 * half_dm * ex):
            ball = occ.addSphere(*end, q("damper_mount.relief"))
            # its poles on the bore's axis, in the bore and in the air (a pole on the land's
            # cut, the relief's floor, left gmsh a 1D mesh that was no closed loop)
            occ.rotate([(3, ball)], *end, 0, 1, 0, math.pi / 2)
            reliefs.append(ball)
    bores["damper_mount"] = (c - run * ex, (2 * half_dm + 2 * run) * ex, r_bore)
    lands.append((d_l[:2], math.hypot(half_dm, r_dm) + margin_dm))
    r_pad = q("bumpstop_pad.diameter") / 2
    # the pad's column stands square on the arm's plane, its top cut flat at the hardpoint,
    # level in vehicle axes (the bump stop's face); its foot's fillet made on the column alone
    # (:func:`_flared_column`: filleted where it met the blank's top face, OpenCASCADE kept
    # only the column)
    top = p_l[2] + r_pad * abs(up[1]) / up[2] + 0.001
    column = _flared_column(gmsh, p_l[:2], HL / 2, top, r_pad, fillet)
    above = occ.addBox(-1.0, -1.0, 0.0, 2.0, 2.0, 1.0)
    occ.rotate([(3, above)], 0, 0, 0, 1, 0, 0, -math.asin(float(up[1])))
    occ.translate([(3, above)], *p_l)
    flared = occ.cut([(3, column)], [(3, above)])[0][0][1]
    pad_foot = p_l[:2]
    r_pad_land = r_pad + clear + fillet  # room for the column's fillet and the land's corners'
    # the grooves may keep further from the pad's land (i_section.pad_groove_clearance): the
    # front leg runs solid where the stop's force enters it, its section of largest bending
    # moment, and its grooves end where the moment is lower (docs/validation.md)
    pad_gap = opt("i_section.pad_groove_clearance")
    lands.append((pad_foot, r_pad_land + pad_gap))
    # the pad's land may meet the front leg's sides in its own, larger fillet
    # (bumpstop_pad.land_fillet: jounce-3g's peak sits there, on the leg's top face)
    land_fillet = opt("bumpstop_pad.land_fillet")

    def legs_prism(faces: list[int], height: float) -> int:
        prism = _prism(occ, faces, height)
        if land_fillet:
            prism = _round_land_corners(gmsh, prism, pad_foot, r_pad_land, land_fillet)
        return prism

    # the blank: the members' strips and the lands round the hub, the damper and the pad; if
    # the legs stand taller than the mount, the legs' plan (legs, hub, pad) and the mount's
    # (bridge, damper land) make a prism each
    def strips(z0: float, which: slice) -> list[int]:
        return [_strip(occ, p0, p1, w, z0) for p0, p1, w in members[which]]

    def lands_of_legs(z0: float) -> list[int]:
        return [disk(occ, b_l, z0, r_hub), disk(occ, pad_foot, z0, r_pad_land)]

    # the land: the boss's plan and margin_dm round it, its corners rounded by margin_dm (wider
    # than the bridge, it widens the bridge under the boss alone)
    def mount_land(z0: float) -> list[int]:
        x0, y0 = d_l[0] - half_dm - margin_dm, d_l[1] - r_dm - margin_dm
        w, h = 2 * (half_dm + margin_dm), 2 * (r_dm + margin_dm)
        return [occ.addRectangle(x0, y0, z0, w, h, roundedRadius=margin_dm)]

    if HL == H:  # one plan, one prism
        faces = strips(-H / 2, slice(3)) + lands_of_legs(-H / 2) + mount_land(-H / 2)
        blanks = [legs_prism(faces, H)]
    else:
        # the bridge steps down to the mount's height within its own width, three fillets
        # short of the damper's land (a step onto the rear leg's side, a loop of re-entrant
        # edges round the bridge's end, OpenCASCADE failed to fillet); towards the front leg
        # it meets the pad's land at the mount's height
        step = np.array([d_l[0] - half_dm - margin_dm - 3 * fillet, d_l[1]])
        tall = [_strip(occ, br, step, bridge_w, -HL / 2)]
        legs = legs_prism(strips(-HL / 2, slice(2)) + lands_of_legs(-HL / 2) + tall, HL)
        low = [_strip(occ, step, bf, bridge_w, -H / 2 - drop)]
        blanks = [legs, _prism(occ, low + mount_land(-H / 2 - drop), H + drop)]
    fused, _ = occ.fuse([(3, blanks[0])], [(3, s) for s in blanks[1:] + solids])
    if len(fused) != 1:
        raise RuntimeError(f"generator: the arm fell apart into {len(fused)} solids")
    body = fillet_concave(gmsh, fused[0][1], fillet)
    fused, _ = occ.fuse([(3, body)], [(3, flared), (3, boss)])
    if len(fused) != 1:
        raise RuntimeError(f"generator: the pad or the damper boss fell off ({len(fused)} solids)")
    body = fused[0][1]

    # the members' land positions include where the other members cross them
    # and the legs may run solid further past the bridge (i_section.bridge_groove_clearance:
    # where the rear leg's run-out meets the bridge, the lateral and braking cases' peak)
    gap_b = opt("i_section.bridge_groove_clearance")
    nodes = [
        (bf, bridge_w / 2 + flange / 2 + clear + gap_b),
        (br, bridge_w / 2 + flange_r / 2 + clear + gap_b),
    ]
    tools = []
    for (p0, p1, w), t_f, run_out in zip(members[:2], thickness, tapers):  # the bridge stays solid
        a = (p1 - p0) / np.linalg.norm(p1 - p0)
        angle = math.atan2(a[1], a[0])
        for side in (1.0, -1.0):  # each side's groove between the lands on that side
            band = (web / 2, w / 2) if side > 0 else (-w / 2, -web / 2)
            for lo, hi in free_intervals(p0, p1, band, lands + nodes):
                if hi - lo < 4 * root + 2 * run_out:  # too short to hold its rounded ends
                    continue
                t = _groove_tool(gmsh, hi - lo, web / 2, w / 2 + 0.003, HL - 2 * t_f, root, run_out)
                if side < 0:
                    occ.mirror([(3, t)], 0, 1, 0, 0)
                occ.rotate([(3, t)], 0, 0, 0, 0, 0, 1, angle)
                start = p0 + lo * a
                occ.translate([(3, t)], start[0], start[1], 0.0)
                tools.append((3, t))
    tools += [(3, t) for t in reliefs]  # the damper bore's reliefs, if any
    if tools:
        cut, _ = occ.cut([(3, body)], tools)
        if len(cut) != 1:
            raise RuntimeError(f"generator: the grooves split the arm into {len(cut)} solids")
        body = cut[0][1]
    return bored_and_placed(occ, body, bores, frame, pad, r_pad)

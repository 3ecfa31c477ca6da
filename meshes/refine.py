"""Local mesh refinement at the arm's hot spots: a gmsh background size field.

A fillet's peak stress converges only when the elements on it are a fraction of its radius
(element size at most a third of the fillet radius: three quadratic elements round a quarter
fillet resolve its stress gradient; Tet10 with one element across a 3-4 mm fillet left 26 % of
the surface stress as a spurious traction). Refining the whole arm to that size would multiply
its node count (and the reduce and stress times) several-fold, so the fine size is applied only
on the curved faces (fillets and boss walls) that come within ``radius`` of a hot spot, and only
inside that ball: per spot,

    size = max(Threshold(Distance(curved faces near the spot)), Ball(spot)),

each growing linearly from ``size`` to the global size ``h`` over ``grow``; the arm's field is
the minimum over the spots. A spot may have its own size (``refinement.spot_size_ratios``, so
that the spots that need it are finer without refining the others) and a ball of its own
meshed at its size throughout, plane faces too (``refinement.spot_ball_radii``: a peak on a
plane face away from the curved faces). Plane faces are left out of the distance (gmsh samples a face's
distance on a parametric grid, too coarse on the arm's large plane faces); the elements on a
plane face next to a refined fillet are graded by their distance to it.

Thin walls (:func:`thin_walls`, optional keys of the geometry file's ``[refinement]``) get a size
of their own over their whole extent, from their faces growing to ``h`` over ``wall_grow``:

* the bushing bores, ``bore_size``: an element spanning a thin eye wall with a face on its bore
  folds when that face is curved onto the cylinder (its chord's sagitta ``s^2 / (8 R)``, 1.0 mm
  for a 12.6 mm edge on the 20 mm bore, against the 2-3 mm its fourth corner stood off the bore
  on an I-section's 6 mm eye wall), and straightening it leaves the bore's nodes off the
  cylinder;
* the legs' grooves of the I-section (its flanges and their root fillets), ``flange_size_ratio``
  times each leg's flange thickness: a flange thinner than a third of the bulk's size meshes
  into flat tetrahedra (slivers) and folded curved Tet10, and its bending stress reads low.
"""

from __future__ import annotations

import numpy as np


def _near(gmsh, dim: int, tag: int, centre: np.ndarray, radius: float) -> bool:
    """Whether the entity's bounding box comes within ``radius`` of ``centre``."""
    box = np.array(gmsh.model.getBoundingBox(dim, tag))
    nearest = np.clip(centre, box[:3], box[3:])
    return float(np.linalg.norm(nearest - centre)) <= radius


def hot_spot_faces(
    gmsh, body: int, centre: np.ndarray, radius: float, exclude: set[int]
) -> list[int]:
    """Curved boundary faces of the body (not planes, not in ``exclude``) near ``centre``."""
    faces = sorted(abs(s) for _, s in gmsh.model.getBoundary([(3, body)], oriented=False))
    return [
        s
        for s in faces
        if s not in exclude
        and gmsh.model.getType(2, s) != "Plane"
        and _near(gmsh, 2, s, centre, radius)
    ]


def _graded(field, faces: list[int], size: float, h: float, grow: float) -> int:
    """A Threshold field: ``size`` on ``faces``, growing linearly to ``h`` over ``grow`` (m)."""
    d = field.add("Distance")
    field.setNumbers(d, "SurfacesList", faces)
    field.setNumber(d, "Sampling", 60)
    t = field.add("Threshold")
    field.setNumber(t, "InField", d)
    field.setNumber(t, "SizeMin", size)
    field.setNumber(t, "SizeMax", h)
    field.setNumber(t, "DistMin", 0.0)
    field.setNumber(t, "DistMax", grow)
    return t


def set_hot_spot_field(
    gmsh,
    body: int,
    spots: np.ndarray,
    radius: float,
    size: float,
    h: float,
    grow: float,
    exclude: set[int] = frozenset(),
    walls: tuple = (),
    balls: np.ndarray | None = None,
) -> dict:
    """Install the background size field (see the module doc); all lengths in m.

    spots: (k, 3) hot-spot centres in the model's axes; size: the spots' element size, one for
    all or (k,) one per spot (:func:`meshes.arm_checks.spot_sizes`); walls: (faces, size, grow)
    per thin wall (:func:`thin_walls`), none by default; balls: (k,) radii of a ball round each
    spot meshed at its size throughout, plane faces too (0: none; a peak on a plane face, away
    from the curved faces that grade the elements next to it), none by default. Returns what
    was refined: the number of spots and of their faces (and, with walls, of the walls' faces,
    with balls, of the balls). Deterministic (the faces are taken in tag order).
    """
    field = gmsh.model.mesh.field
    per_spot, n_faces, n_balls = [], 0, 0
    spots = np.atleast_2d(spots)
    sizes = np.broadcast_to(np.asarray(size, float), len(spots))
    for c, fine, solid in zip(
        spots, sizes.tolist(), [0.0] * len(spots) if balls is None else balls
    ):
        faces = hot_spot_faces(gmsh, body, c, radius, set(exclude))
        if not faces:
            raise RuntimeError(
                f"generator: no curved face within {radius * 1e3:.0f} mm of the "
                f"hot spot {np.round(c * 1e3, 1).tolist()} mm"
            )
        n_faces += len(faces)
        t = _graded(field, faces, fine, h, grow)
        b = _ball(field, c, radius, fine, h, grow)
        m = field.add("Max")
        field.setNumbers(m, "FieldsList", [t, b])
        per_spot.append(m)
        if solid > 0:
            per_spot.append(_ball(field, c, float(solid), fine, h, grow))
            n_balls += 1
    wall_faces = 0
    for faces, wall_size, wall_grow in walls:
        wall_faces += len(faces)
        per_spot.append(_graded(field, faces, min(wall_size, h), h, wall_grow))
    total = field.add("Min")
    field.setNumbers(total, "FieldsList", per_spot)
    field.setAsBackgroundMesh(total)
    # the field alone sets the size: no extension of boundary sizes, none from points/curvature
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    refined = {"hot_spots": len(spots), "refined_faces": n_faces}
    if walls:
        refined["wall_faces"] = wall_faces
    return {**refined, "balls": n_balls} if balls is not None else refined


def _ball(field, centre: np.ndarray, radius: float, size: float, h: float, grow: float) -> int:
    """A Ball field: ``size`` within ``radius`` of ``centre``, growing to ``h`` over ``grow``."""
    b = field.add("Ball")
    for key, v in zip(("XCenter", "YCenter", "ZCenter"), centre):
        field.setNumber(b, key, float(v))
    field.setNumber(b, "Radius", radius)
    field.setNumber(b, "Thickness", grow)
    field.setNumber(b, "VIn", size)
    field.setNumber(b, "VOut", h)
    return b


def _strip_faces(gmsh, body, frame, p0, p1, half_width: float, end: float, exclude) -> list[int]:
    """Curved faces of the body (not in ``exclude``) whose bounding box's centre lies in the
    plan strip p0 -> p1 (vehicle axes, m) of ``half_width`` (plus 2 mm), ``end`` clear of both
    ends: a leg's grooves between its eye and its hub."""
    a0, a1 = frame.local(p0)[:2], frame.local(p1)[:2]
    length = float(np.linalg.norm(a1 - a0))
    u = (a1 - a0) / length
    found = []
    for _, s in gmsh.model.getBoundary([(3, body)], oriented=False):
        s = abs(s)
        if s in exclude or gmsh.model.getType(2, s) == "Plane":
            continue
        box = np.array(gmsh.model.getBoundingBox(2, s))
        m = frame.local(0.5 * (box[:3] + box[3:]))[:2] - a0
        if end < m @ u < length - end and abs(m[0] * u[1] - m[1] * u[0]) < half_width + 0.002:
            found.append(s)
    return sorted(found)


def _leg_quantity(arm, prefix: str, key: str) -> float:
    """An I-section leg's length (m): ``i_section.<prefix><key>``, or the front leg's if the
    file leaves the rear's out (meshes/i_section.py)."""
    field = f"i_section.{prefix}{key}"
    return arm.quantity(field if arm.has(field) else f"i_section.{key}", "m", positive=True)


def thin_walls(gmsh, body: int, arm, frame, features: dict, faces: dict, h: float) -> list:
    """(faces, size, grow) of the thin walls the geometry file ``arm`` refines (module doc),
    empty without its ``refinement.wall_grow``: the bushing bores' faces (``faces``: the
    interfaces' face tags) at ``refinement.bore_size``; each I-section leg's curved faces
    between its eye's wall and its hub at ``refinement.flange_size_ratio`` times its flange's
    thickness, where that is below the bulk's ``h``. ``features``: the generator's bores
    (centre, axis, radius, length), vehicle axes; lengths in m."""
    if not arm.has("refinement.wall_grow"):
        return []
    grow = arm.quantity("refinement.wall_grow", "m", positive=True)
    walls = []
    if arm.has("refinement.bore_size"):
        bores = sorted(t for eye in ("front_bushing", "rear_bushing") for t in faces[eye])
        walls.append((bores, arm.quantity("refinement.bore_size", "m", positive=True), grow))
    if arm.has("refinement.flange_size_ratio") and arm.has("i_section.flange_thickness"):
        ratio = arm.number("refinement.flange_size_ratio", positive=True)
        interfaces = {t for tags in faces.values() for t in tags}
        hub = features["ball_joint"][0]
        for eye, prefix in (("front_bushing", ""), ("rear_bushing", "rear_")):
            size = ratio * _leg_quantity(arm, prefix, "flange_thickness")
            if size >= h:
                continue
            width = _leg_quantity(arm, prefix, "flange")
            end = arm.quantity(f"{eye}.outer", "m", positive=True) / 2
            leg = _strip_faces(gmsh, body, frame, features[eye][0], hub, width / 2, end, interfaces)
            if leg:
                walls.append((leg, size, grow))
    return walls

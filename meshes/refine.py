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
the minimum over the spots. Plane faces are left out of the distance (gmsh samples a face's
distance on a parametric grid, too coarse on the arm's large plane faces); the elements on a
plane face next to a refined fillet are graded by their distance to it.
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


def set_hot_spot_field(
    gmsh,
    body: int,
    spots: np.ndarray,
    radius: float,
    size: float,
    h: float,
    grow: float,
    exclude: set[int] = frozenset(),
) -> dict:
    """Install the background size field (see the module doc); all lengths in m.

    spots: (k, 3) hot-spot centres in the model's axes. Returns what was refined: the number of
    spots and of faces. Deterministic (the faces are taken in tag order).
    """
    field = gmsh.model.mesh.field
    per_spot, n_faces = [], 0
    for c in np.atleast_2d(spots):
        faces = hot_spot_faces(gmsh, body, c, radius, set(exclude))
        if not faces:
            raise RuntimeError(
                f"generator: no curved face within {radius * 1e3:.0f} mm of the "
                f"hot spot {np.round(c * 1e3, 1).tolist()} mm"
            )
        n_faces += len(faces)
        d = field.add("Distance")
        field.setNumbers(d, "SurfacesList", faces)
        field.setNumber(d, "Sampling", 60)
        t = field.add("Threshold")
        field.setNumber(t, "InField", d)
        field.setNumber(t, "SizeMin", size)
        field.setNumber(t, "SizeMax", h)
        field.setNumber(t, "DistMin", 0.0)
        field.setNumber(t, "DistMax", grow)
        b = field.add("Ball")
        for key, v in zip(("XCenter", "YCenter", "ZCenter"), c):
            field.setNumber(b, key, float(v))
        field.setNumber(b, "Radius", radius)
        field.setNumber(b, "Thickness", grow)
        field.setNumber(b, "VIn", size)
        field.setNumber(b, "VOut", h)
        m = field.add("Max")
        field.setNumbers(m, "FieldsList", [t, b])
        per_spot.append(m)
    total = field.add("Min")
    field.setNumbers(total, "FieldsList", per_spot)
    field.setAsBackgroundMesh(total)
    # the field alone sets the size: no extension of boundary sizes, none from points/curvature
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    return {"hot_spots": len(per_spot), "refined_faces": n_faces}

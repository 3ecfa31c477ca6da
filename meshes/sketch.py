"""Plan-form sketches for the arm: outlines of tangent lines and arcs as gmsh OCC plane surfaces.

Everything lies in a plane z = const of the arm's local axes; coordinates in metres.
"""

from __future__ import annotations

import math

import numpy as np


def hull_of_circles(occ, circles: list[tuple[np.ndarray, float]], z: float) -> int:
    """Plane surface at height z bounded by the convex hull of circles given counter-clockwise.

    Consecutive circles are joined by their outer common tangent: with d the unit vector from
    centre i to centre j (distance L), the outward normal n satisfies n.d = (r_i - r_j)/L.
    """
    k = len(circles)
    normals = []
    for i in range(k):
        (ci, ri), (cj, rj) = circles[i], circles[(i + 1) % k]
        d = cj - ci
        length = float(np.linalg.norm(d))
        d = d / length
        a = (ri - rj) / length
        right = np.array([d[1], -d[0]])
        normals.append(a * d + math.sqrt(1.0 - a * a) * right)
    centres = [occ.addPoint(c[0], c[1], z) for c, _ in circles]
    # tangent points: on circle i, where the tangent from circle i-1 arrives and where the one
    # to circle i+1 leaves
    arrive = [occ.addPoint(*(c + r * normals[i - 1]), z) for i, (c, r) in enumerate(circles)]
    leave = [occ.addPoint(*(c + r * normals[i]), z) for i, (c, r) in enumerate(circles)]
    curves = []
    for i in range(k):
        curves.append(occ.addCircleArc(arrive[i], centres[i], leave[i]))
        curves.append(occ.addLine(leave[i], arrive[(i + 1) % k]))
    loop = occ.addCurveLoop(curves)
    return occ.addPlaneSurface([loop])


def outer_tangent(
    c1: np.ndarray, r1: float, c2: np.ndarray, r2: float
) -> tuple[np.ndarray, np.ndarray]:
    """A point and the outward unit normal of the outer tangent from circle 1 to circle 2 (CCW)."""
    d = c2 - c1
    length = float(np.linalg.norm(d))
    d = d / length
    a = (r1 - r2) / length
    n = a * d + math.sqrt(1.0 - a * a) * np.array([d[1], -d[0]])
    return c1 + r1 * n, n


def disk(occ, centre: np.ndarray, z: float, r: float) -> int:
    """A disc bounded by two half circles (a closed one-edge circle defeats OCC's fillets)."""
    halves = [
        occ.addCircle(centre[0], centre[1], z, r, angle1=a, angle2=a + math.pi)
        for a in (0.0, math.pi)
    ]
    return occ.addPlaneSurface([occ.addCurveLoop(halves)])


def line_meet(p1, n1, p2, n2) -> np.ndarray:
    """Intersection of the lines {x: n1.(x-p1)=0} and {x: n2.(x-p2)=0}."""
    a = np.array([n1, n2])
    b = np.array([n1 @ p1, n2 @ p2])
    return np.linalg.solve(a, b)


def rounded_polygon(occ, corners: list[np.ndarray], radii: list[float], z: float) -> int:
    """Plane surface of a convex polygon (CCW corners) whose corners are rounded (radius 0 = sharp)."""
    k = len(corners)
    pts_in, pts_out, centres = [], [], []
    for i in range(k):
        p, r = corners[i], radii[i]
        prev, nxt = corners[i - 1], corners[(i + 1) % k]
        if r <= 0:
            pid = occ.addPoint(p[0], p[1], z)
            pts_in.append(pid), pts_out.append(pid), centres.append(None)
            continue
        a = (prev - p) / np.linalg.norm(prev - p)
        b = (nxt - p) / np.linalg.norm(nxt - p)
        half = 0.5 * math.acos(float(np.clip(a @ b, -1, 1)))
        dist = r / math.tan(half)
        bis = (a + b) / np.linalg.norm(a + b)
        c = p + bis * (r / math.sin(half))
        pts_in.append(occ.addPoint(*(p + a * dist), z))
        pts_out.append(occ.addPoint(*(p + b * dist), z))
        centres.append(occ.addPoint(c[0], c[1], z))
    curves = []
    for i in range(k):
        if centres[i] is not None:
            curves.append(occ.addCircleArc(pts_in[i], centres[i], pts_out[i]))
        curves.append(occ.addLine(pts_out[i], pts_in[(i + 1) % k]))
    loop = occ.addCurveLoop(curves)
    return occ.addPlaneSurface([loop])

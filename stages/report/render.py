"""Headless picture of a body's surface coloured by a nodal field (stress, damage, ...).

matplotlib's Agg backend with a Poly3DCollection: no display and no OpenGL needed. Faces are
depth-sorted by matplotlib (painter's algorithm), so on strongly concave parts a hidden face can
show through; faces are shaded by a fixed light so that the shape reads (the colour bar gives the
unshaded colours). 6-node triangles are split into their four linear sub-triangles so that the
quadratic mesh's mid-edge values are drawn too.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from models.fe.stress_tensor import von_mises  # noqa: E402
from models.fe.tet10 import linear_subtriangles  # noqa: E402

_LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


def render_surface_field(
    nodes: np.ndarray,
    triangles: np.ndarray,
    field: np.ndarray,
    out_png: str | Path,
    title: str,
    label: str,
    *,
    cmap: str = "turbo",
    elev: float = 35.0,
    azim: float = -60.0,
    log: bool = False,
    vmin: float | None = None,
    vmax: float | None = None,
) -> Path:
    """Write a PNG of the surface ``triangles`` (nt, 3|6) of ``nodes`` (n, 3) coloured by the
    nodal ``field`` (n,); ``label`` names the colour bar (quantity and unit). Returns the path.

    The caller writes to a temporary path where atomicity matters (pipeline.artifacts)."""
    nodes = np.asarray(nodes, float)
    field = np.asarray(field, float)
    tris = linear_subtriangles(np.asarray(triangles))
    xyz = nodes[tris]  # (nt, 3, 3)
    face_value = field[tris].mean(axis=1)
    lo = np.nanmin(face_value) if vmin is None else vmin
    hi = np.nanmax(face_value) if vmax is None else vmax
    if log:
        lo = max(lo, hi * 1e-6) if hi > 0 else 1e-12
        norm: mcolors.Normalize = mcolors.LogNorm(lo, max(hi, lo * 10))
    else:
        norm = mcolors.Normalize(lo, hi if hi > lo else lo + 1.0)
    mapper = plt.get_cmap(cmap)
    rgba = mapper(norm(np.clip(face_value, norm.vmin, norm.vmax)))
    normal = np.cross(xyz[:, 1] - xyz[:, 0], xyz[:, 2] - xyz[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    shade = 0.55 + 0.45 * np.abs(normal @ _LIGHT)
    rgba[:, :3] *= shade[:, None]

    fig = plt.figure(figsize=(8.0, 6.0), dpi=120)
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(xyz, facecolors=rgba, edgecolors="none", linewidths=0.0))
    # true scale: each axis spans the body's own extent, the box has the same proportions
    lo_xyz, hi_xyz = nodes.min(axis=0), nodes.max(axis=0)
    extent = np.maximum(hi_xyz - lo_xyz, 0.05 * (hi_xyz - lo_xyz).max())
    centre = 0.5 * (lo_xyz + hi_xyz)
    for setter, c, e in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre, extent):
        setter(c - 0.5 * e, c + 0.5 * e)
    ax.set_box_aspect(tuple(extent / extent.max()), zoom=1.05)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=mapper)
    fig.colorbar(sm, ax=ax, shrink=0.6, pad=0.12, label=label)
    fig.tight_layout()
    out_png = Path(out_png)
    fig.savefig(out_png, format="png")
    plt.close(fig)
    return out_png


def mode_stress_at_1mm(mode_basis: np.ndarray, stress_modes: np.ndarray, mode: int) -> np.ndarray:
    """Von Mises stress (MPa) of each node in ``mode`` scaled to 1 mm peak displacement (a
    readable scale): ``mode_basis`` (n_dof, n_modes) m per unit modal coordinate,
    ``stress_modes`` (n_nodes, 6, n_modes) Pa per unit modal coordinate."""
    scale = 1e-3 / np.abs(mode_basis[:, mode]).max()
    return von_mises(stress_modes[:, :, mode], axis=1) * scale / 1e6

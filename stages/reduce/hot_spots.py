"""Hot spots of the stress modes: where the recovered surface stress is not converged.

The stress modes themselves (nodal stress of each mode shape) are recovered by
:func:`models.fe.stress_modes.stress_modes`, which the static stage shares.
"""

from __future__ import annotations

import numpy as np

# A hot-spot node whose recovered stress leaves more than this traction on its free surface is
# not converged (chosen: 10 %, twice the 5 % aim of the shipped arm's convergence study, docs/validation.md).
TRACTION_WARNING = 0.10
HOT_SPOT_SHARE = 0.9  # a mode's hot-spot nodes: surface von Mises within 10 % of its peak


def hot_spot_residuals(
    nodes: np.ndarray,
    surface_triangles: np.ndarray,
    surface_nodes: np.ndarray,
    modes: np.ndarray,
    exclude: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Traction residual |sigma n| / max |sigma_i| at each mode's hot-spot nodes.

    modes: stress modes (n_nodes, 6, m). A mode's hot-spot nodes are its surface nodes (minus
    ``exclude``: the interfaces, where the rigid RBE2 patch carries load) whose von Mises stress
    is within ``HOT_SPOT_SHARE`` of its largest. Returns (node, mode, residual) arrays, one row
    per hot-spot node and mode.
    """
    from models.fe.stress_tensor import traction_residual
    from models.fe.stress_tensor import von_mises as vm
    from models.fe.tet10 import vertex_normals

    surf = np.setdiff1d(surface_nodes, exclude if exclude is not None else [])
    normals = vertex_normals(nodes, surface_triangles)[surf]
    out_node, out_mode, out_res = [], [], []
    for j in range(modes.shape[2]):
        s = modes[surf, :, j]
        v = vm(s, axis=1)
        hot = np.flatnonzero(v >= HOT_SPOT_SHARE * v.max())
        out_node.append(surf[hot])
        out_mode.append(np.full(len(hot), j))
        out_res.append(traction_residual(s[hot], normals[hot]))
    return np.concatenate(out_node), np.concatenate(out_mode), np.concatenate(out_res)

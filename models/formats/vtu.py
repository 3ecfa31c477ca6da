"""VTK XML unstructured grids (``.vtu``): a Tet4 or Tet10 volume mesh with point data, for
ParaView and any VTK viewer."""

from __future__ import annotations

from pathlib import Path

import meshio
import numpy as np

from models.runtime.errors import InputError

VTK_CELLS = {4: "tetra", 10: "tetra10"}


def write_vtu(
    path: Path,
    nodes: np.ndarray,
    elements: np.ndarray,
    at_nodes: np.ndarray,
    fields: dict[str, np.ndarray],
) -> None:
    """Write the mesh (``nodes`` (n, 3), ``elements`` (e, 4 or 10) node indices) to ``path``
    with one point-data array per field; ``fields[name][i]`` belongs to node ``at_nodes[i]``,
    every other node (not assessed: the interior) gets NaN."""
    cell = VTK_CELLS.get(elements.shape[1])
    if cell is None:
        raise InputError(None, "elements", "Tet4 or Tet10 elements", elements.shape[1])
    point_data = {}
    for name, values in fields.items():
        full = np.full(nodes.shape[0], np.nan)
        full[at_nodes] = values
        point_data[name] = full
    mesh = meshio.Mesh(nodes, [(cell, elements)], point_data=point_data)
    meshio.write(path, mesh, file_format="vtu")

"""VTK unstructured grids (.vtu XML, .vtk legacy): no named sets; interfaces come from selectors."""

from __future__ import annotations

from pathlib import Path

import stages.mesh_import._meshio as _meshio
from stages.mesh_import.raw import VolumeMesh, from_meshio


def read(path: Path) -> VolumeMesh:
    return from_meshio(_meshio.read(path, "vtu", "VTK XML (.vtu)"), path)


def read_legacy(path: Path) -> VolumeMesh:
    return from_meshio(_meshio.read(path, "vtk", "VTK legacy (.vtk)"), path)

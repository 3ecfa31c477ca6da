"""Gmsh .msh (2.2 and 4.1): interfaces are physical groups (surfaces), in the file's order."""
from __future__ import annotations

from pathlib import Path

import stages.mesh_import._meshio as _meshio
from stages.mesh_import.raw import VolumeMesh, from_meshio


def read(path: Path) -> VolumeMesh:
    return from_meshio(_meshio.read(path, "gmsh", "Gmsh mesh"), path)

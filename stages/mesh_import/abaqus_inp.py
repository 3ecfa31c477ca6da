"""Abaqus .inp: C3D4 / C3D10 elements; interfaces are node sets (*NSET) and surface element sets.

Export from gmsh with ``Mesh.SaveGroupsOfNodes = -1100`` and ``Mesh.SaveGroupsOfElements =
-1000`` (node sets, no surface elements: meshio cannot read CPS6).
"""

from __future__ import annotations

from pathlib import Path

import stages.mesh_import._meshio as _meshio
from stages.mesh_import.raw import VolumeMesh, from_meshio


def read(path: Path) -> VolumeMesh:
    return from_meshio(_meshio.read(path, "abaqus", "Abaqus input"), path)

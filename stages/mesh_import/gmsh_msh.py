"""Gmsh .msh (2.2 and 4.1): interfaces are physical groups (surfaces), in the file's order."""

from __future__ import annotations

from pathlib import Path

import stages.mesh_import._meshio as _meshio
from models.runtime.errors import InputError
from stages.mesh_import.raw import VolumeMesh, from_meshio

# what another format's file starts with, for the message when one is named .msh
_LOOKS_LIKE = (
    (
        "Nastran deck (name it .bdf or .nas)",
        ("GRID", "CTETRA", "BEGIN BULK", "SOL ", "CEND", "$", "INIT MASTER"),
    ),
    ("Abaqus input (name it .inp)", ("*HEADING", "*NODE", "*PART")),
    ("VTK file (name it .vtk or .vtu)", ("# VTK", "<?XML", "<VTKFILE")),
)


def _check_header(path: Path) -> None:
    """A Gmsh file starts with ``$MeshFormat`` (ASCII and binary alike); say what else it is."""
    with open(path, "rb") as f:
        head = f.read(4096)
    if head.lstrip().startswith(b"$MeshFormat"):
        return
    text = head.decode("latin-1").upper()
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    for what, marks in _LOOKS_LIKE:
        if any(ln.startswith(m) for ln in lines for m in marks):
            raise InputError(
                path, None, "a Gmsh .msh file (starting with $MeshFormat)", f"a {what}"
            )
    raise InputError(
        path,
        None,
        "a Gmsh .msh file (starting with $MeshFormat)",
        f"a file starting with {head[:24]!r}" if head else "an empty file",
    )


def read(path: Path) -> VolumeMesh:
    _check_header(path)
    return from_meshio(_meshio.read(path, "gmsh", "Gmsh mesh"), path)

"""The elastic material of the body to reduce: a table of the materials file, or the mesh's
own (``material.E|nu|rho``, e.g. a Nastran deck's MAT1)."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from models.config.materials import load_elastic
from models.fe.assembly import Material
from models.runtime.errors import InputError


def elastic_material(path: Path, name: str) -> Material:
    """E (Pa), nu, rho (kg/m^3) of ``[name]`` in the materials file ``path`` (unknown name ->
    InputError), through the project's one materials loader."""
    e = load_elastic(path, name)
    return Material(E=e.E, nu=e.nu, rho=e.rho)


def mesh_material(mesh: Mapping[str, np.ndarray], path: Path) -> Material:
    """The mesh artifact's own material (``material.E|nu|rho``, SI); a mesh without one is bad
    input naming its file ``path``."""
    if not all(f"material.{k}" in mesh for k in ("E", "nu", "rho")):
        raise InputError(
            path,
            "material.E",
            "a mesh with its own material (a Nastran deck's MAT1), or --material NAME",
        )
    return Material(
        E=float(mesh["material.E"]), nu=float(mesh["material.nu"]), rho=float(mesh["material.rho"])
    )

"""A rigid part from its surface: mass, centre of mass and inertia tensor for a density.

trimesh integrates over the closed surface by the divergence theorem (exact for the polyhedron;
Eberly, "Polyhedral Mass Properties", 2002). The inertia is about the centre of mass, in the
mesh axes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from models.config.params import Params
from models.runtime.errors import InputError
from stages.mesh_import.stl_surface import read_surface
from stages.mesh_import.units import length_scale


def part_density(path: Path, density: float | None, part: Params | None) -> float:
    """A rigid part's density (kg/m^3): ``density`` when given (``--density``), else the part
    table's ``density``; neither is bad input naming the surface file ``path``."""
    if density is not None:
        return density
    if part is not None:
        return part.quantity("density", "kg/m^3", positive=True)
    raise InputError(
        path,
        "density",
        "--density or --part NAME (density in the parts file) for a rigid STL part",
    )


def rigid_part(
    path: str | Path, density: float, units: str | None = None
) -> tuple[dict[str, np.ndarray], dict]:
    """The rigid-part artifact's arrays (SI) and a summary for the log."""
    path = Path(path)
    if not np.isfinite(density) or density <= 0:
        raise InputError(path, "density", "a positive density in kg/m^3", density)
    mesh = read_surface(path)
    scale = length_scale(mesh.vertices, units, path)
    if scale != 1.0:
        mesh.apply_scale(scale)
    mesh.density = density
    arrays = {
        "mass": np.array(float(mesh.mass)),
        "centre_of_mass": np.asarray(mesh.center_mass, dtype=float),
        "inertia": np.asarray(mesh.moment_inertia, dtype=float),
        "volume": np.array(float(mesh.volume)),
        "density": np.array(float(density)),
        "vertices": np.asarray(mesh.vertices, dtype=float),
        "faces": np.asarray(mesh.faces, dtype=np.int64),
    }
    return arrays, {"length_scale": scale, "facets": len(mesh.faces)}

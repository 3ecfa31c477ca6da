"""A surface STL read with trimesh and checked: closed, consistently wound, one body, outward."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from models.runtime.errors import InputError


def read_surface(path: str | Path):
    """The STL as a trimesh.Trimesh (vertices merged), refused unless it bounds one solid."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "an existing, readable STL file")
    try:
        mesh = trimesh.load(path, file_type="stl", force="mesh", process=True)
    except Exception as exc:  # trimesh raises assorted types on a corrupt file
        raise InputError(path, None, "a readable STL file", str(exc).splitlines()[0]) from None
    if len(mesh.faces) == 0:
        raise InputError(path, "facets", "a closed surface of triangles", "no facets")
    if not mesh.is_watertight:
        n_open = int(
            np.count_nonzero(
                np.bincount(mesh.edges_unique_inverse, minlength=len(mesh.edges_unique)) != 2
            )
        )
        raise InputError(
            path,
            "surface",
            "a watertight surface (every edge on two facets)",
            f"{n_open} open or non-manifold edges",
        )
    if not mesh.is_winding_consistent:
        raise InputError(path, "surface", "consistently wound facets", "mixed winding")
    n_bodies = int(mesh.body_count)
    if n_bodies != 1:
        raise InputError(path, "surface", "one connected body", f"{n_bodies} separate bodies")
    if mesh.volume < 0:  # wound inside out: flipping is lossless
        mesh.invert()
    if mesh.volume <= 0:
        raise InputError(path, "surface", "a surface enclosing a volume", "zero volume")
    return mesh

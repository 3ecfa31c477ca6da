"""Geometric interface selectors from a part's parameter file (for meshes without named sets).

``[<part>.selectors.<name>]`` with ``shape = "cylinder"``: ``centre``, ``axis`` (unit "1"),
``radius``, optional ``length`` (default: unbounded) and ``tolerance`` (default 2 % of the
radius): the surface nodes within the tolerance of the cylinder's wall (a bore); or
``shape = "sphere"``: ``centre``, ``radius``: the surface nodes inside the ball (a spider's
reach). Lengths in m or mm, converted by the unit-checked loader.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np

from models.config.params import Params
from models.config.schemas import PARTS
from models.runtime.errors import InputError

SHAPES = ("cylinder", "sphere")


def part_table(parts_file: Path, name: str) -> Params:
    """The table ``[name]`` of the parts file (density, interface selectors and order); a name
    the file has no table for is bad input naming the file and the names it has."""
    parts = Params.load(parts_file, PARTS)
    if not parts.has(name):
        raise InputError(parts_file, name, f"a part table, one of {parts.keys()}")
    return parts.section(name)


def select(sel: Params, points: np.ndarray, surface_nodes: np.ndarray) -> np.ndarray:
    """Sorted node indices (among ``surface_nodes``) that the selector takes."""
    shape = sel.text("shape", SHAPES)
    centre = sel.quantity("centre", "m")
    if np.shape(centre) != (3,):
        raise InputError(sel.file, f"{sel.prefix}.centre", "three coordinates", centre)
    radius = sel.quantity("radius", "m", positive=True)
    rel = points[surface_nodes] - centre
    if shape == "sphere":
        keep = np.linalg.norm(rel, axis=1) <= radius
    else:
        axis = np.asarray(sel.quantity("axis", "1"), dtype=float)
        if np.shape(axis) != (3,) or np.linalg.norm(axis) == 0:
            raise InputError(sel.file, f"{sel.prefix}.axis", "a non-zero 3-vector", axis)
        axis = axis / np.linalg.norm(axis)
        tol = (
            sel.quantity("tolerance", "m", positive=True) if sel.has("tolerance") else 0.02 * radius
        )
        along = rel @ axis
        radial = np.linalg.norm(rel - np.outer(along, axis), axis=1)
        keep = np.abs(radial - radius) <= tol
        if sel.has("length"):
            keep &= np.abs(along) <= sel.quantity("length", "m", positive=True) / 2
    return np.sort(surface_nodes[keep])


def selectors(part: Params | None) -> Iterator[tuple[str, Params]]:
    if part is not None and part.has("selectors"):
        yield from part.section("selectors").sections()

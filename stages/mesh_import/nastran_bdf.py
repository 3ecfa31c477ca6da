"""Nastran bulk data (.bdf, .nas): CTETRA (4 or 10 grids); interfaces are RBE2 spiders.

meshio reads the GRID and CTETRA cards and skips the rigid elements, so the RBE2 cards are read
here: ``RBE2 EID GN CM GM1 GM2 ...`` (fields of 8 characters, or free field separated by commas,
with continuation lines), and each spider's dependent grids GMi become the node set
``rbe2_<EID>``. The independent grid GN carries no element and is dropped with the other unused
nodes; the interface's RBE2 is rebuilt by the reduce stage on the dependent nodes.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from models.errors import InputError
import stages.mesh_import._meshio as _meshio
from stages.mesh_import.raw import VolumeMesh, from_meshio


def read(path: Path) -> VolumeMesh:
    mesh = _meshio.read(path, "nastran", "Nastran bulk data")
    index = {int(g): i for i, g in enumerate(mesh.points_id)}
    sets = {}
    for eid, grids in rbe2_spiders(path).items():
        missing = [g for g in grids if g not in index]
        if missing:
            raise InputError(path, f"RBE2 {eid}", "dependent grids that are GRID points",
                             f"unknown grid {missing[0]}")
        sets[f"rbe2_{eid}"] = np.array([index[g] for g in grids], dtype=np.int64)
    return from_meshio(mesh, path, extra_sets=sets)


def _fields(line: str) -> list[str]:
    if "," in line:
        return [f.strip() for f in line.split(",")]
    line = line.rstrip("\n")
    return [line[i:i + 8].strip() for i in range(0, min(len(line), 72), 8)]


def _cards(path: Path) -> list[list[str]]:
    """The bulk data's cards as lists of fields, continuation lines joined."""
    cards: list[list[str]] = []
    in_bulk = False
    for line in path.read_text(errors="replace").splitlines():
        if not in_bulk:
            in_bulk = line.strip().upper().startswith("BEGIN BULK")
            continue
        if not line.strip() or line.lstrip().startswith("$"):
            continue
        fields = _fields(line)
        continuation = line[:1] in ("+", "*", ",") or (line[:1] == " " and fields[0] == "")
        if continuation and cards:
            cards[-1].extend(fields[1:])
        else:
            cards.append(fields)
    return cards


def rbe2_spiders(path: Path) -> dict[int, list[int]]:
    """RBE2 element id -> its dependent grid ids (in the card's order)."""
    spiders: dict[int, list[int]] = {}
    for card in _cards(path):
        if card[0].upper().rstrip("*") != "RBE2":
            continue
        try:
            eid = int(card[1])
            grids: list[int] = []
            fields = [f for f in card[4:] if f and not f.startswith("+")]
            k = 0
            while k < len(fields):
                f = fields[k]
                if "." in f:          # ALPHA (thermal expansion) ends the list of grids
                    break
                if f.upper() == "THRU":
                    grids.extend(range(grids[-1] + 1, int(fields[k + 1]) + 1))
                    k += 2
                    continue
                grids.append(int(f))
                k += 1
        except (ValueError, IndexError):
            raise InputError(path, "RBE2", "RBE2 EID GN CM GM1 GM2 ... (integer grid ids)",
                             " ".join(card)) from None
        spiders[eid] = grids
    return spiders

"""Length units of a mesh file: metres inside; a file in millimetres is scaled on import.

A suspension part spans well under 20 m, and the same part in millimetres spans more than 20
units, so a bounding box over 20 units without ``--units`` is taken as a sign of millimetres
and refused rather than guessed (docs/design.md: "a mesh in mm is converted on import, and says so").
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from models.runtime.errors import InputError

SCALE = {"m": 1.0, "mm": 1e-3}
MAX_SPAN_M = 20.0


def length_scale(points: np.ndarray, units: str | None, path: Path) -> float:
    """Factor from the file's units to metres (refuses an unstated mm-sized mesh)."""
    if units is not None:
        if units not in SCALE:
            raise InputError(path, "--units", "m or mm", units)
        return SCALE[units]
    span = float(np.max(np.ptp(points, axis=0))) if len(points) else 0.0
    if span > MAX_SPAN_M:
        raise InputError(
            path,
            "--units",
            f"--units mm or --units m (the bounding box spans "
            f"{span:.6g} units, more than {MAX_SPAN_M:g} m: looks like millimetres)",
        )
    return 1.0

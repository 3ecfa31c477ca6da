"""Exudyn sensors the solvers read back after the run: stored in memory at every step, no file."""

from __future__ import annotations

import exudyn as exu


def stored_sensor(mbs: exu.MainSystem, sensor_type, output, **where) -> int:
    """Add ``sensor_type(**where)`` (e.g. ``SensorNode``, ``nodeNumber=...``) with output
    variable ``output``, kept internally (``storeInternal``, no output file); returns its number."""
    return mbs.AddSensor(
        sensor_type(**where, storeInternal=True, writeToFile=False, outputVariableType=output)
    )

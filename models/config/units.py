"""Units of the parameter files: every value carries its unit, converted to SI on load.

Each entry maps a unit string to (factor to SI, the SI unit it converts to). The SI unit is the
dimension check: a field that asks for "N/m" accepts "kN/m" and "N/mm" and refuses "kg". A
stress or pressure converts to "Pa" whichever way it is written (MPa, N/mm^2, N/m^2 are the
same dimension; handbooks give strengths in N/mm^2).
"""

from __future__ import annotations

import math

UNITS: dict[str, tuple[float, str]] = {
    "1": (1.0, "1"),
    "-": (1.0, "1"),
    "%": (0.01, "1"),
    "m": (1.0, "m"),
    "mm": (1e-3, "m"),
    "km": (1e3, "m"),
    "s": (1.0, "s"),
    "ms": (1e-3, "s"),
    "Hz": (1.0, "1/s"),
    "1/s": (1.0, "1/s"),
    "kg": (1.0, "kg"),
    "g": (1e-3, "kg"),
    "kg m^2": (1.0, "kg m^2"),
    "kg mm^2": (1e-6, "kg m^2"),
    "kg/m^3": (1.0, "kg/m^3"),
    "g/cm^3": (1e3, "kg/m^3"),
    "t/m^3": (1e3, "kg/m^3"),
    "N": (1.0, "N"),
    "kN": (1e3, "N"),
    "N/m": (1.0, "N/m"),
    "kN/m": (1e3, "N/m"),
    "N/mm": (1e3, "N/m"),
    "kN/mm": (1e6, "N/m"),
    "N s/m": (1.0, "N s/m"),
    "kN s/m": (1e3, "N s/m"),
    "N s/mm": (1e3, "N s/m"),
    "N/m^2": (1.0, "Pa"),
    "N/mm^2": (1e6, "Pa"),
    "kN/mm^2": (1e9, "Pa"),
    "MN/m^2": (1e6, "Pa"),
    "N/m^3": (1.0, "N/m^3"),
    "N/mm^3": (1e9, "N/m^3"),
    "kN/m^3": (1e3, "N/m^3"),
    "N m": (1.0, "N m"),
    "rad": (1.0, "rad"),
    "deg": (math.pi / 180.0, "rad"),
    "N m/rad": (1.0, "N m/rad"),
    "N m/deg": (180.0 / math.pi, "N m/rad"),
    "N m s/rad": (1.0, "N m s/rad"),
    "N m s/deg": (180.0 / math.pi, "N m s/rad"),
    "Pa": (1.0, "Pa"),
    "kPa": (1e3, "Pa"),
    "MPa": (1e6, "Pa"),
    "GPa": (1e9, "Pa"),
    "m/s": (1.0, "m/s"),
    "km/h": (1.0 / 3.6, "m/s"),
    "mm/s": (1e-3, "m/s"),
    "m/s^2": (1.0, "m/s^2"),
    "1/m": (1.0, "1/m"),
    "cycles/m": (1.0, "1/m"),
    "rad/m": (1.0, "rad/m"),
    "m^3": (1.0, "m^3"),
    "cm^3": (1e-6, "m^3"),
    "cycles": (1.0, "cycles"),
}


def to_si(value: float, unit: str) -> tuple[float, str]:
    """Convert ``value`` in ``unit`` to SI; returns (value_si, si_unit). KeyError if unknown."""
    factor, si = UNITS[unit]
    return value * factor, si

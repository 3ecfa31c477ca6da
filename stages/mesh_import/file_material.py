"""A mesh file's own material (Nastran MAT1) in SI units, with a plausibility check.

A deck is written in one consistent unit system. In metres that is SI (N, kg, s: E in Pa, rho in
kg/m^3); in millimetres the structural convention is mm, N, tonne, s (E in MPa = N/mm^2, rho in
t/mm^3), so E x 1e6 and rho x 1e12 give SI. A value outside the range of engineering solids after
the conversion means the deck uses another unit system: refused rather than guessed.
"""

from __future__ import annotations

from pathlib import Path

from models.runtime.errors import InputError

# SI factors per length unit of the file: (stress, density)
FACTORS = {1.0: (1.0, 1.0), 1e-3: (1e6, 1e12)}
# engineering solids: elastomers to carbides (E), foams to tungsten (rho)
E_RANGE_PA = (1e5, 1e12)
RHO_RANGE = (10.0, 25000.0)


def material_si(material: dict[str, float], length_scale: float, path: Path) -> dict[str, float]:
    """E (Pa), nu, rho (kg/m^3) of a file's material given in the file's unit system."""
    stress, density = FACTORS[length_scale]
    out = {"E": material["E"] * stress, "nu": material["nu"], "rho": material["rho"] * density}
    system = "SI (N, kg, m)" if length_scale == 1.0 else "mm, N, tonne, s"
    if not E_RANGE_PA[0] <= out["E"] <= E_RANGE_PA[1]:
        raise InputError(
            path, "MAT1 E", f"Young's modulus of a solid in {system} units", material["E"]
        )
    if not RHO_RANGE[0] <= out["rho"] <= RHO_RANGE[1]:
        raise InputError(path, "MAT1 RHO", f"density of a solid in {system} units", material["rho"])
    if not 0.0 <= out["nu"] < 0.5:
        raise InputError(path, "MAT1 NU", "Poisson's ratio in [0, 0.5)", material["nu"])
    return out

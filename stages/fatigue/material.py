"""Fatigue data of a material, from a table of ``models/materials.toml`` (``[<name>.fatigue]``).

Fields (all quantities with unit and source):
``ultimate_strength`` R_m and ``yield_strength`` R_e (Pa); ``fatigue_strength`` S_D, the stress
AMPLITUDE at the knee for fully reversed loading (R = -1) of a polished specimen (Pa);
``knee_cycles`` N_D; ``basquin_slope`` k; ``mean_stress_sensitivity`` M (FKM); ``surface_factor``
and ``size_factor`` (<= 1, they scale the fatigue strength of the component).
"""
from __future__ import annotations

from dataclasses import dataclass

from models.errors import InputError
from models.params import Params
from stages.fatigue.sn_curve import SNCurve, second_slope


@dataclass(frozen=True)
class FatigueMaterial:
    name: str
    ultimate: float                 # R_m, Pa
    yield_strength: float           # R_e (R_p0.2), Pa
    fatigue_strength: float         # S_D, Pa, amplitude at R = -1, polished specimen
    knee_cycles: float              # N_D
    basquin_slope: float            # k
    mean_stress_sensitivity: float  # M, FKM
    surface_factor: float           # K_R (strength factor, <= 1)
    size_factor: float              # K_d (strength factor, <= 1)

    @property
    def component_fatigue_strength(self) -> float:
        """S_D of the component: the specimen's times the surface and size factors (Pa)."""
        return self.fatigue_strength * self.surface_factor * self.size_factor

    def sn_curve(self, miner: str) -> SNCurve:
        return SNCurve(k=self.basquin_slope, k2=second_slope(self.basquin_slope, miner),
                       knee_cycles=self.knee_cycles,
                       knee_amplitude=self.component_fatigue_strength)


def load_material(materials: Params, name: str) -> FatigueMaterial:
    """The fatigue data of material ``name``; an unknown name or a missing field is an InputError."""
    from models.schemas import MATERIALS
    materials.check(MATERIALS)
    names = [n for n, _ in materials.sections()]
    if name not in names:
        raise InputError(materials.file, "material", f"one of {', '.join(names)}", name)
    if not materials.has(f"{name}.fatigue"):
        with_data = [n for n in names if materials.has(f"{n}.fatigue")]
        raise InputError(materials.file, f"{name}.fatigue",
                         f"fatigue data (materials with it: {', '.join(with_data) or 'none'})")
    p = materials.section(f"{name}.fatigue")
    mat = FatigueMaterial(
        name=name,
        ultimate=p.quantity("ultimate_strength", "Pa", positive=True),
        yield_strength=p.quantity("yield_strength", "Pa", positive=True),
        fatigue_strength=p.quantity("fatigue_strength", "Pa", positive=True),
        knee_cycles=p.quantity("knee_cycles", "cycles", positive=True),
        basquin_slope=p.number("basquin_slope", positive=True),
        mean_stress_sensitivity=p.number("mean_stress_sensitivity", nonnegative=True),
        surface_factor=p.number("surface_factor", positive=True),
        size_factor=p.number("size_factor", positive=True),
    )
    for field in ("surface_factor", "size_factor"):
        if getattr(mat, field) > 1.0:
            raise InputError(p.file, f"{p.prefix}.{field}", "a factor <= 1", getattr(mat, field))
    if mat.yield_strength > mat.ultimate:
        raise InputError(p.file, f"{p.prefix}.yield_strength", "a yield strength <= the ultimate",
                         mat.yield_strength)
    return mat

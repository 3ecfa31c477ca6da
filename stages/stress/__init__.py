"""Stress: recovery at the surface nodes from stress modes and modal coordinates
(``recovery``), equivalent stresses (``equivalent``), critical planes (``planes``) and
streamed turning points (``turning_points``).

May import: models; not pipeline or another stage.
"""

from stages.stress.equivalent import (
    EQUIVALENTS,
    SIGNS,
    equivalent_stress,
    normal_stress_coefficients,
)
from stages.stress.planes import plane_normals, vertex_normals
from stages.stress.recovery import StressTurningPoints, recover_turning_points, stress_history
from stages.stress.turning_points import TurningPointStream

__all__ = [
    "EQUIVALENTS",
    "SIGNS",
    "equivalent_stress",
    "normal_stress_coefficients",
    "plane_normals",
    "vertex_normals",
    "StressTurningPoints",
    "recover_turning_points",
    "stress_history",
    "TurningPointStream",
]

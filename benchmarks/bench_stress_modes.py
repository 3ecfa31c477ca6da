"""Stress modes: the vectorised recovery (models.fe.stress_modes) against Exudyn's
``FEMinterface.ComputePostProcessingModes`` (pure Python, Tet4 only) on the same Tet4 mesh and
the same Craig-Bampton basis. Prints both times, their ratio (aim >= 100x) and the largest
difference relative to the largest stress.
"""

from __future__ import annotations

import runpy
import time
from pathlib import Path

import numpy as np

from models.fe.assembly import Material
from models.fe.stress_modes import stress_modes
from models.runtime.progress import set_quiet
from models.vehicle.flexible_body import fem_from_arrays
from stages.reduce import reduce_body

# the tests' structured meshes (tests/fe_meshes.py, numpy only), read as a file: a script
FE_MESHES = Path(__file__).resolve().parents[1] / "tests" / "fe_meshes.py"
beam_mesh_artifact = runpy.run_path(str(FE_MESHES))["beam_mesh_artifact"]

STEEL = Material(E=210e9, nu=0.3, rho=7850.0)


def main() -> int:
    from exudyn.FEM import KirchhoffMaterial

    set_quiet(True)
    mesh = beam_mesh_artifact(1.0, 0.1, 0.1, 24, 6, 6, element_type="tet4")
    flex = reduce_body(mesh, STEEL, 10, solver="superlu")
    basis = flex["mode_basis"]
    nodes, elements = flex["nodes"], flex["elements"]

    t0 = time.perf_counter()
    for _ in range(5):
        ours = stress_modes(nodes, elements, "tet4", STEEL, basis)
    t_ours = (time.perf_counter() - t0) / 5

    fem = fem_from_arrays(flex)
    t0 = time.perf_counter()
    fem.ComputePostProcessingModes(
        material=KirchhoffMaterial(STEEL.E, STEEL.nu, STEEL.rho),
        outputVariableType="OutputVariableType.StressLocal",
    )
    t_exu = time.perf_counter() - t0
    ref = np.asarray(fem.postProcessingModes["matrix"])
    n, m = len(nodes), basis.shape[1]
    diff = np.abs(ours.transpose(0, 2, 1).reshape(n, 6 * m) - ref).max() / np.abs(ref).max()
    print(f"stress modes, Tet4 {len(elements)} elements, {n} nodes, {m} modes")
    print(f"  ours   {t_ours * 1e3:9.1f} ms")
    print(f"  exudyn {t_exu * 1e3:9.1f} ms (ComputePostProcessingModes)")
    print(f"  ratio  {t_exu / t_ours:9.0f}x  (aim >= 100x); max difference {diff:.1e} relative")
    return 0 if diff < 1e-10 else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""The flexible arm's Exudyn side: the FFRF inertia invariants of the isotropic fast path against
Exudyn's own ``ObjectFFRFreducedOrderInterface`` and the general path, the isotropy check, and
which compiled Exudyn module the project loads (with stdout left to the commands)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from fe_meshes import beam_mesh_artifact
from models.fe.assembly import Material
from models.vehicle.flexible_body import (
    _ffrf_invariants_general,
    _ffrf_invariants_isotropic,
    csr_from_arrays,
    fem_from_arrays,
    ffrf_interface_from_arrays,
    scalar_mass,
)
from stages.reduce import reduce_body

ROOT = Path(__file__).resolve().parents[1]
STEEL = Material(E=210e9, nu=0.3, rho=7850.0)
INVARIANTS = (
    "Mtt",
    "chiU",
    "inertiaLocal",
    "massMatrixReduced",
    "mPsiTildePsi",
    "mPsiTildePsiTilde",
    "mPhitTPsi",
    "mPhitTPsiTilde",
    "mXRefTildePsi",
    "mXRefTildePsiTilde",
)


@pytest.fixture(scope="module")
def flex():
    """A small Tet10 beam reduced with 4 fixed-interface modes (12 static + 4 = 16 modes), its
    nodes moved off the origin so that every invariant is non-zero."""
    mesh = beam_mesh_artifact(0.3, 0.04, 0.03, 6, 2, 2, element_type="tet10")
    mesh["nodes"] = mesh["nodes"] + np.array([0.11, -0.37, 0.2])
    return reduce_body(mesh, STEEL, 4, solver="superlu")


def _close(a, b, rel=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    return np.abs(a - b).max() <= rel * max(np.abs(b).max(), 1e-300)


def test_scalar_mass_recognises_the_isotropic_consistent_mass(flex):
    n = len(flex["nodes"])
    M = csr_from_arrays(flex, "mass_matrix", 3 * n)
    Ms = scalar_mass(M)
    assert Ms is not None and Ms.shape == (n, n)
    assert (sp.kron(Ms, sp.identity(3), format="csr") != M).nnz == 0
    # an anisotropic block (a coupling x-y entry, or an x-only change) is refused
    A = M.tolil()
    A[0, 1] = A[1, 0] = 1e-3
    assert scalar_mass(A.tocsr()) is None
    B = M.tolil()
    B[0, 0] = 2.0 * B[0, 0]
    assert scalar_mass(B.tocsr()) is None


def test_isotropic_invariants_equal_exudyns_interface_and_the_definitions(flex):
    """Each invariant of the fast path equals Exudyn's ObjectFFRFreducedOrderInterface (its own
    loops over the mesh) and the general path (products with the skew columns) to 1e-12 of the
    largest entry."""
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    n = len(flex["nodes"])
    M = csr_from_arrays(flex, "mass_matrix", 3 * n)
    psi = np.ascontiguousarray(flex["mode_basis"], float)
    x_ref = np.asarray(flex["nodes"], float).ravel()
    fast = _ffrf_invariants_isotropic(scalar_mass(M), psi, x_ref)
    general = _ffrf_invariants_general(M, psi, x_ref)
    exudyn = ObjectFFRFreducedOrderInterface(fem_from_arrays(flex)).GetDictionary()
    for key in INVARIANTS:
        assert _close(fast[key], general[key]), key
        assert _close(fast[key], exudyn[key], 1e-11), key
    ours = ffrf_interface_from_arrays(flex, stress_modes=False).GetDictionary()
    assert _close(ours["mPsiTildePsiTilde"], exudyn["mPsiTildePsiTilde"], 1e-11)
    assert "matrix" not in ours["postProcessingModes"]  # nothing read for a stress sensor


def _compiled_module(env: dict[str, str]) -> tuple[str, str]:
    code = "import models, exudyn\nprint(exudyn._compiledModuleName)\n"
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, **env},
    )
    return out.stdout, out.stderr


def _has_avx2() -> bool:
    try:
        flags = next(ln for ln in Path("/proc/cpuinfo").read_text().splitlines() if "flags" in ln)
    except (OSError, StopIteration):
        return False
    return "avx2" in flags.split()


def test_the_fast_build_is_loaded_and_prints_nothing():
    stdout, stderr = _compiled_module({"DURABILITY_EXUDYN": ""})
    expected = "exudynCPPfast" if _has_avx2() else "exudynCPP"
    assert stdout == expected + "\n"  # Exudyn's announcement is dropped
    assert stderr == ""  # (a bad input's error stays the one line on stderr)


def test_the_checked_build_on_request():
    stdout, _ = _compiled_module({"DURABILITY_EXUDYN": "checked"})
    assert stdout == "exudynCPP\n"

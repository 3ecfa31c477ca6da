"""Which of Exudyn's two compiled modules the project runs: ``exudynCPPfast``.

Exudyn 1.13 ships two builds of the same C++ code (``exudyn/__init__.py``): ``exudynCPP`` with
range checks on every vector and matrix access, for any 64-bit CPU, and ``exudynCPPfast``
without the range checks and with AVX2, chosen by ``sys.exudynFast = True`` before the first
``import exudyn`` (Exudyn's own release tests cover it). On the MPV FVM with the flexible arm
over the 12 mm kerb it takes 30 % less CPU time (1.52 s against 2.14-2.21 s for the 2 s,
measured twice each in one session with exudyn 1.13.6) and every channel agrees with the
checked build to 1.5e-6 of its range (the Newton tolerance): the same arithmetic, the checks
gone. Most of the solve is Exudyn's flexible body reading its mode basis element by element
(``CObjectFFRFreducedOrder::GetMeshNodeCoordinates``), each read range-checked in the
default build.

A CPU without AVX2 gets the checked build (Exudyn decides, prints why). ``DURABILITY_EXUDYN=
checked`` selects the checked build on any machine (to chase a suspected indexing fault in a
model: it then raises where the fast build would read out of range). Exudyn announces its
choice on stdout at import; the announcement is dropped here, so that stdout carries only a
command's own output and stderr its one-line errors (the build a result came from is in each
simulated artifact's provenance, :func:`models.vehicle.solve.solver_provenance`).

Installed when :mod:`models` is imported, without importing Exudyn (0.1 s, which the steps that
do not simulate must not pay): a finder on ``sys.meta_path`` waits for the first import of
``exudyn`` (:mod:`models.runtime.import_hook`), as :mod:`models.runtime.numba_cache` does for its compiler.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys

from models.runtime.import_hook import on_first_import

ENVIRONMENT = "DURABILITY_EXUDYN"  # "checked": Exudyn's range-checked build


def wants_fast() -> bool:
    """True unless ``DURABILITY_EXUDYN=checked`` or the caller already chose
    (``sys.exudynFast``)."""
    if hasattr(sys, "exudynFast"):
        return bool(sys.exudynFast)
    return os.environ.get(ENVIRONMENT, "").strip().lower() != "checked"


def _quiet_fast_import(run_module):
    """Exudyn's package module run with the build chosen and its announcement dropped."""

    def exec_module(module):
        if not hasattr(sys, "exudynFast"):
            sys.exudynFast = wants_fast()
        with contextlib.redirect_stdout(io.StringIO()):
            run_module(module)

    return exec_module


def choose_when_imported() -> None:
    """Choose the build at Exudyn's first import (unless Exudyn is already imported: then its
    choice stands)."""
    on_first_import("exudyn", _quiet_fast_import)


def compiled_module() -> str:
    """Name of the compiled module Exudyn loaded (``exudynCPPfast`` or ``exudynCPP``), for
    provenance."""
    import exudyn

    return getattr(exudyn, "_compiledModuleName", "unknown")


choose_when_imported()

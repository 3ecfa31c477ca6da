"""Numba's on-disk cache keyed by all of the project's compiled sources, not by one file.

Numba keys a cached function by the SHA-256 of its own source file only (numba 0.68
``_SourceFileBackedLocatorMixin.get_source_stamp``). A kernel that calls or inlines a compiled
function of another module carries that function's machine code in its own cache entry: the
stress stage's turning-point loop calls :mod:`models.signal.turning_points` and the equivalent
stresses, the rainflow counter calls the same turning-point kernel. After an edit of the
callee's module alone, numba would load the caller's stale code. This locator keys every
function of the project's packages (``models``, ``stages``) by the hash of all their Python
sources that use numba instead: an edit of any compiled module recompiles once. The cache stays where numba puts it
(``__pycache__`` beside the source, ignored by git), the key holds no path, so a copy of the
tree in another folder reuses a cache only when every source is the same.

Installed when :mod:`models` or :mod:`stages` is imported (before any kernel is decorated), and
without importing numba itself: importing numba takes about 0.5 s (measured, ``python -X
importtime``), which every CLI step would pay before doing anything, also the many that compile
nothing (mesh, reduce, report, ``--help``). If numba is not loaded yet, a finder on
``sys.meta_path`` waits for its first import and installs the locator right after numba's own
module has run, i.e. still before the first ``@njit(cache=True)`` of the project is decorated.
"""

from __future__ import annotations

import hashlib
import sys
from functools import lru_cache
from pathlib import Path

from models.runtime.import_hook import on_first_import
from models.runtime.paths import PROJECT_ROOT

ROOT = PROJECT_ROOT
PACKAGES = ("models", "stages")


@lru_cache(maxsize=None)
def _file_digest(path: str, mtime_ns: int, size: int) -> bytes:
    # keyed by mtime and size too, so an edit while the process runs is seen
    return hashlib.sha256(Path(path).read_bytes()).digest()


@lru_cache(maxsize=None)
def _uses_numba(path: str, mtime_ns: int, size: int) -> bool:
    return b"numba" in Path(path).read_bytes()


@lru_cache(maxsize=None)
def sources_digest() -> bytes:
    """SHA-256 over the relative paths and contents of every ``.py`` file of the packages that
    mentions numba (only those hold compiled code a kernel can call); once per process."""
    h = hashlib.sha256()
    for pkg in PACKAGES:
        for p in sorted((ROOT / pkg).rglob("*.py")):
            st = p.stat()
            key = (str(p), st.st_mtime_ns, st.st_size)
            if _uses_numba(*key):
                h.update(p.relative_to(ROOT).as_posix().encode())
                h.update(_file_digest(*key))
    return h.digest()


def install() -> None:
    """Put the project's locator first in numba's list (idempotent; numba's own behaviour if
    its private list ever moves)."""
    try:
        from numba.core.caching import CacheImpl, InTreeCacheLocator

        locators = CacheImpl._locator_classes
    except (ImportError, AttributeError):
        return

    if any(getattr(c, "_durability", False) for c in locators):
        return

    class ProjectSourcesLocator(InTreeCacheLocator):
        _durability = True

        @classmethod
        def from_function(cls, py_func, py_file):
            path = Path(py_file).resolve()
            if not any((ROOT / pkg) in path.parents for pkg in PACKAGES):
                return None
            return super().from_function(py_func, py_file)

        def get_source_stamp(self):
            return sources_digest()

    locators.insert(0, ProjectSourcesLocator)


def _install_after(run_module):
    """numba's top-level module run, then :func:`install`."""

    def exec_module(module):
        run_module(module)
        install()

    return exec_module


def install_when_imported() -> None:
    """:func:`install` now if numba is loaded, else at its first import (idempotent)."""
    if "numba" in sys.modules:
        install()
    else:
        on_first_import("numba", _install_after)


install_when_imported()

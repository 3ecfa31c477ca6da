"""Run code around a library's first import without importing it: a one-shot finder on
``sys.meta_path`` that lets the other finders find the module, then wraps its loader's
``exec_module``. The steps that never use the library pay nothing (Exudyn 0.1 s, numba 0.2 s
to import); :mod:`models.runtime.exudyn_module` and :mod:`models.runtime.numba_cache` use it.
"""

from __future__ import annotations

import sys
from importlib.machinery import PathFinder
from typing import Callable

ExecModule = Callable[[object], None]


class _OnFirstImport:
    """The finder: on the first lookup of ``name`` it removes itself and returns the spec the
    path finders give, its loader's ``exec_module`` replaced by ``wrap(exec_module)``."""

    def __init__(self, name: str, wrap: Callable[[ExecModule], ExecModule]) -> None:
        self.name, self.wrap = name, wrap

    def find_spec(self, name, path=None, target=None):
        if name != self.name:
            return None
        if self in sys.meta_path:
            sys.meta_path.remove(self)
        spec = PathFinder.find_spec(name, path)
        loader = getattr(spec, "loader", None)
        if loader is None or not hasattr(loader, "exec_module"):
            return spec
        loader.exec_module = self.wrap(loader.exec_module)  # this spec's own loader instance
        return spec


def on_first_import(name: str, wrap: Callable[[ExecModule], ExecModule]) -> bool:
    """Wrap the first import of top-level module ``name``: ``wrap`` takes the loader's
    ``exec_module(module)`` and returns the one to run instead. False (nothing installed) if
    ``name`` is already imported or a hook for it is waiting; True if installed."""
    if name in sys.modules or any(
        isinstance(f, _OnFirstImport) and f.name == name for f in sys.meta_path
    ):
        return False
    sys.meta_path.insert(0, _OnFirstImport(name, wrap))
    return True

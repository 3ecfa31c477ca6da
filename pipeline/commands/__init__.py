"""One module per CLI sub-command; each defines HELP, ORDER (its place in ``--help``, the stage
order), ``add_arguments(parser)`` and ``run(args) -> int``. The CLI discovers them all."""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType


def command_modules() -> list[tuple[str, ModuleType]]:
    mods = [
        (m.name, importlib.import_module(f"{__name__}.{m.name}"))
        for m in pkgutil.iter_modules(__path__)
        if not m.name.startswith("_")
    ]
    return sorted(mods, key=lambda nm: nm[1].ORDER)

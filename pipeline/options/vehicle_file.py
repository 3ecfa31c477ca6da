"""The vehicle file a command line names: a vehicle's name (``models/<name>.toml``) or a path.

Shared by ``durability simulate`` and ``durability place`` (commands never import each other).
"""

from __future__ import annotations

from pathlib import Path

from models.config.params import PACKAGE_DATA, Params
from models.runtime.errors import InputError


def vehicle_file(name: str) -> Path:
    """``models/<name>.toml`` for a vehicle name, or the path of a vehicle file itself.

    A name that is no vehicle file of the package (a TOML file with ``kind``) is bad input
    (:class:`InputError` naming ``--vehicle`` and the known names)."""
    path = Path(name)
    if path.suffix == ".toml":
        return path
    path = PACKAGE_DATA / f"{name}.toml"
    if not path.exists() or not Params.load(path).has("kind"):
        known = sorted(f.stem for f in PACKAGE_DATA.glob("*.toml") if Params.load(f).has("kind"))
        raise InputError(None, "--vehicle", f"one of {', '.join(known)} or a .toml file", name)
    return path

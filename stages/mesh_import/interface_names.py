"""Interface names from a names file: a file's own set names (``rbe2_44209``) -> the user's.

The file is TOML with one table, ``[interfaces]``, of ``<name in the mesh file> = "<new name>"``
(``rbe2_44209 = "rear_bushing"``). Every key must be a set of the mesh, every new name unique;
sets the file does not name keep their names.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

from models.runtime.errors import InputError
from stages.mesh_import.raw import VolumeMesh


def load_names(path: Path) -> dict[str, str]:
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise InputError(
            path, None, "a readable TOML names file", str(exc).splitlines()[0]
        ) from None
    extra = sorted(set(data) - {"interfaces"})
    if extra or not isinstance(data.get("interfaces"), dict):
        raise InputError(
            path, extra[0] if extra else "interfaces", 'one table [interfaces] of  <set> = "<name>"'
        )
    names = data["interfaces"]
    for k, v in names.items():
        if not isinstance(v, str) or not v:
            raise InputError(path, f"interfaces.{k}", "a name (a string)", v)
    return names


def rename(raw: VolumeMesh, names: dict[str, str], path: Path) -> VolumeMesh:
    """The mesh with its sets (and their points) renamed, in the file's order."""
    for old in names:
        if old not in raw.node_sets:
            raise InputError(
                path,
                f"interfaces.{old}",
                "a set of the mesh file (" + ", ".join(raw.node_sets) + ")",
                old,
            )
    new = [names.get(k, k) for k in raw.node_sets]
    if len(set(new)) != len(new):
        raise InputError(path, "interfaces", "unique interface names", new)
    raw.node_sets = {names.get(k, k): v for k, v in raw.node_sets.items()}
    raw.interface_points = {names.get(k, k): v for k, v in raw.interface_points.items()}
    return raw

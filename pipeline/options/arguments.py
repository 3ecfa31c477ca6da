"""Command-line options that more than one command takes, defined once: required file paths
(``--flex``, ``--sim``, ``--out``, ...) and the materials file. The fatigue routes' options
are in :mod:`pipeline.options.fatigue`."""

from __future__ import annotations

import argparse
from pathlib import Path

from models.config.params import PACKAGE_DATA


def add_required_paths(p: argparse.ArgumentParser, **helps: str) -> None:
    """One required file option per keyword, in their order: ``flex="flex artifact"`` adds
    ``--flex`` (its value a :class:`~pathlib.Path`) with that help; ``events_dir`` adds
    ``--events-dir``."""
    for name, text in helps.items():
        p.add_argument(f"--{name.replace('_', '-')}", type=Path, required=True, help=text)


def add_materials_argument(p: argparse.ArgumentParser) -> None:
    """--materials: the materials file (default the shipped models/materials.toml)."""
    p.add_argument(
        "--materials",
        type=Path,
        default=PACKAGE_DATA / "materials.toml",
        help="materials file (default models/materials.toml)",
    )

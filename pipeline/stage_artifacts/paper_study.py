"""What the commands of the paper's two studies (``durability study1``, ``study2``) share: the
options naming their folders, and the writing of their figures and table."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from pipeline.artifacts import (
    atomic_path,
    portable_path,
    portable_provenance,
    provenance,
    write_bytes,
    write_json,
)
from pipeline.checks import build_folder

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def add_runs_folder(p: argparse.ArgumentParser, flag: str, default: str, runs: str) -> None:
    """Option ``flag`` (``--sim-dir``): the folder of ``runs`` (words: "the saloon runs"),
    ``default`` (``build/sim``) if not given."""
    p.add_argument(
        flag, type=Path, default=Path(default), help=f"folder of {runs} (default {default})"
    )


def add_out_dir(p: argparse.ArgumentParser, study: str) -> None:
    """``--out-dir``: the folder of the study's figures and table, default ``build/<study>``."""
    p.add_argument(
        "--out-dir",
        type=build_folder,
        default=Path("build") / study,
        help=f"folder for the figures and the table (default build/{study})",
    )


def write_study(
    out_dir: Path,
    study: str,
    figures: Mapping[str, Figure],
    markdown: str,
    folders: Mapping[str, Path],
    inputs: Mapping[str, Path],
    measures: Mapping[str, Any],
) -> None:
    """Write ``<stem>.png`` of each figure (no software stamp: the same bytes every run),
    ``table.md`` and ``table.json`` (the measures with the provenance of stage ``study``,
    its options the run ``folders`` by option name, its inputs the run artifacts by role); the
    table's paths name folders as in any build folder (:func:`portable_path`)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for stem, fig in figures.items():
        with atomic_path(out_dir / f"{stem}.png") as tmp:
            fig.savefig(tmp, format="png", metadata={"Software": None})
        fig.clf()
    write_bytes(out_dir / "table.md", markdown.encode())
    table = out_dir / "table.json"
    options = {k: portable_path(v, table) for k, v in folders.items()}
    result = provenance(study, options, inputs)
    result.update(measures=measures)
    write_json(table, portable_provenance(result, table))

"""A step's start-up imports its own command only: ``durability --help`` imports no heavy
library, a stage's call none of another stage's, and the numba cache locator is in place
before the first compiled kernel without numba being imported by everyone.

Each check runs a fresh interpreter (``sys.modules`` of this pytest process holds everything).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# What a step that does not need them must not load (each costs 0.1-0.6 s of start-up).
HEAVY = (
    "dask",
    "distributed",
    "matplotlib",
    "pyNastran",
    "gmsh",
    "exudyn",
    "numba",
    "scipy",
    "meshio",
    "trimesh",
    "tqdm",
    "pyopencrg",
    "rpc3",
)


def loaded_after(argv: list[str]) -> set[str]:
    """The HEAVY top-level packages in sys.modules after ``durability <argv>`` in a fresh
    interpreter (its output discarded; ``--help`` exits through SystemExit(0))."""
    code = (
        "import contextlib, io, json, sys\n"
        "from pipeline.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({argv!r})\n"
        "    except SystemExit as e:\n"
        "        assert e.code == 0, e.code\n"
        f"print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r}))))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


def test_help_imports_no_heavy_library():
    assert loaded_after(["--help"]) == set()


@pytest.mark.parametrize(
    "command, allowed",
    [
        # reading a mesh artifact and assembling: scipy only (no plotting, no cluster, no MBS)
        ("reduce", {"scipy"}),
        # the stress stage's kernels are compiled (numba, which brings scipy)
        ("stress", {"numba", "scipy"}),
        ("rainflow", {"numba", "scipy"}),
        # the simulation: Exudyn, the tyre's compiled kernels and the random road's scipy
        ("simulate", {"exudyn", "numba", "scipy"}),
    ],
)
def test_a_stage_imports_only_its_own_code(command, allowed):
    got = loaded_after([command, "--help"])
    assert got <= allowed, f"durability {command} imports {sorted(got - allowed)} at start-up"


def test_listing_reads_each_commands_help_and_order_as_its_module_defines_them():
    from pipeline.commands import command_modules, command_summary

    modules = command_modules()
    assert len(modules) >= 15
    orders = [m.ORDER for _, m in modules]
    assert orders == sorted(orders)
    for name, module in modules:
        assert command_summary(name) == (module.HELP, module.ORDER)


def test_one_commands_parser_is_the_full_parsers_subparser():
    """build_parser([name]) gives that command exactly the options the full parser gives it."""
    import argparse

    from pipeline.cli import build_parser

    def options(parser: argparse.ArgumentParser, name: str) -> list[tuple]:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        return [
            (tuple(a.option_strings), a.dest, a.default, a.choices, a.nargs, a.required)
            for a in sub.choices[name]._actions
        ]

    full = build_parser()
    for name in ("mesh", "reduce", "simulate", "stress", "fatigue", "report", "run"):
        assert options(build_parser([name]), name) == options(full, name)


def test_numba_cache_locator_is_installed_at_numbas_first_import():
    code = (
        "import sys\n"
        "import models, stages\n"
        "assert 'numba' not in sys.modules\n"
        "import models.signal.turning_points as t\n"
        "print(type(t.turning_points._cache._impl._locator).__name__)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "ProjectSourcesLocator"

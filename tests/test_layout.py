"""The house rules of the tree that a newcomer relies on (issue 18): few top-level modules in
``models``, every package of it saying what it holds and may import, thin commands, a short
README, and the documents it points to."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODEL_PACKAGES = sorted(p.parent.name for p in (ROOT / "models").glob("*/__init__.py"))
PACKAGES = sorted(
    p.parent.relative_to(ROOT).as_posix()
    for top in ("models", "stages", "pipeline", "meshes")
    for p in [ROOT / top / "__init__.py", *(ROOT / top).glob("*/__init__.py")]
)


def test_models_holds_packages_not_flat_modules():
    top = sorted(p.name for p in (ROOT / "models").glob("*.py"))
    assert len(top) <= 6, top
    assert {"runtime", "config", "formats", "signal", "fe", "road", "vehicle"} <= set(
        MODEL_PACKAGES
    )


@pytest.mark.parametrize("package", PACKAGES)
def test_each_package_says_what_it_holds_and_may_import(package):
    init = ROOT / package / "__init__.py"
    doc = ast.get_docstring(ast.parse(init.read_text()))
    assert doc and "May import" in doc, f"{init}: docstring with a 'May import' line"


@pytest.mark.parametrize(
    "command", sorted(p.stem for p in (ROOT / "pipeline" / "commands").glob("[!_]*.py"))
)
def test_every_command_module_is_thin(command):
    lines = (ROOT / "pipeline" / "commands" / f"{command}.py").read_text().splitlines()
    assert len(lines) <= 150, f"pipeline/commands/{command}.py: {len(lines)} lines"


def test_readme_is_a_five_minute_guide_and_docs_hold_the_rest():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 300
    for doc in ("user-guide.md", "theory.md", "validation.md", "benchmarks.md", "design.md"):
        assert (ROOT / "docs" / doc).is_file(), doc

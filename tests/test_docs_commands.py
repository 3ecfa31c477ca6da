"""Every `durability ...` command shown in README.md and docs/*.md names a real sub-command with
options that parse with the CLI's own parser (pipeline.cli.build_parser). Parsing only: no
command is executed.

What counts as a shown command:
- in a fenced code block, a line starting with ``durability `` (or ``.venv/bin/durability ``),
  joined with its ``\\`` continuation lines, up to a ``#`` comment; it must be complete: every
  required option present;
- in inline code (backticks), text starting with ``durability ``; it may be a fragment
  (`durability static --jounce 3`), so required options may be missing, but the sub-command,
  every option and every value given must parse.
Placeholders the docs may use: ``...`` (more of the same) is dropped, ``<name>`` becomes
``name``, ``--help``/``-h`` are dropped (argparse would print and exit; `durability --help`
alone is the listing).
"""

from __future__ import annotations

import argparse
import re
import shlex
from pathlib import Path

import pytest

from pipeline.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
INLINE = re.compile(r"`([^`]+)`")
PREFIX = re.compile(r"^(?:\.venv/bin/)?durability\s")


def shown_commands(text: str) -> list[tuple[str, bool]]:
    """(command line, complete) for each `durability` command in a markdown text: complete for
    the lines of fenced code blocks, a fragment for inline code."""
    found: list[tuple[str, bool]] = []
    for block in FENCE.findall(text):
        lines = block.replace("\\\n", " ").splitlines()
        found += [(line.strip(), True) for line in lines if PREFIX.match(line.strip())]
    prose = FENCE.sub("", text)
    for span in INLINE.findall(prose):
        span = " ".join(span.split())
        if PREFIX.match(span):
            found.append((span, False))
    return found


def arguments(command: str) -> list[str]:
    """The argument list after `durability`, placeholders substituted (module docstring)."""
    words = shlex.split(command, comments=True)[1:]
    words = [re.sub(r"<([^<>]+)>", r"\1", w) for w in words]
    return [w for w in words if w not in ("...", "--help", "-h")]


def relaxed(parser: argparse.ArgumentParser) -> None:
    """Make every option of every sub-command optional (for fragments), in place: the
    options required alone and the groups of which one is required (--cycles | --signal)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                for a in sub._actions:
                    a.required = False
                for group in sub._mutually_exclusive_groups:
                    group.required = False


def parse_error(command: str, complete: bool) -> str | None:
    """None if the command parses, else why not (argparse's own message or the exit)."""
    argv = arguments(command)
    if not [a for a in argv if a not in ("--quiet", "--debug")]:
        return None if re.search(r"\s(--help|-h)\b", command) else "no sub-command"
    parser = build_parser([a for a in argv if not a.startswith("-")][:1])
    if not complete:
        relaxed(parser)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return f"exit {exc.code}"
    return None if getattr(args, "command", None) else "no sub-command"


def cases() -> list:
    out = []
    for doc in DOCS:
        for command, complete in shown_commands(doc.read_text(encoding="utf-8")):
            out.append(pytest.param(command, complete, id=f"{doc.name}: {command[:60]}"))
    return out


CASES = cases()


def test_docs_show_commands():
    """The extractor finds the docs' commands at all (a guard against a broken pattern)."""
    assert len(CASES) >= 50
    assert any(p.values[1] for p in CASES) and any(not p.values[1] for p in CASES)


@pytest.mark.parametrize(("command", "complete"), CASES)
def test_command_parses(command, complete, capsys):
    error = parse_error(command, complete)
    assert error is None, f"{command!r}: {error}: {capsys.readouterr().err.strip()}"


BAD_DOC = """
An unknown sub-command `durability nosuch --out x.npz`, and in a block:

```
durability mesh --input a.msh --no-such-option 3 --out a.npz
durability reduce --mesh a.npz --modes many --out b.npz
durability simulate --vehicle saloon --model qvm --event kerb
```

A good fragment `durability static --jounce 3` and a good line
`durability rainflow --signal s.csv:0 --residue half --out c.csv`.
"""


def test_extractor_refuses_what_the_cli_refuses(capsys):
    """Negative self-check: an unknown sub-command, an unknown option, a bad value and a
    complete command missing a required option fail; the two good ones pass."""
    shown = shown_commands(BAD_DOC)
    errors = {command: parse_error(command, complete) for command, complete in shown}
    assert len(shown) == 6
    bad = [c for c, e in errors.items() if e is not None]
    assert bad == [
        "durability mesh --input a.msh --no-such-option 3 --out a.npz",
        "durability reduce --mesh a.npz --modes many --out b.npz",
        "durability simulate --vehicle saloon --model qvm --event kerb",
        "durability nosuch --out x.npz",
    ]
    assert "unrecognized arguments: --no-such-option" in capsys.readouterr().err


CITED = re.compile(
    r"(?<![\w/.-])((?:pipeline|stages|models|meshes|tests|benchmarks|tools|studies)/[\w./<>*-]*[\w>*])"
)


def test_cited_paths_exist():
    """Every project path the docs cite (`models/fe/tet10.py`, `stages/static/`) exists, so a
    moved module cannot leave the docs pointing at nothing; paths with placeholders
    (`build/sim/<vehicle>-...`, `models/runs/*.toml`) are not checked."""
    assert CITED.findall("`models/fe/tet10.py`, stages/static/. models/nosuch.py") == [
        "models/fe/tet10.py",
        "stages/static",
        "models/nosuch.py",
    ]
    missing = [
        f"{doc.name}: {path}"
        for doc in DOCS
        for path in CITED.findall(doc.read_text(encoding="utf-8"))
        if not (ROOT / path).exists() and not re.search(r"[<*]", path)
    ]
    assert not missing, missing

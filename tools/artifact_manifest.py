"""The SHA-256 of every artifact file of a build folder: record it, or check a build against it.

usage: artifact_manifest.py BUILD --write FILE   record BUILD's artifacts in FILE
       artifact_manifest.py BUILD --check FILE   compare BUILD's artifacts with FILE

Every file below BUILD counts (artifacts, their provenance ``.json``, the report), except the
build's own bookkeeping, ``.options/`` and ``.rules/`` (Make's option stamps and rules files,
which name the build folder). FILE holds one line per file, ``<sha256>  <path relative to
BUILD>``, sorted by path: the format of ``sha256sum``, so ``cd BUILD && sha256sum -c FILE``
checks the same bytes.

``--check`` exits 0 when BUILD holds exactly the files of FILE with the same bytes; otherwise
it prints one line per file that differs, is missing or is not in FILE, and exits 2.

tests/data/default-run.sha256 is the default run's manifest (``durability run``, the shipped
run file), which tests/test_default_run_bytes.py checks. After a deliberate change of results
(a model, a default parameter, a plot), re-record it from a fresh build and say why in the
commit::

    durability run --build /tmp/b && python tools/artifact_manifest.py /tmp/b \\
        --write tests/data/default-run.sha256
"""

from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

BOOKKEEPING = (".options", ".rules")  # the build's own folders, not artifacts


def manifest(build: Path) -> dict[str, str]:
    """Relative POSIX path -> SHA-256 (hex) of every artifact file below ``build``, sorted."""
    out = {}
    for p in sorted(build.rglob("*")):
        rel = p.relative_to(build)
        if p.is_file() and rel.parts[0] not in BOOKKEEPING:
            out[rel.as_posix()] = hashlib.sha256(p.read_bytes()).hexdigest()
    return out


def manifest_text(digests: dict[str, str]) -> str:
    """The manifest's file text: ``<sha256>  <path>`` lines sorted by path."""
    return "".join(f"{digests[k]}  {k}\n" for k in sorted(digests))


def read_manifest(path: Path) -> dict[str, str]:
    """The path -> SHA-256 map of a manifest file written by ``manifest_text``."""
    out = {}
    for line in path.read_text().splitlines():
        digest, _, rel = line.partition("  ")
        out[rel] = digest
    return out


def mismatches(expected: dict[str, str], actual: dict[str, str]) -> list[str]:
    """One line per file whose bytes differ, that is missing, or that is not expected."""
    lines = []
    for rel in sorted(expected.keys() | actual.keys()):
        if rel not in actual:
            lines.append(f"{rel}: missing from the build")
        elif rel not in expected:
            lines.append(f"{rel}: not in the manifest")
        elif actual[rel] != expected[rel]:
            lines.append(f"{rel}: bytes differ (sha256 {actual[rel]}, recorded {expected[rel]})")
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("build", type=Path, help="the build folder")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--write", type=Path, metavar="FILE", help="record the build in FILE")
    what.add_argument("--check", type=Path, metavar="FILE", help="compare the build with FILE")
    args = parser.parse_args(argv)
    if not args.build.is_dir():
        print(f"{args.build}: error: not a build folder", file=sys.stderr)
        return 2
    digests = manifest(args.build)
    if args.write:
        args.write.write_text(manifest_text(digests))
        return 0
    if not args.check.is_file():
        print(f"{args.check}: error: no manifest file", file=sys.stderr)
        return 2
    bad = mismatches(read_manifest(args.check), digests)
    for line in bad:
        print(line)
    return 2 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())

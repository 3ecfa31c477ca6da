"""The lock file (requirements.lock, what `make setup` installs) checked against pyproject.toml.

usage: check_lock.py [--lock FILE] [--pyproject FILE]   exits 0 when the lock holds, else exits 2
with one line naming the package and the problem. The lock holds when:
  - every pin is `name==version` with at least one `--hash=`, each package once;
  - every requirement of pyproject.toml (its dependencies, each of its extras and its build
    system's requires) is pinned at a version inside its range, and so is every requirement of
    a pinned package (read from the package's installed metadata: the venv `make setup` built
    from this lock, at the pinned versions);
  - nothing else is pinned but pip, the installer `make setup` runs, pinned so it is the lock's too.
Markers are evaluated where the check runs, which must be the lock's one platform (its header):
CPython 3.11 on x86_64 Linux.
"""

import argparse
import re
import sys
import tomllib
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from packaging.markers import default_environment
from packaging.requirements import InvalidRequirement, Requirement
from packaging.utils import NormalizedName, canonicalize_name
from packaging.version import Version

# The platform the lock is resolved for: markers mean what they mean there.
TARGET = {"python_version": "3.11", "platform_machine": "x86_64", "sys_platform": "linux"}
INSTALLER = Requirement("pip")
HASH = re.compile(r"--hash=(sha256|sha384|sha512):[0-9a-f]+")
COMMENT = re.compile(r"(^|\s)#.*$")


class LockError(Exception):
    """One problem with the lock: its message is the line the check prints."""


@dataclass(frozen=True)
class Pin:
    """One `name==version` line of the lock and the hashes of its files."""

    name: NormalizedName
    version: Version
    hashes: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.name}=={self.version}"


def read_pins(lock: Path) -> dict[NormalizedName, Pin]:
    """The lock's pins by normalised name.

    Parameters: lock, a requirements file of `name==version --hash=algo:hex ...` lines (a
    backslash continues a line, `#` starts a comment). Returns {name: Pin}; raises LockError on a
    line that is not such a pin, a pin without a hash, or a package pinned twice.
    """
    pins: dict[NormalizedName, Pin] = {}
    logical = lock.read_text().replace("\\\n", " ").splitlines()
    for line in (COMMENT.sub("", raw).strip() for raw in logical):
        if not line:
            continue
        words = line.split()
        spec = " ".join(w for w in words if not w.startswith("--"))
        bad = [w for w in words if w.startswith("--") and not HASH.fullmatch(w)]
        try:
            req = Requirement(spec)
        except InvalidRequirement:
            raise LockError(f"{lock.name}: `{spec}` is not a `name==version` pin") from None
        name = canonicalize_name(req.name)
        specs = list(req.specifier)
        if len(specs) != 1 or specs[0].operator != "==" or "*" in specs[0].version:
            raise LockError(f"{lock.name}: {req} is not pinned to one version with ==")
        if req.marker or req.extras or req.url:
            raise LockError(f"{lock.name}: {req} has a marker, extras or a URL (a pin has none)")
        if bad:
            raise LockError(f"{lock.name}: {req} has an option that is not a hash: {bad[0]}")
        pin = Pin(name, Version(specs[0].version), tuple(w for w in words if HASH.fullmatch(w)))
        if not pin.hashes:
            raise LockError(f"{lock.name}: {pin} has no hash")
        if name in pins:
            raise LockError(f"{lock.name}: {name} is pinned twice ({pins[name]}, {pin})")
        pins[name] = pin
    return pins


def project_requirements(pyproject: Path) -> list[Requirement]:
    """What pyproject.toml requires: its dependencies, every extra's and its build's.

    Parameters: pyproject, the project's pyproject.toml. Returns the requirements in file order,
    without those naming the project itself (an extra that includes another).
    """
    data = tomllib.loads(pyproject.read_text())
    project = data["project"]
    texts = list(project.get("dependencies", []))
    for extra in project.get("optional-dependencies", {}).values():
        texts += extra
    texts += data.get("build-system", {}).get("requires", [])
    own = canonicalize_name(project["name"])
    return [r for r in map(Requirement, texts) if canonicalize_name(r.name) != own]


def applies(req: Requirement, extras: frozenset[str]) -> bool:
    """Whether req is needed here when its dependant is installed with these extras."""
    if req.marker is None:
        return True
    env = default_environment()
    return any(req.marker.evaluate({**env, "extra": e}) for e in ("", *sorted(extras)))


def pinned_within(req: Requirement, pins: dict[NormalizedName, Pin], lock: Path, by: str) -> Pin:
    """The pin that satisfies req (required by `by`); raises LockError if none does."""
    name = canonicalize_name(req.name)
    if name not in pins:
        raise LockError(f"{lock.name}: {name}: required by {by} ({req}) but not pinned")
    pin = pins[name]
    if not req.specifier.contains(pin.version, prereleases=True):
        raise LockError(f"{lock.name}: {pin} is outside the range of {by} ({req})")
    return pin


def check(lock: Path, pyproject: Path) -> None:
    """Raise LockError with the first problem of the lock against pyproject; None if it holds."""
    env = default_environment()
    if any(env[k] != v for k, v in TARGET.items()):
        want = ", ".join(f"{k} {v}" for k, v in TARGET.items())
        here = ", ".join(f"{k} {env[k]}" for k in TARGET)
        raise LockError(f"{lock.name}: the lock is for {want}; this machine has {here}")
    pins = read_pins(lock)
    needed = [
        (r, pyproject.name) for r in project_requirements(pyproject) if applies(r, frozenset())
    ]
    needed.append((INSTALLER, "make setup (the installer)"))
    seen: set[tuple[NormalizedName, frozenset[str]]] = set()
    while needed:
        req, by = needed.pop(0)
        pin = pinned_within(req, pins, lock, by)
        extras = frozenset(canonicalize_name(e) for e in req.extras)
        if (pin.name, extras) in seen:
            continue
        seen.add((pin.name, extras))
        try:
            installed = metadata.distribution(pin.name)
        except metadata.PackageNotFoundError:
            raise LockError(f"{lock.name}: {pin} is not installed here (make setup)") from None
        if Version(installed.version) != pin.version:
            raise LockError(
                f"{lock.name}: {pin} is pinned but {installed.version} is installed (make setup)"
            )
        parent = f"{pin.name}[{','.join(sorted(extras))}]" if extras else pin.name
        for text in installed.requires or []:
            dep = Requirement(text)
            if applies(dep, extras):
                needed.append((dep, parent))
    for name, pin in pins.items():
        if name not in {n for n, _ in seen}:
            raise LockError(
                f"{lock.name}: {pin} is neither required by {pyproject.name} "
                "nor a dependency of a pinned package"
            )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lock", type=Path, default=Path("requirements.lock"))
    parser.add_argument("--pyproject", type=Path, default=Path("pyproject.toml"))
    args = parser.parse_args(argv)
    try:
        check(args.lock, args.pyproject)
    except LockError as err:
        print(err, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Progress bars on stderr for every step that may take more than a second.

A bar appears only after one second (tqdm's ``delay``), so fast steps stay silent; ``--quiet``
switches every bar off through :func:`set_quiet`.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Iterable, TypeVar

if TYPE_CHECKING:  # tqdm is imported by the first bar: 0.1 s of start-up that --help skips
    from tqdm import tqdm

T = TypeVar("T")
_quiet = False


def set_quiet(quiet: bool) -> None:
    global _quiet
    _quiet = quiet


def is_quiet() -> bool:
    return _quiet


def bar(
    iterable: Iterable[T] | None = None,
    *,
    total: float | None = None,
    desc: str = "",
    unit: str = "it",
) -> tqdm:
    """A tqdm bar on stderr, shown after 1 s, disabled by ``--quiet``."""
    from tqdm import tqdm

    return tqdm(
        iterable,
        total=total,
        desc=desc,
        unit=unit,
        file=sys.stderr,
        delay=1.0,
        mininterval=0.5,
        leave=False,
        disable=_quiet,
        dynamic_ncols=True,
    )


def say(line: str) -> None:
    """One summary line per stage on stderr (silenced by ``--quiet``)."""
    if not _quiet:
        print(line, file=sys.stderr, flush=True)

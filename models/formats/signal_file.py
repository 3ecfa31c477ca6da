"""One measured channel from a signal file: ``FILE[:CHANNEL]``, the reader chosen by extension.

Every command that reads a load history (``durability rainflow --signal``, ``durability damage
--signal``) goes through :func:`read_signal`, so a new format is added here once. ``.csv``: a
column by header name or 0-based index (:mod:`models.formats.csv_table`); ``.rsp``/``.rpc``/``.tim``
(RPC-III): a channel by name or 1-based number (:mod:`models.formats.rpc3`). Further formats
register a reader with ``@SIGNAL_FORMATS.register(extension, ...)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from models.runtime.errors import InputError
from models.runtime.registry import Registry


@dataclass(frozen=True)
class Signal:
    """One channel: ``values`` (n,) in the file's unit, ``name`` the channel it came from,
    ``dt`` the sample step in s where the file gives it (else None), ``unit`` where known."""

    path: Path
    name: str
    values: np.ndarray
    dt: float | None = None
    unit: str | None = None


# extension (with dot, any case) -> reader(path, channel or None) -> Signal
SIGNAL_FORMATS: Registry[Callable[[Path, str | None], Signal]] = Registry(casefold=True)


def split_spec(spec: str) -> tuple[Path, str | None]:
    """``FILE[:CHANNEL]`` -> (path, channel or None); a path that exists as given wins."""
    path = Path(spec)
    if not path.exists() and ":" in spec:
        head, channel = spec.rsplit(":", 1)
        return Path(head), channel
    return path, None


def read_signal(spec: str) -> Signal:
    """The channel named by ``FILE[:CHANNEL]``, at least two finite samples.

    Raises :class:`~models.runtime.errors.InputError` for an unknown format, a missing or ambiguous
    channel, or fewer than two samples."""
    path, channel = split_spec(spec)
    reader = SIGNAL_FORMATS.lookup(path.suffix, path, "extension", got=path.suffix or "none")
    sig = reader(path, channel)
    if sig.values.size < 2:
        raise InputError(path, sig.name, "at least two samples", sig.values.size)
    if not np.all(np.isfinite(sig.values)):
        raise InputError(path, sig.name, "finite samples", "a non-finite value")
    return sig


@SIGNAL_FORMATS.register(".csv")
def _read_csv(path: Path, channel: str | None) -> Signal:
    from models.formats.csv_table import read_csv_table

    table = read_csv_table(path)
    if channel is None:
        if len(table) != 1:
            raise InputError(
                path,
                "column",
                f"FILE.csv:COLUMN for a file with several columns ({', '.join(table)})",
            )
        channel = next(iter(table))
    if channel not in table:
        raise InputError(path, "column", f"one of {', '.join(table)}", channel)
    return Signal(path, channel, table[channel])


@SIGNAL_FORMATS.register(".rsp", ".rpc", ".tim")
def _read_rpc3(path: Path, channel: str | None) -> Signal:
    from models.formats.rpc3 import channel as pick
    from models.formats.rpc3 import read_rpc3

    c = pick(read_rpc3(path)[0], channel, path)
    return Signal(path, c.name, c.values, c.dt, c.unit)

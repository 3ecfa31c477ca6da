"""RPC-III time histories (MTS; the exchange format of nCode, Adams Durability, FEMFAT and test
rigs) through the ``rpc3-file`` package, which passes the project's tests (tests/test_rpc3.py:
nCode's own header statistics, round trips, an independent reader of the format description).

The format: a header of 512-byte blocks of 128-byte keyword records (32-byte name, 96-byte value,
NUL-padded), ``FORMAT``, ``NUM_HEADER_BLOCKS``, ``NUM_PARAMS`` first; then the data in groups of
``PTS_PER_GROUP`` samples per channel, channel after channel (demultiplexed), the last group
padded; ``DATA_TYPE`` ``SHORT_INTEGER`` (int16 x ``SCALE.CHAN_n``, the default when the key is
absent) or ``FLOATING_POINT`` (IEEE float32). Channel n is described by ``DESC.CHAN_n`` (its
name) and ``UNITS.CHAN_n``; ``DELTA_T`` is the sample step (s).
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from models.runtime.errors import InputError

DATA_TYPES = ("short_integer", "floating_point")
# a fixed date makes the same channels give the same bytes (artifacts are reproducible); the
# time of writing is in the provenance JSON beside the file
FIXED_DATE = "1970-01-01T00:00:00"


@dataclass(frozen=True)
class Rpc3Channel:
    name: str
    unit: str
    values: np.ndarray  # (n,) float64, in the channel's unit
    dt: float  # s


def read_rpc3(path: str | Path) -> tuple[list[Rpc3Channel], dict[str, object]]:
    """Every channel of an RPC-III time-history file, and its header parameters."""
    import rpc3

    rpc3.rpc3.progressbar = False
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "an existing RPC-III file")
    try:
        channels, params = rpc3.read(str(path))
    except Exception as exc:  # FileFormatError, struct/ValueError on a damaged file
        detail = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise InputError(path, "header", "an RPC-III time-history file", detail) from None
    params = dict(params)
    short = str(params.get("DATA_TYPE", "SHORT_INTEGER")).upper() == "SHORT_INTEGER"
    out = []
    for i, c in enumerate(channels, 1):
        values = np.asarray(c.data, dtype=np.float64)
        if short:
            # rpc3-file returns int16 x SCALE in float32 (6e-8 relative); the integers are
            # recovered exactly (32767 x 6e-8 << 0.5) and scaled again in float64
            scale = float(params[f"SCALE.CHAN_{i}"])
            values = np.round(values / scale) * scale
        out.append(Rpc3Channel(str(c.name), str(c.unit), values, float(c.dt)))
    return out, params


def encode_rpc3(
    names: list[str],
    units: list[str],
    values: np.ndarray,
    dt: float,
    data_type: str = "floating_point",
) -> bytes:
    """The bytes of an RPC-III file of channels ``values`` (n_channels, n_samples), step dt (s).

    ``short_integer``: int16 with a per-channel scale of max|x| / 32752 (the format's full scale;
    a round trip is within half a scale step); ``floating_point``: float32 (a round trip is exact
    for float32 values)."""
    import rpc3

    if data_type not in DATA_TYPES:
        raise InputError(None, "--data-type", " or ".join(DATA_TYPES), data_type)
    rpc3.rpc3.progressbar = False
    values = np.atleast_2d(np.asarray(values, dtype=np.float64))
    channels = [
        rpc3.Channel(name=n, unit=u, dt=float(dt), data=v) for n, u, v in zip(names, units, values)
    ]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "out.rsp"
        rpc3.write(
            str(path),
            channels,
            datatype=int if data_type == "short_integer" else float,
            extra_params={"DATE": FIXED_DATE, "OPERATION": "suspension-durability export"},
        )
        return path.read_bytes()


def channel(channels: list[Rpc3Channel], spec: str | None, path: Path) -> Rpc3Channel:
    """A channel by name (``DESC.CHAN_n``) or 1-based number; the only one if ``spec`` is None."""
    names = [c.name for c in channels]
    if spec is None:
        if len(channels) != 1:
            raise InputError(
                path,
                "channel",
                "FILE.rsp:CHANNEL (a name or 1-based number) for "
                f"a file of {len(channels)} channels ({', '.join(names)})",
            )
        return channels[0]
    if spec in names:
        if names.count(spec) > 1:
            raise InputError(path, "channel", "a unique channel name (or its number)", spec)
        return channels[names.index(spec)]
    if spec.isdigit() and 1 <= int(spec) <= len(channels):
        return channels[int(spec) - 1]
    raise InputError(
        path, "channel", f"a name ({', '.join(names)}) or a number 1-{len(channels)}", spec
    )

"""``durability rainflow``: ASTM E1049-85 rainflow cycles of every channel of a stress artifact,
or of one measured channel (``--signal FILE.csv[:COLUMN] --out CYCLES.csv``, columns
``range,mean,count`` in the signal's unit; count 0.5 for a half cycle)."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from models.formats.csv_table import csv_text
from models.formats.signal_file import read_signal
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import provenance, read_npz, write_bytes, write_npz
from pipeline.checks import check_offsets, finite
from pipeline.options.arguments import add_required_paths
from stages.rainflow import RESIDUE_POLICIES, count_cycles, largest_range_matrix

HELP = "rainflow cycles (range, mean, count) of every surface node, or of one CSV channel"
ORDER = 50

STRESS_KEYS = (
    "turning_points",
    "offsets",
    "channel_node",
    "channel_plane",
    "max_abs_equivalent",
    "equivalent",
    "event",
    "duration",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--stress", type=Path, help="stress artifact (build/stress/<...>.npz)")
    src.add_argument(
        "--signal",
        help="one channel: FILE.csv[:COLUMN] (column name or index) "
        "or FILE.rsp:CHANNEL (RPC-III: name or 1-based number)",
    )
    add_required_paths(p, out="cycles artifact (.npz) for --stress, CYCLES.csv for --signal")
    p.add_argument(
        "--residue",
        choices=RESIDUE_POLICIES,
        default="half",
        help="residue policy: half cycles (ASTM, default) or close it as a repeated history",
    )
    p.add_argument(
        "--bins",
        type=int,
        default=32,
        help="bins per axis of the range-mean histogram (default 32)",
    )


# A rainflow matrix of more bins per axis than this resolves nothing more (bins^2 cells of 8 B)
MAX_BINS = 1000


def run(args: argparse.Namespace) -> int:
    if not 1 <= args.bins <= MAX_BINS:
        raise InputError(None, "--bins", f"1 to {MAX_BINS} bins per axis", args.bins)
    if args.signal is not None:
        sig = read_signal(args.signal)
        path, x = sig.path, sig.values
        if args.out.suffix.lower() != ".csv":
            raise InputError(args.out, "--out", "a .csv path for --signal")
        cyc = count_cycles(x, residue=args.residue)
        finite(
            path,
            sig.name,
            cyc.range,
            "cycle ranges overflow: the signal's values are too large for binary64 differences",
        )
        write_bytes(
            args.out, csv_text({"range": cyc.range, "mean": cyc.mean, "count": cyc.count}).encode()
        )
        say(
            f"rainflow: {path.name}: {x.size} samples -> {cyc.range.size} cycle entries, "
            f"{cyc.count.sum():g} cycles -> {args.out}"
        )
        return 0
    stress = read_npz(args.stress, required=STRESS_KEYS)
    finite(args.stress, "turning_points", stress["turning_points"])
    check_offsets(args.stress, stress["offsets"], stress["turning_points"].size)
    cyc = count_cycles(stress["turning_points"], stress["offsets"], residue=args.residue)
    finite(
        args.stress,
        "turning_points",
        cyc.range,
        "cycle ranges overflow: turning points too large for binary64 differences",
    )
    matrix = largest_range_matrix(cyc, args.bins)
    arrays = {
        "range": cyc.range,
        "mean": cyc.mean,
        "count": cyc.count,
        "offsets": cyc.offsets,
        "channel_node": stress["channel_node"],
        "channel_plane": stress["channel_plane"],
        "max_abs_equivalent": stress["max_abs_equivalent"],
        "equivalent": stress["equivalent"],
        "event": stress["event"],
        "duration": stress["duration"],
        "residue": np.array(args.residue),
        "histogram": matrix.histogram,
        "histogram_channel": np.array(matrix.channel, dtype=np.int64),
        "histogram.range_edges": matrix.range_edges,
        "histogram.mean_edges": matrix.mean_edges,
    }
    write_npz(
        args.out,
        arrays,
        provenance(
            "rainflow", {"residue": args.residue, "bins": args.bins}, {"stress": args.stress}
        ),
    )
    say(
        f"rainflow: {cyc.offsets.size - 1} channels, {cyc.range.size} cycle entries "
        f"({cyc.count.sum():g} cycles) -> {args.out}"
    )
    return 0

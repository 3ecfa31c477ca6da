"""``durability damage``: damage and life of one channel (contract).

Stress-life: ``--cycles CYCLES.csv`` (columns range, mean, count; range and mean in Pa)
``--material NAME [--mean-stress METHOD] [--miner VARIANT] --out DAMAGE.json``.
Strain-life: ``--signal FILE.csv[:COLUMN] --material NAME --method strain-life
[--parameter swt|p-ram|morrow] [--notch-rule neuber|glinka] --out DAMAGE.json``: one channel of
elastic notch stress (Pa), taken as a pass that repeats.

``DAMAGE.json`` holds ``damage`` (per pass of the signal, or per repeat of the given cycles,
divided by the allowable damage sum D_M) and ``life`` = 1 / damage (repeats to failure;
``null`` with ``infinite_life`` true when nothing damages)."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from models.config.params import Params
from models.formats.csv_table import read_csv_table
from models.formats.signal_file import read_signal
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import write_json
from pipeline.options.arguments import add_required_paths
from pipeline.options.fatigue import (
    add_material_arguments,
    add_strain_life_arguments,
    chosen_strain_life_model,
)
from stages.fatigue import fatigue_material
from stages.fatigue.channel_life import cycles_life, signal_life

HELP = "damage and life of one channel: its cycles (stress-life) or its signal (strain-life)"
ORDER = 65


def add_arguments(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--cycles", type=Path, help="CSV with columns range,mean,count (stress-life)")
    src.add_argument("--signal", help="FILE[:COLUMN]: elastic notch stress in Pa (strain-life)")
    p.add_argument(
        "--method",
        choices=("stress-life", "strain-life"),
        default=None,
        help="stress-life (with --cycles) or strain-life (with --signal)",
    )
    add_required_paths(p, out="DAMAGE.json")
    add_material_arguments(p)
    add_strain_life_arguments(p)


def read_cycles_csv(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    table = read_csv_table(path)
    for col in ("range", "mean", "count"):
        if col not in table:
            raise InputError(path, "header", "columns range,mean,count", ",".join(table))
    for col in ("range", "count"):
        bad = np.flatnonzero(table[col] < 0)
        if bad.size:
            raise InputError(
                path,
                f"row {bad[0] + 2}, column {col}",
                "a non-negative value",
                float(table[col][bad[0]]),
            )
    return table["range"], table["mean"], table["count"]


def run(args: argparse.Namespace) -> int:
    method = args.method or ("strain-life" if args.signal else "stress-life")
    if (method == "strain-life") != (args.signal is not None):
        raise InputError(
            None, "--method", "strain-life with --signal, stress-life with --cycles", method
        )
    materials = Params.load(args.materials)
    if method == "stress-life":
        material = fatigue_material(materials, args.material)
        rng, mean, count = read_cycles_csv(args.cycles)
        result = cycles_life(
            rng, mean, count, material, miner=args.miner, mean_stress=args.mean_stress
        )
        result["cycles_file"] = str(args.cycles)
        what = f"{count.sum():g} cycles"
    else:
        model = chosen_strain_life_model(args, materials)
        sig = read_signal(args.signal)
        result = signal_life(sig.values, args.material, model) | {"signal": args.signal}
        what = f"{sig.values.size} samples, {result['hystereses_per_pass']} hystereses per pass"
    write_json(args.out, result)
    d, lf = result["damage"], result["life"]
    say(
        f"damage: {what}, D = {d:.4g}, life = "
        + (f"{lf:.4g} repeats" if lf is not None else "infinite")
        + f" -> {args.out}"
    )
    return 0

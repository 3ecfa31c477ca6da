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

from models.config.materials import load_fatigue, load_strain_life
from models.config.params import PACKAGE_DATA, Params
from models.formats.csv_table import read_csv_table
from models.formats.signal_file import read_signal
from models.runtime.errors import InputError
from models.runtime.progress import say
from pipeline.artifacts import write_json
from stages.fatigue import MEAN_STRESS_METHODS, MINER_VARIANTS, cycle_damage, life, load_material
from stages.fatigue.damage_parameter import DAMAGE_PARAMETERS
from stages.fatigue.notch import NOTCH_RULES
from stages.fatigue.results import finite_life
from stages.fatigue.strain_life import signal_damage, strain_life_model

HELP = "damage and life of one channel: its cycles (stress-life) or its signal (strain-life)"
ORDER = 65


def add_material_arguments(p: argparse.ArgumentParser) -> None:
    """Options shared with ``durability fatigue``."""
    p.add_argument(
        "--material", default="steel", help="material name in the materials file (default steel)"
    )
    p.add_argument(
        "--materials",
        type=Path,
        default=PACKAGE_DATA / "materials.toml",
        help="materials file (default models/materials.toml)",
    )
    p.add_argument(
        "--mean-stress",
        choices=MEAN_STRESS_METHODS,
        default="fkm",
        help="stress-life mean-stress correction (default fkm)",
    )
    p.add_argument(
        "--miner",
        choices=MINER_VARIANTS,
        default="haibach",
        help="S-N curve below the knee: Miner elementary (k2 = k), original "
        "(no damage), haibach (k2 = 2k - 1, default)",
    )


def add_strain_life_arguments(p: argparse.ArgumentParser) -> None:
    """The strain-life route's options (shared with ``durability fatigue``)."""
    p.add_argument(
        "--parameter",
        choices=DAMAGE_PARAMETERS,
        default="swt",
        help="strain-life damage parameter: swt (default), p-ram (FKM non-linear), morrow, "
        "p-raj (FKM non-linear crack-opening parameter; the guideline pairs it with "
        "--notch-rule seeger-beste and --k-p)",
    )
    p.add_argument(
        "--notch-rule",
        choices=NOTCH_RULES,
        default="neuber",
        help="notch rule from elastic to elastic-plastic notch stress: neuber (default), glinka "
        "or seeger-beste (needs --k-p > 1)",
    )
    p.add_argument(
        "--k-p",
        type=float,
        default=0.0,
        help="plastic notch factor K_p > 1 of the extended Neuber and the Seeger-Beste rules "
        "(default 0: the classic Neuber rule)",
    )


def check_strain_life_arguments(args: argparse.Namespace) -> None:
    """--k-p: 0 or > 1, and > 1 for the Seeger-Beste rule (an InputError otherwise)."""
    if args.k_p != 0.0 and not args.k_p > 1.0:
        raise InputError(
            None, "--k-p", "a plastic notch factor > 1 (or 0: classic Neuber)", args.k_p
        )
    if args.notch_rule == "seeger-beste" and not args.k_p > 1.0:
        raise InputError(
            None, "--k-p", "a plastic notch factor > 1 for --notch-rule seeger-beste", args.k_p
        )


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
    p.add_argument("--out", type=Path, required=True, help="DAMAGE.json")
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
        material = load_material(materials, args.material)
        rng, mean, count = read_cycles_csv(args.cycles)
        miner_sum = float(
            cycle_damage(
                rng, mean, count, material, miner=args.miner, mean_stress=args.mean_stress
            ).sum()
        )
        d = miner_sum / material.allowable_damage_sum
        result = {
            "method": method,
            "material": args.material,
            "mean_stress": args.mean_stress,
            "miner": args.miner,
            "miner_sum": miner_sum,
            "allowable_damage_sum": material.allowable_damage_sum,
            "cycles": float(count.sum()),
            "cycles_file": str(args.cycles),
        }
        what = f"{count.sum():g} cycles"
    else:
        check_strain_life_arguments(args)
        sig = read_signal(args.signal)
        model = strain_life_model(
            load_strain_life(materials, args.material),
            load_fatigue(materials, args.material),
            args.parameter,
            args.notch_rule,
            args.k_p,
        )
        d, first, hyst = signal_damage(sig.values, model)
        result = {
            "method": method,
            "material": args.material,
            "parameter": args.parameter,
            "notch_rule": args.notch_rule,
            "k_p": args.k_p,
            "allowable_damage_sum": model.allowable_damage_sum,
            "cyclic_data": model.source,
            "damage_first_pass": first,
            "hystereses_per_pass": int(hyst.shape[0]),
            "samples": int(sig.values.size),
            "signal": args.signal,
        }
        what = f"{sig.values.size} samples, {hyst.shape[0]} hystereses per pass"
    lf = finite_life(float(life(d)))
    result |= {"damage": d, "life": lf["value"], "infinite_life": lf["infinite"]}
    write_json(args.out, result)
    say(
        f"damage: {what}, D = {d:.4g}, life = "
        + (f"{lf['value']:.4g} repeats" if lf["value"] is not None else "infinite")
        + f" -> {args.out}"
    )
    return 0

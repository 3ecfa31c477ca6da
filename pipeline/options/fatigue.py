"""The fatigue routes' command-line options, shared by ``durability damage`` and ``durability
fatigue``: the material and the stress-life route's options, the strain-life route's options,
and the strain-life model they choose."""

from __future__ import annotations

import argparse

from models.config.materials import load_fatigue, load_strain_life
from models.config.params import Params
from models.runtime.errors import InputError
from pipeline.options.arguments import add_materials_argument
from stages.fatigue import MEAN_STRESS_METHODS, MINER_VARIANTS
from stages.fatigue.damage_parameter import DAMAGE_PARAMETERS
from stages.fatigue.notch import NOTCH_RULES
from stages.fatigue.strain_life import StrainLifeModel, strain_life_model


def add_material_arguments(p: argparse.ArgumentParser) -> None:
    """--material, --materials and the stress-life route's --mean-stress and --miner."""
    p.add_argument(
        "--material", default="steel", help="material name in the materials file (default steel)"
    )
    add_materials_argument(p)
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
    """The strain-life route's --parameter, --notch-rule and --k-p."""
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


def chosen_strain_life_model(args: argparse.Namespace, materials: Params) -> StrainLifeModel:
    """The strain-life model of ``args.material`` in ``materials`` with the route's options;
    --k-p must be 0 or > 1, and > 1 for the Seeger-Beste rule (an InputError otherwise)."""
    if args.k_p != 0.0 and not args.k_p > 1.0:
        raise InputError(
            None, "--k-p", "a plastic notch factor > 1 (or 0: classic Neuber)", args.k_p
        )
    if args.notch_rule == "seeger-beste" and not args.k_p > 1.0:
        raise InputError(
            None, "--k-p", "a plastic notch factor > 1 for --notch-rule seeger-beste", args.k_p
        )
    return strain_life_model(
        load_strain_life(materials, args.material),
        load_fatigue(materials, args.material),
        args.parameter,
        args.notch_rule,
        args.k_p,
    )

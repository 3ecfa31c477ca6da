"""Output keys of ``summary.json``: a dotted path to a number in it (``fvm.life_km_at_ps``,
``verdict.load_factor.fvm``, ``arm_checks.ball_joint_stiffness``), and
``strength_cases.<case>.utilisation``, the case's largest von Mises stress over its allowable.
A design loop's outputs and constraints and the shipped arm's design record
(:mod:`pipeline.stage_artifacts.arm_design`) read the summary through these keys."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from models.runtime.errors import InputError


def dig(tree: Any, key: str) -> Any:
    """The value at the dotted ``key`` of the nested dicts ``tree`` (None where it is absent)."""
    node = tree
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def summary_value(summary: dict, key: str, file: Path | str) -> float:
    """The number at output ``key`` of ``summary`` (NaN where the summary has null or lacks it;
    ``file``: the summary's path, for the error of a key that names no number)."""
    parts = key.split(".")
    if parts[0] == "strength_cases" and parts[-1] == "utilisation":
        case = dig(summary, ".".join(parts[:-1]))
        return math.nan if case is None else case["max_von_mises"] / case["allowable"]
    v = dig(summary, key)
    if v is not None and not isinstance(v, (int, float)):  # a bool counts as 0 / 1
        raise InputError(file, key, "a number in the summary", v)
    return math.nan if v is None else float(v)

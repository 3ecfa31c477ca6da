"""A run file's ``[<stage>.options]`` checked against that stage's own command-line arguments.

The plan passes each option to the stage's command as ``--name value``; a misspelt name, a value
the option's type or choices refuse, or an option the plan sets itself would otherwise surface
only when that step runs (minutes into a run) or, for a name argparse abbreviates, silently
mean another option. :func:`check_run_options` refuses all of them before the first step, with
the run file and the dotted field named (``reduce.options.modse: expected an option of
durability reduce (did you mean 'modes'?)``).
"""

from __future__ import annotations

import argparse
import functools
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from models.config.params import did_you_mean
from models.runtime.errors import InputError

# the arguments the plan gives each stage itself (inputs, outputs, the part): not run-file options
PLAN_SET = {
    "mesh": ("input", "out", "part", "parts"),
    "reduce": ("mesh", "out", "render"),
    "simulate": ("vehicle", "model", "event", "flex", "out"),
    "stress": ("sim", "flex", "out"),
    "rainflow": ("stress", "signal", "out"),
    "fatigue": ("cycles", "stress", "flex", "mission", "events_dir", "out"),
}


@functools.lru_cache(maxsize=None)
def _stage_parser(stage: str) -> argparse.ArgumentParser:
    """The CLI's own parser of one stage (only that command's module is imported)."""
    from pipeline.cli import build_parser  # imported late: no cycle

    parser = build_parser([stage])
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[stage]


def _options_of(parser: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    out = {}
    for action in parser._actions:
        for flag in action.option_strings:
            if flag.startswith("--") and flag not in ("--help", "--debug", "--quiet"):
                out[flag[2:].replace("-", "_")] = action
    return out


def check_option(
    file: Path, stage: str, key: str, value: Any, options: Mapping[str, argparse.Action]
) -> None:
    """One ``[<stage>.options]`` entry against the stage's argument ``--key``."""
    field = f"{stage}.options.{key}"
    name = key.replace("-", "_")
    if name in PLAN_SET.get(stage, ()):
        raise InputError(
            file,
            field,
            f"an option the run file may set (the plan gives --{key.replace('_', '-')} itself)",
            "a plan-set option",
        )
    action = options.get(name)
    if action is None:
        raise InputError(
            file,
            field,
            f"an option of durability {stage}"
            + (did_you_mean(name, options) or f" (one of {', '.join(options)})"),
            "an unknown option",
        )
    if isinstance(value, (dict, list)) or action.nargs == 0:
        raise InputError(file, field, "one value (a string, number or boolean)", value)
    text = str(value)
    if "\n" in text or "\r" in text:
        raise InputError(file, field, "a value on one line", text)
    try:
        converted = action.type(text) if callable(action.type) else text
    except (TypeError, ValueError, argparse.ArgumentTypeError) as exc:
        raise InputError(
            file,
            field,
            f"a value of --{key.replace('_', '-')}: "
            + (str(exc).split(", got ")[0].removeprefix("expected ") or "of its type"),
            value,
        ) from None
    if action.choices is not None and converted not in action.choices:
        raise InputError(
            file,
            field,
            "one of " + ", ".join(map(str, action.choices)) + did_you_mean(text, action.choices),
            value,
        )


def check_run_options(file: Path, options: Mapping[str, Mapping[str, Any]]) -> None:
    """Every stage's options of a run file (``{stage: {key: value}}``), before any step runs."""
    from pipeline.commands import command_names

    stages = command_names()
    for stage, table in options.items():
        if stage not in stages:
            raise InputError(file, stage, "a stage of the run" + did_you_mean(stage, stages))
        opts = _options_of(_stage_parser(stage))
        for key, value in table.items():
            check_option(file, stage, key, value, opts)

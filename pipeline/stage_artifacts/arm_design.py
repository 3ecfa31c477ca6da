"""The shipped arm's design record (a run file's ``arm_design``, e.g. ``meshes/arm_design.toml``)
read and judged on the run's own results: the design loop that found the arm (its study file and
what it found), the constraints the arm was designed to (the optimiser's ``--subject-to``
grammar, :mod:`pipeline.campaign.constraint`), each evaluated on this run's ``summary.json``
through the design loop's own output keys (:mod:`stages.report.summary_keys`, ``arm.mass`` from
the flex artifact, ``arm.damper_clearance`` from the arm's geometry file), and the constraint that
binds: the one of the least relative margin (:meth:`Constraints.binding`, the quantity the loop
walked on). The record says which constraint the designers expect to bind and why; the report
says so only when this run's results agree, and otherwise names the one that binds instead."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

from meshes.arm_checks import damper_clearance
from models.config.params import Params
from models.config.schemas import ARM_DESIGN
from models.runtime.errors import InputError
from models.runtime.paths import PROJECT_ROOT
from pipeline.campaign.constraint import Constraints, parse_constraint
from stages.report.summary_keys import summary_value

FIELDS = ("study", "objective", "geometry", "hardpoints", "found", "constraints", "binding", "why")


def load_design_record(path: Path, root: Path = PROJECT_ROOT) -> dict:
    """The record at ``path``: its text fields, ``constraints`` (:class:`Constraints`) and the
    geometry and hardpoint files (paths); a missing field, a constraint outside the grammar, a
    ``binding`` that is none of the constraints' keys or a file that does not exist is an
    InputError naming the field."""
    p = Params.load(path, ARM_DESIGN)
    raw = tomllib.loads(Path(path).read_text())
    for f in FIELDS:
        if not p.has(f):
            raise InputError(path, f, "this field (the design record, models/config/schemas.py)")
    items = []
    for i, text in enumerate(raw["constraints"]):
        try:
            items.append(parse_constraint(text, f"constraints[{i}]"))
        except InputError as exc:  # the record's file, not a command line's
            raise InputError(path, f"constraints[{i}]", exc.expected, text) from None
    if not items:
        raise InputError(path, "constraints", "at least one constraint")
    try:
        objective = parse_constraint(p.text("objective"), "objective")
    except InputError as exc:
        raise InputError(path, "objective", exc.expected, p.text("objective")) from None
    keys = [c.key for c in items]
    if p.text("binding") not in keys:
        raise InputError(path, "binding", "the key of one of the constraints: " + ", ".join(keys))
    out = {f: p.text(f) for f in ("study", "found", "binding", "why")}
    for f in ("study", "geometry", "hardpoints"):
        if not (root / p.text(f)).is_file():
            raise InputError(path, f, "an existing file (relative to the project root)", p.text(f))
    out["geometry"], out["hardpoints"] = root / p.text("geometry"), root / p.text("hardpoints")
    out["constraints"], out["objective"] = Constraints(tuple(items)), objective
    return out


def design_summary(record: dict, summary: dict, mass: float, summary_file: Path | str) -> dict:
    """``summary.json``'s ``arm_design``: every constraint of ``record`` on this run (``summary``:
    the run's summary.json so far; ``mass``: the arm's, kg) with its value, relative margin
    (ln(value / bound), the optimiser's) and whether it is met, least margin first; the
    constraint that binds, whether it is the record's, the record's reason (when it is), the
    objective's value against its bound and ``passed`` (every constraint and the objective's
    bound met)."""
    c: Constraints = record["constraints"]
    objective = record["objective"]
    extra = {
        "arm.mass": mass,
        "arm.damper_clearance": damper_clearance(
            Params.load(record["hardpoints"]), Params.load(record["geometry"])
        ),
    }
    values = {
        x.key: extra[x.key] if x.key in extra else summary_value(summary, x.key, summary_file)
        for x in (*c.items, objective)
    }
    rows = sorted(
        (
            {
                "constraint": str(x),
                "value": values[x.key],
                "relative_margin": c.relative(x, values[x.key]),
                "met": x.holds(values[x.key]),
            }
            for x in c.items
        ),
        key=lambda r: r["relative_margin"],
    )
    binding = c.binding(values)
    as_recorded = binding.key == record["binding"]
    return {
        "study": record["study"],
        "found": record["found"],
        "objective": {
            "bound": str(objective),
            "value": values[objective.key],
            "met": objective.holds(values[objective.key]),
        },
        "binding": str(binding),
        "binding_as_recorded": as_recorded,
        "recorded_binding": record["binding"],
        "why": record["why"] if as_recorded else None,
        "constraints": [
            r | {"relative_margin": None}
            if not math.isfinite(r["relative_margin"])
            else r  # JSON has no -inf (a NaN value: never met)
            for r in rows
        ],
        "passed": all(r["met"] for r in rows) and objective.holds(values[objective.key]),
    }

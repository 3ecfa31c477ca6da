"""The report's section on the arm's design: what the design loop found, every constraint the
arm was designed to, evaluated on this run (least relative margin first), and the one that
binds with the designers' reason, from ``summary.json``'s ``arm_design``
(:func:`pipeline.stage_artifacts.arm_design.design_summary`)."""

from __future__ import annotations

from stages.report.page import Section, Table


def _value(x: float) -> str:
    return f"{x:.4g}"


def arm_design_section(d: dict) -> Section:
    """The section of the ``arm_design`` block ``d``."""
    rows = [
        [
            r["constraint"],
            _value(r["value"]),
            "-" if r["relative_margin"] is None else f"{r['relative_margin']:+.3f}",
            "yes" if r["met"] else "NO",
        ]
        for r in d["constraints"]
    ]
    if d["binding_as_recorded"]:
        binds = f"The constraint that binds is {d['binding']}: {d['why']}"
    else:
        binds = (
            f"In this run the constraint that binds is {d['binding']}, not the design record's "
            f"{d['recorded_binding']}: the record's reason does not hold for these results."
        )
    o = d["objective"]
    word = "Every design constraint is met" if d["passed"] else "A design constraint is NOT met"
    word += f" (the objective {o['bound']}: {_value(o['value'])}{'' if o['met'] else ', NOT met'})."
    return Section(
        "arm-design",
        "The arm's design",
        answer=f"{word} {binds}",
        paragraphs=[
            f"What the design loop ({d['study']}) found: {d['found']}",
            "Each constraint is evaluated on this run's results through the design loop's own "
            "output keys (durability optimise --subject-to); the relative margin is "
            "ln(value / bound), positive inside the bound, the quantity the loop walks on; the "
            "least margin binds.",
        ],
        tables=[
            Table(
                ["constraint", "value in this run", "relative margin", "met"],
                rows,
                caption="the arm's design constraints on this run, least margin first",
                mono_columns=(0,),
            )
        ],
    )

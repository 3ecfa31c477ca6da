"""The design loop: minimise one output subject to a bound on another, over one design axis.

**Method: parallel bracketing of the constraint's boundary** (a multisection search; Kiefer
1953 for the sequential case), for a design variable on which the objective and the constrained
output both grow the same way (the arm's mass and its life both grow with a section size):

1. evaluate both ends of the axis's range (two cases in parallel);
2. if neither end meets the constraint, there is no feasible design in the range (reported);
   if the end with the smaller objective meets it, that end is the optimum;
3. otherwise the boundary lies between the last end that fails and the first that meets it:
   evaluate ``k`` evenly spaced interior points at once (``k`` = the number of workers, at
   least 2), keep the sub-interval between the last failing and the first feasible point;
   repeat until it is shorter than the tolerance (``[optimise] tolerance`` of the study, in the
   axis's unit). The interval shrinks by ``k + 1`` per round.

The best design is the evaluated feasible case with the smallest objective (so a violated
monotonicity cannot return an infeasible design; it is reported if seen). Every evaluation is
a campaign case, a full chain from the regenerated mesh, run as Dask tasks; evaluations already
in the store (a rerun, or another study's identical case) are not recomputed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from models.errors import InputError
from pipeline.campaign.constraint import Constraint
from pipeline.campaign.study import Study


@dataclass
class Evaluation:
    case: str
    x: float  # the axis value (the axis's unit)
    objective: float
    constrained: float
    feasible: bool
    folder: str = ""


@dataclass
class Search:
    """State of the bracketing search; ``evaluate(points) -> [Evaluation]`` is the caller's."""

    lo: float
    hi: float
    tolerance: float
    per_round: int
    evaluations: list[Evaluation] = field(default_factory=list)
    rounds: int = 0
    notes: list[str] = field(default_factory=list)

    def best(self) -> Evaluation | None:
        ok = [e for e in self.evaluations if e.feasible and math.isfinite(e.objective)]
        return min(ok, key=lambda e: e.objective) if ok else None


def optimise_axis(
    evaluate, lo: float, hi: float, tolerance: float, per_round: int, max_rounds: int = 12
) -> Search:
    """Run the search (see the module docstring); ``evaluate(list of x) -> list[Evaluation]``."""
    s = Search(lo, hi, tolerance, max(2, per_round))
    ends = evaluate([lo, hi])
    s.evaluations += ends
    s.rounds = 1
    a, b = ends
    if not a.feasible and not b.feasible:
        s.notes.append("no end of the range meets the constraint: no feasible design in it")
        return s
    cheap, dear = (a, b) if a.objective <= b.objective else (b, a)
    if cheap.feasible:
        s.notes.append(
            "the end with the smaller objective meets the constraint: it is the "
            "optimum (no trade-off in this range)"
        )
        return s
    fail, ok = cheap.x, dear.x  # the boundary lies between them
    while abs(ok - fail) > tolerance and s.rounds < max_rounds:
        xs = list(np.linspace(fail, ok, s.per_round + 2)[1:-1])
        evs = evaluate(xs)
        s.evaluations += evs
        s.rounds += 1
        # along the direction fail -> ok: the last failing point and the first feasible one
        seq = [(fail, False)] + [(e.x, e.feasible) for e in evs] + [(ok, True)]
        flips = sum(1 for (_, f1), (_, f2) in zip(seq, seq[1:]) if f1 and not f2)
        if flips:
            s.notes.append(
                f"round {s.rounds}: the constraint is not monotone along the axis "
                "(a feasible point before a failing one); the bracket keeps the "
                "boundary nearest the cheaper end"
            )
        first_ok = next(i for i, (_, f) in enumerate(seq) if f)
        fail, ok = seq[first_ok - 1][0], seq[first_ok][0]
    if abs(ok - fail) > tolerance:
        s.notes.append(
            f"stopped after {s.rounds} rounds, bracket {abs(ok - fail):g} wider "
            f"than the tolerance {tolerance:g}"
        )
    return s


def check_study(study: Study, objective: str, constraint: Constraint) -> tuple[float, float, float]:
    """The study is fit for the search: one axis with a range, the objective and the
    constrained output among its outputs; returns (lo, hi, tolerance)."""
    if len(study.axes) != 1:
        raise InputError(
            study.file,
            "axes",
            "exactly one design axis (the bracketing search is one-dimensional)",
            [a.name for a in study.axes],
        )
    axis = study.axes[0]
    for field_name, key in (("--minimise", objective), ("--subject-to", constraint.key)):
        if key not in study.outputs:
            raise InputError(
                study.file,
                "outputs.keys",
                f"the {field_name} output {key!r} among the study's outputs",
                study.outputs,
            )
    lo, hi = axis.bounds
    opt = study.optimise or {}
    tol = opt.get("tolerance")
    if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not tol > 0:
        raise InputError(
            study.file,
            "optimise.tolerance",
            f"a positive number (the design axis's resolution, in {axis.unit})",
            tol,
        )
    return lo, hi, float(tol)

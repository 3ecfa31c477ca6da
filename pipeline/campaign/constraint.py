"""The optimiser's constraint: ``'<output key> <op> <number>'``, parsed by a small grammar.

``fvm.life_km >= 300000``: an output key (letters, digits, ``_ - .``), one of ``>= <= > <``, a
decimal number (``3e5`` allowed). Nothing else is accepted, nothing is evaluated: the text of a
command line never reaches ``eval``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from models.runtime.errors import InputError

_GRAMMAR = re.compile(
    r"\s*([A-Za-z_][A-Za-z0-9_.\-]*)\s*(>=|<=|>|<)\s*"
    r"([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*"
)


@dataclass(frozen=True)
class Constraint:
    key: str
    op: str
    bound: float

    def holds(self, value: float) -> bool:
        """Whether ``value`` satisfies it (NaN never does; an infinite life exceeds any bound)."""
        if math.isnan(value):
            return False
        return {
            ">=": value >= self.bound,
            "<=": value <= self.bound,
            ">": value > self.bound,
            "<": value < self.bound,
        }[self.op]

    def margin(self, value: float) -> float:
        """How far inside (positive) or outside (negative) the bound ``value`` lies."""
        return value - self.bound if self.op in (">=", ">") else self.bound - value

    def __str__(self) -> str:
        return f"{self.key} {self.op} {self.bound:g}"


def parse_constraint(text: str, field: str = "--subject-to") -> Constraint:
    """``'fvm.life_km >= 300000'`` -> Constraint; anything else: InputError (exit 2)."""
    m = _GRAMMAR.fullmatch(text)
    if m is None:
        raise InputError(
            None, field, "'<output key> >=|<=|>|< <number>', e.g. 'fvm.life_km >= 300000'", text
        )
    bound = float(m.group(3))
    if not math.isfinite(bound):
        raise InputError(None, field, "a finite bound", text)
    return Constraint(m.group(1), m.group(2), bound)

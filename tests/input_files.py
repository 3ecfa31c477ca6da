"""Small valid input files of the tests' own, shared by several test files and the benchmarks.

- ``STEP_EVENT``: a road event (a 12 mm step driven over at 1 m/s for 4 s, point tyre), whose
  lines the bad-input catalogue edits one at a time and the fuzzer mutates (the shipped events
  change with their studies).
- ``saloon_study_text``: a campaign study on the saloon (its simulations are cheap) over the
  damper level and the pothole depth; ``saloon_four_cases``: its four-case grid.

The tests reach them through tests/conftest.py's fixtures or import them (pytest puts tests/ on
the path); a benchmark, a script run from benchmarks/, loads this file with ``runpy``.
"""

from __future__ import annotations

import json

STEP_EVENT = """description = "a 12 mm step"
[profile]
kind = "step"
height = { value = 12, unit = "mm", source = "test" }
position = { value = 0.5, unit = "m", source = "test" }
length = { value = 5, unit = "m", source = "test" }
spacing = { value = 1, unit = "mm", source = "test" }
[traverse]
speed = { value = 1, unit = "m/s", source = "test" }
duration = { value = 4, unit = "s", source = "test" }
tyre = "point"
"""

# the saloon's damping in both vehicle models, scaled together by the damper axis
SALOON_DAMPERS = [
    "qvm.suspension_damping",
    "fvm.front.suspension_damping",
    "fvm.rear.suspension_damping",
]


def saloon_study_text(
    description: str,
    *,
    kerb: float,
    pothole: float,
    outputs: list[str],
    damper: str = "values = [0.8, 1.2]",
    depth: str = "values = [40, 50]",
    design: str = "",
    optimise: str = "",
) -> str:
    """A study on the saloon's run (studies/runs/saloon.toml): the damper axis (a factor on
    every damping of both models) and the pothole's depth axis (mm), each given by its samples'
    line (``values = [...]`` or ``range = [lo, hi]``); the kerb and the pothole driven for
    ``kerb`` and ``pothole`` seconds; ``outputs`` the results' keys. ``design`` (a ``[design]``
    table) stands before the axes, ``optimise`` (an ``[optimise]`` table) at the end."""
    return f"""description = "{description}"
run = "studies/runs/saloon.toml"
{design}[axes.damper]
file = "vehicle"
key = {json.dumps(SALOON_DAMPERS)}
scale = true
{damper}
unit = "1"
[axes.depth]
file = "events/pothole"
key = "profile.depth"
{depth}
unit = "mm"
[fixed.kerb]
file = "events/kerb"
key = "traverse.duration"
value = {kerb}
unit = "s"
[fixed.pothole]
file = "events/pothole"
key = "traverse.duration"
value = {pothole}
unit = "s"
[outputs]
keys = {json.dumps(outputs)}
{optimise}"""


def saloon_four_cases(kerb: float = 1.0, pothole: float = 1.5) -> str:
    """The four-case grid (damper 0.8 and 1.2 x pothole 40 and 50 mm, simulations only) with
    the body's and the tyre's peaks as outputs; events ``kerb`` and ``pothole`` s long."""
    return saloon_study_text(
        "saloon: damper level x pothole depth (simulations only)",
        kerb=kerb,
        pothole=pothole,
        outputs=[
            "sim.qvm.kerb.rr.body_z.max",
            "sim.fvm.pothole.rr.body_z.min",
            "sim.fvm.kerb.rr.tyre_force.max",
        ],
    )

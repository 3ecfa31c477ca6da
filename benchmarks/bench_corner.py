"""Benchmark: the MPV FVM (the realistic corner of models/mpv.toml: radial-spring tyre, rubber
bushings, tabulated damper and stops) with the flexible lower arm over the 12 mm kerb at 40 km/h,
2 s at 1 ms output.

Prints the wall time of the dynamic solve against the 2 s of simulated time (real-time factor,
aim < 1), the same run with the rigid arm (the peer in the same run), the share of the solve spent
in the Python user functions (tyre fan, damper, stops, road; measured with cProfile, which
inflates Python time a little, so the share is an upper bound). Exudyn's two-thread option
(``parallel.numberOfThreads = 2``) is left out: on this shared 2-core machine it did not finish
the 2 s in 10 minutes. Uses the shipped arm's flex artifact (built first if missing or stale).
"""

from __future__ import annotations

import cProfile
import os
import pstats
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.chdir(ROOT)

from models.corner import DoubleWishboneCorner  # noqa: E402
from models.corner_layout import RIGID_PARTS  # noqa: E402
from models.mpv_vehicle import build  # noqa: E402
from models.params import Params  # noqa: E402
from models.progress import set_quiet  # noqa: E402
from models.road import STATIONS, Event, RoadGate, station_roads  # noqa: E402
from models.solve import settings  # noqa: E402
from pipeline.artifacts import read_npz  # noqa: E402
from pipeline.plan import Artifacts, default_plan, load_run  # noqa: E402
from pipeline.runner import execute, steps_for  # noqa: E402
from stages.simulate.corner import arm_model, profile_road, rigid_parts  # noqa: E402

DURATION, STEP = 2.0, 1e-3
USER_FUNCTIONS = (
    "tyre",
    "bump_fn",
    "damper_fn",
    "rebound_fn",
    "force",
    "z",
    "rate",
    "tyre_force",
    "__call__",
)


def model(vehicle, arm, flex, parts):
    corner = DoubleWishboneCorner.from_params(
        vehicle, rigid_parts(vehicle, parts), arm_model(vehicle, arm, flex)
    )
    gate = RoadGate()
    kerb = Event.load("kerb")
    roads = station_roads(kerb, STATIONS, "fr", 0.325, 2.85, gate)
    tyre_road = profile_road(kerb, "fr", gate) if corner.rates.tyre.model != "point" else None
    m = build(vehicle, "fvm", corner, roads, gate, tyre_road)
    m.mbs.Assemble()
    s = settings(STEP, DURATION)
    m.mbs.SolveStatic(s, updateInitialValues=True)
    gate.open = True
    return m, s


def solve(arm, flex, parts, vehicle, profile=False):
    m, s = model(vehicle, arm, flex, parts)
    prof = cProfile.Profile() if profile else None
    t0 = time.perf_counter()
    if prof:
        prof.enable()
    m.mbs.SolveDynamic(s)
    if prof:
        prof.disable()
    wall = time.perf_counter() - t0
    share = None
    if prof:
        st = pstats.Stats(prof)
        python = sum(
            v[2]
            for k, v in st.stats.items()
            if k[2] in USER_FUNCTIONS
            and k[0].endswith(("corner.py", "road.py", "tyre.py", "corner_rates.py"))
        )
        share = python / wall
    return wall, share


def corner_artifacts(build: Path = ROOT / "build") -> tuple[Path, dict[str, Path]]:
    """The default run's flex and rigid-part artifacts, brought up to date by the plan's steps."""
    run = load_run()
    a = Artifacts(build, run)
    parts = {p: a.part_mesh(p) for p in RIGID_PARTS}
    execute(steps_for(default_plan(run, build), [a.flex, *parts.values()]))
    return a.flex, parts


def main() -> int:
    set_quiet(True)
    vehicle = Params.load(ROOT / "models" / "mpv.toml")
    flex_path, part_paths = corner_artifacts()
    flex = read_npz(flex_path)
    parts = {n: read_npz(p) for n, p in part_paths.items()}
    n_modes = flex["mode_basis"].shape[1]
    flexible, _ = solve("flexible", flex, parts, vehicle)
    print(
        f"FVM, flexible arm ({len(flex['nodes'])} nodes, {n_modes} modes), kerb 12 mm, "
        f"{DURATION:g} s at {STEP * 1e3:g} ms: dynamic solve {flexible:.2f} s "
        f"= {flexible / DURATION:.2f} x real time (aim < 1)",
        flush=True,
    )
    rigid, _ = solve("rigid", flex, parts, vehicle)
    print(
        f"  rigid arm, same run: {rigid:.2f} s (the flexible arm costs {flexible / rigid:.1f}x)",
        flush=True,
    )
    profiled, share = solve("flexible", flex, parts, vehicle, profile=True)
    print(
        f"  Python user functions (cProfile, {profiled:.2f} s profiled): {100 * share:.1f} % "
        f"of the solve; Exudyn's solver the rest, {100 * (1 - share):.1f} %",
        flush=True,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

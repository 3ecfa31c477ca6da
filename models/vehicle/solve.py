"""Static equilibrium under gravity, then the event: the one way every vehicle model is solved.

Exudyn facts this relies on (docs/exudyn-notes.md): sensors store every 10 ms unless told
otherwise, so the write period is set to the solver step; ``SolveStatic`` needs
``updateInitialValues=True`` or the dynamic run restarts from the undeformed state; and
time-dependent user functions run during the static solve (at t = 1 s), so the road is gated shut
until the static solve is done.
"""

from __future__ import annotations

import time as wallclock
from dataclasses import dataclass
from typing import Callable

import exudyn as exu
import numpy as np

from models.road.events import RoadGate, StationRoad
from models.runtime.progress import bar
from models.vehicle.elements import StationSensors, station_channels

# Newton's method of the implicit solver. Exudyn's default relative tolerance 1e-8 (of the
# residual of the step's first guess, about 1.1e4 N here, the weights) takes 4 modified-Newton
# iterations a step after the kerb on a Jacobian kept since before it; 1e-6 with a fresh Jacobian
# after 2 iterations that do not converge takes 2.3 a step (MPV FVM, flexible arm, 12 mm kerb,
# 2 s at 1 ms: 3.08 -> 2.30 iterations, 16 -> 19 Jacobians, 22 % less CPU). Every channel stays
# within 1.2e-4 of its range of the 1e-8 solution (the ball joint's lateral force, 0.08 N of
# 697 N; the damper, bushing and tyre forces within 2e-5), about 100x below the step's own
# discretisation error (a 2 ms step moves the damper force by 3.2 %, so 1 ms is about 1 % off).
# Alone, 1e-6 is slower (4.35 iterations a step): fewer slow steps trigger the Jacobian update,
# so the stale Jacobian lives longer; the update after 2 iterations is what makes it pay.
NEWTON_RELATIVE_TOLERANCE = 1e-6
NEWTON_ITERATIONS_PER_JACOBIAN = 2
# The full vehicle (152 ODE2 + 70 algebraic coordinates with the flexible arm, the four slip
# tyres' Python functions numerically differentiated) is a large model: its Jacobian costs about
# 10 Newton iterations (Belgian block: 3.5 ms against 0.35 ms), so it factorises it with Eigen's
# sparse LU (same iterations and Jacobians as the dense LU, the same channels; 2.49 -> 2.06 s a
# simulated second) and keeps it for up to FULL_VEHICLE_ITERATIONS_PER_JACOBIAN iterations
# (1.93 -> 1.51 s a second; 180 -> 47 Jacobians, 2.8 -> 4.7 iterations a step). Against the
# 1e-8 solution every channel stays within 8.6e-5 of its range (the arm's within 3.2e-5; the
# 2-iteration policy: 1.2e-4 and 9.7e-5); the 0.6 g circle, 5 s: 1.0e-4 (arm 4.2e-5; 2
# iterations 1.7e-4), 10.7 -> 7.7 s. Measured 2026-12-24, flexible arm, 2 cores shared;
# docs/benchmarks.md. With the arm's 23-column basis on its few-point markers the Jacobian
# costs less and 5 beats 6: Belgian block 1 s, 4058 iterations and 63 Jacobians against 4655
# and 47 (4: 3832 and 88), best CPU 0.93 s against 1.12 s (4: 0.99 s; six runs each,
# interleaved, load 2.5-3, 24 Dec 22:25 UTC). The small models (QVM, the corner on its rig)
# keep the above.
# Exudyn's Newton starts every step from zero accelerations and zero Lagrange multipliers
# (CSolverBase::Newton, CSolverImplicitSecondOrderTimeInt::ComputeNewtonUpdate), so the "relative"
# tolerance is relative to about 2.2e4 N on the full vehicle whatever the step does: 1e-6 asks
# 0.022 N of residual, 1e-5 0.22 N. A Newton tolerance is meant to sit well below the step's own
# local error (Hairer & Wanner, Solving ODEs II, 2nd ed., Springer 1996, sec. IV.8: kappa = 1e-2
# to 1e-1 of it): measured 2026-12-25, 1e-5 with a Jacobian kept for 4 iterations against 1e-6
# with 5 moves the arm's surface von Mises by at most 1.8e-4 of its peak node's range (Belgian
# block 1 s, pothole-braking 3 s, cornering 5 s) and its damage (S-N slope 5) at the ten nodes of
# largest range by 4e-5; every channel's peak by at most 0.2 % (the arm's normal-mode coordinates;
# the others 0.04 %), while halving the step (0.5 ms against 1 ms, Belgian block) moves that von
# Mises by 2.4e-2 of range, its damage by 0.5 %, and the modal coordinates by up to half their
# range. Newton iterations a simulated second 4058 -> 3295 (Belgian block), 12 610 -> 10 103
# (pothole-braking 3 s), 23 341 -> 19 553 (cornering 5 s); Jacobians 63 -> 59, 54 -> 44, 232 -> 197
# (3, 5, 6 iterations a Jacobian at 1e-5: 85, 41, 35 Jacobians and 3030, 3856, 4016 iterations on
# the Belgian block, each more instructions than 4). docs/benchmarks.md.
FULL_VEHICLE_NEWTON_RELATIVE_TOLERANCE = 1e-5
FULL_VEHICLE_ITERATIONS_PER_JACOBIAN = 4


def solver_provenance() -> dict[str, object]:
    """What decides the numbers beyond the model and the step, for the artifact's provenance:
    Exudyn's compiled module (:mod:`models.runtime.exudyn_module`), the integrator and Newton's
    settings."""
    from models.runtime.exudyn_module import compiled_module

    return {
        "exudyn_module": compiled_module(),
        "integrator": "generalized-alpha",
        "spectral_radius": exu.SimulationSettings().timeIntegration.generalizedAlpha.spectralRadius,
        "newton_relative_tolerance": NEWTON_RELATIVE_TOLERANCE,
        "newton_iterations_per_jacobian": NEWTON_ITERATIONS_PER_JACOBIAN,
        "full_vehicle_linear_solver": "EigenSparse",
        "full_vehicle_newton_relative_tolerance": FULL_VEHICLE_NEWTON_RELATIVE_TOLERANCE,
        "full_vehicle_iterations_per_jacobian": FULL_VEHICLE_ITERATIONS_PER_JACOBIAN,
    }


@dataclass(frozen=True)
class Solution:
    time: np.ndarray  # s, uniform, 0 = static equilibrium
    static_seconds: float  # wall-clock time of the static solve
    dynamic_seconds: float  # wall-clock time of the dynamic solve
    # the process's CPU time (user + system, all threads) of the dynamic solve: on a shared
    # machine the figure a core gives, whatever else runs beside it
    dynamic_cpu_seconds: float = float("nan")


def settings(step: float, duration: float, large: bool = False) -> exu.SimulationSettings:
    """Generalized-alpha (Exudyn's default, spectral radius 0.9) at a fixed ``step`` (s), Newton
    to :data:`NEWTON_RELATIVE_TOLERANCE`; ``large``: the full vehicle's policy (sparse LU,
    Newton to :data:`FULL_VEHICLE_NEWTON_RELATIVE_TOLERANCE`, a Jacobian kept for
    :data:`FULL_VEHICLE_ITERATIONS_PER_JACOBIAN` iterations)."""
    n = int(round(duration / step))
    if n < 1 or abs(n * step - duration) > 1e-9 * duration:
        raise ValueError(f"duration {duration} s is not a whole number of steps of {step} s")
    s = exu.SimulationSettings()
    s.solution.file.write = False
    s.solution.sensors.writePeriod = step
    s.timeIntegration.endTime = duration
    s.timeIntegration.numberOfSteps = n
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.newton.relativeTolerance = (
        FULL_VEHICLE_NEWTON_RELATIVE_TOLERANCE if large else NEWTON_RELATIVE_TOLERANCE
    )
    s.timeIntegration.newton.maxModifiedNewtonIterations = (
        FULL_VEHICLE_ITERATIONS_PER_JACOBIAN if large else NEWTON_ITERATIONS_PER_JACOBIAN
    )
    s.staticSolver.verboseMode = 0
    if large:
        s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.show.computationTime = False
    s.show.statistics = False
    return s


def equilibrium_then_event(
    mbs: exu.MainSystem,
    gate: RoadGate,
    step: float,
    duration: float,
    label: str = "simulate",
    pre_step: Callable[[float], None] | None = None,
    large: bool = False,
    after_static: Callable[[], None] | None = None,
) -> Solution:
    """Assemble, find the static equilibrium on level road, then run the event from it;
    ``pre_step(t)`` runs before each step of the event (the driver), t (s) the step's start;
    ``large`` as :func:`settings`; ``after_static()`` runs between the two solves."""
    s = settings(step, duration, large)
    mbs.Assemble()
    gate.open = False
    t0 = wallclock.perf_counter()
    mbs.SolveStatic(s, updateInitialValues=True)
    t1 = wallclock.perf_counter()
    if after_static is not None:
        after_static()
    gate.open = True
    n = s.timeIntegration.numberOfSteps
    with bar(total=n, desc=label, unit="step") as progress:
        every = max(n // 100, 1)
        count = [0]

        def tick(mbs, t):
            count[0] += 1
            if count[0] % every == 0:
                progress.update(every)
            return True

        def driven_tick(mbs, t):
            pre_step(t)
            return tick(mbs, t)

        if pre_step is not None:
            mbs.SetPreStepUserFunction(driven_tick)
        elif not progress.disable:  # a Python call every step, for the bar only
            mbs.SetPreStepUserFunction(tick)
        c1 = wallclock.process_time()
        mbs.SolveDynamic(s)
        c2 = wallclock.process_time()
    t2 = wallclock.perf_counter()
    return Solution(
        time=np.arange(n + 1) * step,
        static_seconds=t1 - t0,
        dynamic_seconds=t2 - t1,
        dynamic_cpu_seconds=c2 - c1,
    )


@dataclass
class BuiltModel:
    """An assembled-to-be Exudyn model with its road gate, roads and station sensors."""

    system: exu.SystemContainer
    mbs: exu.MainSystem
    gate: RoadGate
    roads: dict[str, StationRoad]
    stations: dict[str, StationSensors]


def run(
    model: BuiltModel, step: float, duration: float, label: str = "simulate"
) -> tuple[dict[str, np.ndarray], Solution]:
    """Solve ``model`` (static, then the event) and return its contract channels."""
    sol = equilibrium_then_event(model.mbs, model.gate, step, duration, label)
    recorded = np.asarray(model.mbs.GetSensorStoredData(next(iter(model.stations.values())).wheel))
    if len(recorded) != len(sol.time) or not np.allclose(
        recorded[:, 0], sol.time, atol=step * 1e-6
    ):
        raise RuntimeError(f"sensors recorded {len(recorded)} rows, expected {len(sol.time)}")
    channels: dict[str, np.ndarray] = {"time": sol.time}
    for c, sensors in model.stations.items():
        channels.update(station_channels(model.mbs, sensors, c, model.roads[c], sol.time))
    return channels, sol

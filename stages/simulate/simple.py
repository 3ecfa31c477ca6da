"""The saloon's simple linear models (study 1): the 2-DoF QVM and the 7-DoF FVM."""

from __future__ import annotations

import numpy as np

from models.config.params import Params
from models.road.events import STATIONS, Event, RoadGate, station_roads
from models.runtime.errors import InputError
from models.vehicle.fvm import build_fvm, wheelbase
from models.vehicle.qvm import build_qvm, qvm_station
from models.vehicle.solve import run, solver_provenance
from stages.simulate.registry import SIMULATORS

BUILDERS = {"qvm": build_qvm, "fvm": build_fvm}


def load_case_settings(
    vehicle: Params, event: Event, station: str | None, duration: float | None, step: float | None
) -> tuple[str, float, float]:
    """Station, duration and step of a run, checked; defaults from the files."""
    station = station or vehicle.text("event_station", choices=STATIONS)
    if station not in STATIONS + ("all",):
        raise InputError(None, "--station", f"one of {', '.join(STATIONS)}, all", station)
    duration = event.duration if duration is None else duration
    step = vehicle.quantity("solver.step", "s", positive=True) if step is None else step
    if not step > 0:
        raise InputError(None, "--step", "a positive time step in s", step)
    n = round(duration / step) if duration > 0 else 0
    if n < 1 or abs(n * step - duration) > 1e-9 * duration:
        raise InputError(
            None, "--duration", f"a positive whole number of steps of {step:g} s", duration
        )
    return station, duration, step


@SIMULATORS.register("simple")
def simulate_simple(
    vehicle: Params,
    model: str,
    event: Event,
    *,
    station: str | None = None,
    duration: float | None = None,
    step: float | None = None,
    info: dict | None = None,
) -> dict[str, np.ndarray]:
    if model not in BUILDERS:
        raise InputError(vehicle.file, "--model", f"one of {', '.join(BUILDERS)}", model)
    station, duration, step = load_case_settings(vehicle, event, station, duration, step)
    stations = STATIONS if model == "fvm" else (qvm_station(vehicle),)
    if station != "all" and station not in stations:
        raise InputError(
            vehicle.file,
            "--station",
            f"a station of the {model} ({', '.join(stations)}) or all",
            station,
        )
    gate = RoadGate()
    roads = station_roads(
        event,
        stations,
        station,
        vehicle.quantity("tyre.rolling_radius", "m", positive=True),
        wheelbase(vehicle),
        gate,
    )
    built = BUILDERS[model](vehicle, roads, gate)
    channels, solution = run(built, step, duration, label=f"{model} {event.name}")
    if info is not None:
        info.update(
            station=station,
            step=step,
            duration=duration,
            steps=len(solution.time) - 1,
            static_seconds=solution.static_seconds,
            dynamic_seconds=solution.dynamic_seconds,
            solver=solver_provenance(),
        )
    return channels

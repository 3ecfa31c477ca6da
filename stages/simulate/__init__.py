"""Simulate one load case (vehicle, model, event, station): the contract channels.

One entry, :func:`simulate`, dispatches on the vehicle file's ``kind``. Each kind's module
registers its simulator in :data:`stages.simulate.registry.SIMULATORS` (never importing this
package) and is imported at the end of this file (one line per kind): ``simple`` is the saloon's
QVM/FVM (study 1), ``corner`` the MPV's detailed corner (study 2). What every kind shares (the
load case's station, duration and step, the cap on solver steps, the solve's report) is
:mod:`.load_case`.

May import: models; not pipeline or another stage.
"""

from __future__ import annotations

import numpy as np

from models.config.params import Params
from models.road.events import Event
from stages.simulate.registry import SIMULATORS, Simulator  # noqa: F401


def simulate(vehicle: Params, model: str, event: Event, **options: object) -> dict[str, np.ndarray]:
    """Channels of ``model`` of ``vehicle`` driven over ``event`` (keys: docs/design.md, simulation channels).

    Common options: ``station`` (where the event is applied, or ``"all"``; default the vehicle
    file's ``event_station``), ``duration`` and ``step`` (s; defaults from the event and the
    vehicle file), ``info`` (a dict the simulator fills with solve times and settings).
    """
    kind = vehicle.text("kind", choices=tuple(sorted(SIMULATORS)))
    return SIMULATORS[kind](vehicle, model, event, **options)


from stages.simulate import (  # noqa: E402  (registration imports, after the registry)
    corner,  # noqa: F401  (kind "corner")
    simple,  # noqa: F401  (kind "simple")
)

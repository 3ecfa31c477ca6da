"""The simulators by vehicle kind: each kind's module registers its simulator here.

Apart from the package's ``__init__`` (which imports the kinds' modules so that they register),
so that a kind's module never imports the package that imports it.
"""

from __future__ import annotations

from typing import Callable, Protocol

import numpy as np

from models.config.params import Params
from models.road.events import Event


class Simulator(Protocol):
    def __call__(
        self, vehicle: Params, model: str, event: Event, **options: object
    ) -> dict[str, np.ndarray]: ...


SIMULATORS: dict[str, Simulator] = {}


def simulator(kind: str) -> Callable[[Simulator], Simulator]:
    """Register the simulator of vehicle files whose ``kind`` is ``kind``."""

    def register(fn: Simulator) -> Simulator:
        SIMULATORS[kind] = fn
        return fn

    return register

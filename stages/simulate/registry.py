"""The simulators by vehicle kind: each kind's module registers its simulator here, with
``@SIMULATORS.register(kind)``.

Apart from the package's ``__init__`` (which imports the kinds' modules so that they register),
so that a kind's module never imports the package that imports it.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from models.config.params import Params
from models.road.events import Event
from models.runtime.registry import Registry


class Simulator(Protocol):
    def __call__(
        self, vehicle: Params, model: str, event: Event, **options: object
    ) -> dict[str, np.ndarray]: ...


# a vehicle file's ``kind`` -> the simulator of its load cases
SIMULATORS: Registry[Simulator] = Registry()

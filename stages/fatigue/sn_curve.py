"""S-N (Woehler) curve in stress AMPLITUDE against cycles to failure, with a knee.

Above the knee (amplitude >= S_D) Basquin's law: N = N_D (S_a / S_D)^(-k). Below it the second
slope ``k2`` depends on the Miner variant (Haibach, "Betriebsfestigkeit", 3rd ed. 2006, 6.2):

- ``elementary`` (Miner elementary): the Basquin line continues, k2 = k;
- ``original`` (Miner original, Palmgren-Miner with an endurance limit): no damage below the
  knee, k2 = infinity;
- ``haibach`` (Miner modified after Haibach): k2 = 2 k - 1.

Amplitudes in Pa, cycles dimensionless. The component's knee amplitude is the material's times
the surface and size factors (the factors scale strength, so N_D stays and S_D moves).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MINER_VARIANTS = ("elementary", "original", "haibach")


def second_slope(k: float, miner: str) -> float:
    """The slope below the knee for a Miner variant (``inf`` = no damage below the knee)."""
    if miner == "elementary":
        return k
    if miner == "original":
        return np.inf
    if miner == "haibach":
        return 2.0 * k - 1.0
    raise ValueError(f"Miner variant must be one of {MINER_VARIANTS}, got {miner!r}")


@dataclass(frozen=True)
class SNCurve:
    """N(S_a) = N_D (S_a / S_D)^(-k) above the knee, ^(-k2) below; S_a, S_D amplitudes in Pa."""

    k: float  # Basquin slope above the knee
    k2: float  # slope below the knee (np.inf: no damage below S_D)
    knee_cycles: float  # N_D
    knee_amplitude: float  # S_D, Pa (amplitude)

    def damage_per_cycle(self, amplitude: np.ndarray) -> np.ndarray:
        """1 / N(S_a): 0 where the curve gives no damage, inf for an infinite amplitude."""
        s = np.asarray(amplitude, dtype=float) / self.knee_amplitude
        with np.errstate(over="ignore", invalid="ignore"):
            above = s**self.k / self.knee_cycles
            below = s**self.k2 / self.knee_cycles if np.isfinite(self.k2) else np.zeros_like(s)
        return np.where(s >= 1.0, above, np.where(s > 0.0, below, 0.0))

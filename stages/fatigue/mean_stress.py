"""Mean-stress corrections: the fully reversed (R = -1) amplitude equivalent to a cycle.

Every method maps (amplitude S_a, mean S_m), both in Pa, to S_a,eq, the amplitude at mean 0 that
does the same damage on the material's R = -1 S-N curve. An S_a,eq of ``inf`` means the cycle
exceeds the static strength the method uses (damage infinite, life 0).

- ``none``: S_a,eq = S_a.
- ``goodman`` (Goodman 1899): S_a,eq = S_a / (1 - S_m / R_m).
- ``gerber`` (Gerber 1874): S_a,eq = S_a / (1 - (S_m / R_m)^2).
- ``soderberg`` (Soderberg 1939): S_a,eq = S_a / (1 - S_m / R_e).
  For these three a compressive mean (S_m < 0) gets no credit: S_a,eq = S_a, the usual
  conservative reading (Gerber's parabola would otherwise penalise compression).
- ``swt`` (Smith, Watson, Topper 1970): S_a,eq = sqrt(S_max S_a), S_max = S_m + S_a; no damage
  when S_max <= 0.
- ``fkm`` (FKM guideline "Analytical strength assessment", 6th ed. 2012, 4.4.2.2, mean stress
  factor with the mean-stress sensitivity M, overload case F2 "constant stress ratio"), by the
  stress ratio R = (S_m - S_a) / (S_m + S_a):
  R > 1 (S_m < -S_a): S_a,eq = S_a (1 - M);
  -inf <= R <= 0 (-S_a <= S_m <= S_a): S_a,eq = S_a + M S_m;
  0 < R < 0.5 (S_a < S_m < 3 S_a): S_a,eq = (1 + M) (S_a + M S_m / 3) / (1 + M / 3);
  R >= 0.5 (S_m >= 3 S_a): S_a,eq = 3 S_a (1 + M)^2 / (3 + M)  (continuous at every boundary).
"""

from __future__ import annotations

import numpy as np

MEAN_STRESS_METHODS = ("none", "goodman", "gerber", "soderberg", "swt", "fkm")


def equivalent_amplitude(
    amplitude: np.ndarray,
    mean: np.ndarray,
    method: str,
    *,
    ultimate: float,
    yield_strength: float,
    sensitivity: float,
) -> np.ndarray:
    """Fully reversed amplitude (Pa) equivalent to cycles of ``amplitude`` and ``mean`` (Pa).

    ``ultimate`` R_m and ``yield_strength`` R_e in Pa; ``sensitivity`` M (dimensionless, FKM).
    """
    sa = np.asarray(amplitude, dtype=float)
    sm = np.asarray(mean, dtype=float)
    if method == "none":
        return sa.copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        if method in ("goodman", "gerber", "soderberg"):
            strength = yield_strength if method == "soderberg" else ultimate
            ratio = np.maximum(sm, 0.0) / strength
            denom = 1.0 - (ratio**2 if method == "gerber" else ratio)
            return np.where(denom > 0.0, sa / denom, np.inf)
        if method == "swt":
            smax = sm + sa
            return np.where(smax > 0.0, np.sqrt(np.maximum(smax, 0.0) * sa), 0.0)
        if method == "fkm":
            m = sensitivity
            return np.select(
                [sm < -sa, sm <= sa, sm < 3.0 * sa],
                [sa * (1.0 - m), sa + m * sm, (1.0 + m) * (sa + m * sm / 3.0) / (1.0 + m / 3.0)],
                3.0 * sa * (1.0 + m) ** 2 / (3.0 + m),
            )
    raise ValueError(f"mean-stress method must be one of {MEAN_STRESS_METHODS}, got {method!r}")

"""The corner's tabulated laws (damper, bump and rebound stops) as floats and as the compiled
Exudyn symbolic user functions the solver runs, both against numpy's interpolation of the
vehicle file's tables (an independent evaluation of the same data)."""

from __future__ import annotations

import exudyn as exu
import numpy as np
import pytest
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from models.config.params import PACKAGE_DATA, Params
from models.vehicle.corner import SYMBOLIC
from models.vehicle.corner_rates import CornerRates, Table

RATES = CornerRates.from_params(Params.load(PACKAGE_DATA / "mpv.toml"))


def table_ref(t: Table, v: np.ndarray) -> np.ndarray:
    """np.interp inside the table, its end segments' slopes outside."""
    x, y = np.asarray(t.x), np.asarray(t.y)
    out = np.interp(v, x, y)
    lo, hi = v < x[0], v > x[-1]
    out[lo] = y[0] + (v[lo] - x[0]) * (y[1] - y[0]) / (x[1] - x[0])
    out[hi] = y[-1] + (v[hi] - x[-1]) * (y[-1] - y[-2]) / (x[-1] - x[-2])
    return out


def damper_ref(v):
    d = RATES.damper
    return np.where(v >= 0, table_ref(d.rebound, np.abs(v)), -table_ref(d.bump, np.abs(v)))


def stop_ref(stop, c, rate):
    f = table_ref(stop.elastic, np.maximum(c, 0.0)) + stop.damping * rate
    return np.where(c > 0, np.maximum(f, 0.0), 0.0)


RATES_GRID = np.linspace(-2.0, 2.0, 81)  # m/s, beyond the 1.5 m/s of the tables
DEFLECTIONS = np.linspace(-0.01, 0.045, 56)  # m, beyond the stops' 36 and 15 mm of data


def test_tables_as_floats_equal_numpy_interpolation():
    for t in (RATES.damper.rebound, RATES.damper.bump, RATES.bump_stop.elastic):
        v = np.linspace(-0.1, 2.0 * t.last, 301)
        got = np.array([t(float(x)) for x in v])
        assert np.abs(got - table_ref(t, v)).max() <= 1e-9 * np.abs(t.y).max()


def _symbolic(fn):
    """``fn`` with Exudyn's spring-damper signature as a compiled symbolic user function."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.CreateGround()
    mass = mbs.CreateMassPoint(referencePosition=[1.0, 0.0, 0.0], mass=1.0)
    obj = mbs.CreateSpringDamper(itemNumbers=[ground, mass], referenceLength=1.0)
    uf = CreateSymbolicUserFunction(mbs, fn, "springForceUserFunction", obj)
    return lambda dL, dL_t: uf.Evaluate(mbs, 0.0, 0, dL, dL_t, 0.0, 0.0, 0.0), (SC, mbs)


@pytest.mark.parametrize("law", ["damper", "bump_stop", "rebound_stop"])
def test_symbolic_user_functions_equal_the_tables(law):
    """The compiled expression of each law equals numpy's interpolation of its table over
    deflections and rates into and out of contact, beyond the tables' ends (1e-9 of the
    largest force)."""
    stop = getattr(RATES, law)
    if law == "damper":

        def fn(mbs, t, item, dL, dL_t, k, d, f0):
            return RATES.damper.force(dL_t, SYMBOLIC)

        ref = [(0.0, v, damper_ref(np.array([v]))[0]) for v in RATES_GRID]
    else:

        def fn(mbs, t, item, dL, dL_t, k, d, f0):
            return stop.force(dL, dL_t, SYMBOLIC)

        ref = [
            (c, v, stop_ref(stop, np.array([c]), np.array([v]))[0])
            for c in DEFLECTIONS
            for v in (-0.5, 0.0, 0.3)
        ]
    evaluate, _keep = _symbolic(fn)
    got = np.array([evaluate(c, v) for c, v, _ in ref])
    want = np.array([r for _, _, r in ref])
    assert np.abs(got - want).max() <= 1e-9 * np.abs(want).max()
    if law != "damper":
        assert np.all(got[[c <= 0 for c, _, _ in ref]] == 0.0)  # contact only, never tensile

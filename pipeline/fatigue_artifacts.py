"""The fatigue stage's artifacts of a run read back for what comes after it: the report and a
campaign's results both read one model's damage and summary here."""

from __future__ import annotations

from models.runtime.errors import InputError
from pipeline.artifacts import read_json, read_npz
from pipeline.plan import Artifacts
from stages.report.durability import ModelFatigue


def read_fatigue(a: Artifacts, model: str, events: tuple[str, ...]) -> ModelFatigue:
    """One model's fatigue artifacts of a run (damage per surface node, per event and pass, the
    critical node's cycle histogram, the summary JSON), every key checked present
    (:class:`InputError` naming the file and the key otherwise)."""
    path = a.damage(model)
    required = (
        "surface_nodes",
        "damage",
        "critical.histogram",
        "critical.histogram.range_edges",
        "critical.histogram.mean_edges",
        *(f"damage.{e}" for e in events),
        *(f"passes.{e}" for e in events),
    )
    arr = read_npz(path, required=required)
    summary = read_json(a.damage_summary(model))
    for key in ("damage", "life_km", "life_missions", "critical_node", "events"):
        if key not in summary:
            raise InputError(a.damage_summary(model), key, "this key of the fatigue summary")
    return ModelFatigue(
        summary=summary,
        surface_nodes=arr["surface_nodes"],
        damage=arr["damage"],
        damage_per_pass={e: arr[f"damage.{e}"] for e in events},
        passes={e: float(arr[f"passes.{e}"]) for e in events},
        histogram=arr["critical.histogram"],
        range_edges=arr["critical.histogram.range_edges"],
        mean_edges=arr["critical.histogram.mean_edges"],
    )

"""The report's data of one run (:class:`stages.report.durability.ReportData`): what the run file
says (description, vehicle, part, events, models) taken from the run; the durability report and
a campaign case's ``summary.json`` both start here."""

from __future__ import annotations

from typing import Any

from pipeline.plan import RunConfig
from stages.report.durability import ModelFatigue, ReportData


def run_report_data(
    run: RunConfig, mission: dict, fatigue: dict[str, ModelFatigue], **fields: Any
) -> ReportData:
    """The report's data of ``run``: its mission (name, description, distance_km), every
    model's ``fatigue`` by model name, and the other fields of :class:`ReportData` in
    ``fields`` (nodes, surface_triangles, loads, ...); the title is left to the page."""
    return ReportData(
        title="",
        description=run.description,
        vehicle=run.vehicle,
        part=run.part,
        events=list(run.events),
        models=list(run.models),
        mission=mission,
        fatigue=fatigue,
        **fields,
    )

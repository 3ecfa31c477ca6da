"""A campaign from its study file to ``results.csv``: cases, overlays, the graph, the run.

``build/campaigns/<name>/cases/<id>/`` (each case's input files, run file and artifacts, linked
from the store), ``build/store/<key>/`` (each distinct step's outputs, shared by every campaign
in the build folder), ``build/campaigns/<name>/results.csv``, ``campaign.json`` (counts and
wall time of this invocation) and ``index.html``.
"""
from __future__ import annotations

import logging
import os
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from models.errors import InputError
from models.progress import bar, say
from pipeline.campaign.execute import check_workers, run_dask, run_here
from pipeline.campaign.graph import Graph
from pipeline.campaign.overlay import write_case
from pipeline.campaign.results import case_outputs, write_results
from pipeline.campaign.study import Case, Study


@dataclass
class Outcome:
    rows: list[dict]
    meta: dict
    graph: Graph


def campaign_folder(build: Path, name: str) -> Path:
    return build / "campaigns" / name


def prepare(study: Study, build: Path, cases: list[Case] | None = None,
            folder: Path | None = None) -> Graph:
    """Write every case's inputs and plan its steps (nothing runs)."""
    folder = folder or campaign_folder(build, study.name)
    graph = Graph((build / "store").resolve())
    for case in (study.cases() if cases is None else cases):
        case_dir = (folder / "cases" / case.id).resolve()
        graph.add_case(case.id, case.values, write_case(study, case, case_dir), case_dir)
    graph.store_root.mkdir(parents=True, exist_ok=True)
    return graph


@contextmanager
def dask_client(scheduler: str | None, workers: int) -> Iterator[object]:
    """A client of the running scheduler at ``scheduler``, or of a LocalCluster of ``workers``
    single-threaded worker processes on 127.0.0.1 (closed on exit, Ctrl-C included)."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise InputError(None, "--scheduler", "the address of a running dask scheduler "
                             "(tcp://HOST:PORT)", f"{scheduler}: {exc}") from None
        try:
            yield client
        finally:
            client.close()
        return
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None, memory_limit=0,
                           silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def run_graph(graph: Graph, scheduler: str | None, workers: int, check_folder: Path,
              name: str) -> dict:
    """Run the graph's steps that are not done; returns the counts of this invocation."""
    keys = list(graph.tasks)
    todo = [graph.tasks[k].spec() for k in keys if not graph.is_done(k)]
    deps = {k: graph.tasks[k].deps for k in keys}
    case_keys = [set(k for _, k in c.steps) for c in graph.cases]
    pending = set(s["key"] for s in todo)
    cases_done = sum(1 for ks in case_keys if not ks & pending)
    ran = 0
    t0 = time.perf_counter()
    progress = bar(total=len(todo), desc=f"campaign {name}", unit="step")
    progress.set_postfix_str(f"cases {cases_done}/{len(case_keys)}")

    def on_done(result: dict) -> None:
        nonlocal ran, cases_done
        ran += bool(result["ran"])
        pending.discard(result["key"])
        cases_done = sum(1 for ks in case_keys if not ks & pending)
        progress.update(1)
        progress.set_postfix_str(f"cases {cases_done}/{len(case_keys)}")

    try:
        if not todo:
            pass
        elif scheduler is None and workers == 0:
            run_here(todo, deps, on_done)
        else:
            with dask_client(scheduler, workers) as client:
                n = check_workers(client, check_folder)
                say(f"campaign {name}: {len(todo)} of {len(keys)} steps to run on {n} "
                    f"worker{'s' if n != 1 else ''}")
                run_dask(client, todo, deps, on_done)
    finally:
        progress.close()
    return {"steps_total": len(keys), "steps_ran": ran, "steps_reused": len(keys) - ran,
            "steps_submitted": len(todo), "wall_seconds": time.perf_counter() - t0,
            "steps_by_command": _by_command(graph)}


def _by_command(graph: Graph) -> dict[str, int]:
    out: dict[str, int] = {}
    for t in graph.tasks.values():
        out[t.command] = out.get(t.command, 0) + 1
    return out


def collect(study: Study, graph: Graph) -> list[dict]:
    """Each case's row (its artifacts linked into its folder first)."""
    rows = []
    for plan in graph.cases:
        graph.link_case(plan)
        rows.append({"case": plan.case_id, "values": plan.values,
                     "outputs": case_outputs(plan, study.outputs),
                     "folder": os.path.relpath(plan.folder, plan.folder.parent.parent)})
    return rows


def run_campaign(study: Study, build: Path, scheduler: str | None = None,
                 workers: int | None = None) -> Outcome:
    """The whole campaign; a rerun runs only the steps that are not done."""
    if workers is None:
        workers = os.cpu_count() or 1
    folder = campaign_folder(build, study.name)
    graph = prepare(study, build)
    meta = run_graph(graph, scheduler, workers, graph.store_root, study.name)
    rows = collect(study, graph)
    meta |= {"study": str(study.file), "cases": len(rows),
             "scheduler": scheduler or ("this process" if workers == 0 else
                                        f"LocalCluster of {workers} workers")}
    write_results(study, rows, folder, meta)
    return Outcome(rows, meta, graph)

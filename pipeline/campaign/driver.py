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

from models.runtime.errors import InputError
from models.runtime.progress import bar, say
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
    results: Path  # the campaign's results.csv


def campaign_folder(build: Path, name: str) -> Path:
    return build / "campaigns" / name


def prepare(
    study: Study, build: Path, cases: list[Case] | None = None, folder: Path | None = None
) -> Graph:
    """Write every case's inputs and plan its steps (nothing runs)."""
    folder = folder or campaign_folder(build, study.name)
    graph = Graph((build / "store").resolve())
    for case in study.cases() if cases is None else cases:
        case_dir = (folder / "cases" / case.id).resolve()
        graph.add_case(case.id, case.values, write_case(study, case, case_dir), case_dir)
    graph.store_root.mkdir(parents=True, exist_ok=True)
    return graph


@contextmanager
def executor(scheduler: str | None, workers: int, store: Path) -> Iterator[object | None]:
    """A Dask client of the running scheduler at ``scheduler``, or of a LocalCluster of
    ``workers`` single-threaded worker processes on 127.0.0.1, every worker checked to see
    ``store``; None (this process) for ``workers == 0``. Closed on exit, Ctrl-C included."""
    if scheduler is None and workers == 0:
        yield None
        return
    from distributed import Client, LocalCluster

    cluster = None
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise InputError(
                None,
                "--scheduler",
                "the address of a running dask scheduler (tcp://HOST:PORT)",
                f"{scheduler}: {exc}",
            ) from None
    else:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            memory_limit=0,
            silence_logs=logging.ERROR,
        )
        client = Client(cluster)
    try:
        check_workers(client, store)
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_graph(graph: Graph, client: object | None, name: str) -> dict:
    """Run the graph's steps that are not done (on ``client``, or here for None); returns the
    counts of this invocation."""
    keys = list(graph.tasks)
    todo = [graph.tasks[k].spec() for k in keys if not graph.is_done(k)]
    deps = {k: graph.tasks[k].deps for k in keys}
    case_keys = [set(k for _, k in c.steps) for c in graph.cases]
    pending = set(s["key"] for s in todo)
    ran = 0
    t0 = time.perf_counter()
    progress = bar(total=len(todo), desc=f"campaign {name}", unit="step")

    def cases_line() -> str:
        return f"cases {sum(1 for ks in case_keys if not ks & pending)}/{len(case_keys)}"

    progress.set_postfix_str(cases_line())

    def on_done(result: dict) -> None:
        nonlocal ran
        ran += bool(result["ran"])
        pending.discard(result["key"])
        progress.update(1)
        progress.set_postfix_str(cases_line())

    try:
        if todo and client is None:
            run_here(todo, deps, on_done)
        elif todo:
            n = len(client.scheduler_info()["workers"])
            say(
                f"campaign {name}: {len(todo)} of {len(keys)} steps to run on {n} "
                f"worker{'s' if n != 1 else ''}"
            )
            run_dask(client, todo, deps, on_done)
    finally:
        progress.close()
    return {
        "steps_total": len(keys),
        "steps_ran": ran,
        "steps_reused": len(keys) - ran,
        "steps_submitted": len(todo),
        "wall_seconds": time.perf_counter() - t0,
        "steps_by_command": _by_command(graph),
    }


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
        rows.append(
            {
                "case": plan.case_id,
                "values": plan.values,
                "outputs": case_outputs(plan, study.outputs),
                "folder": os.path.relpath(plan.folder, plan.folder.parent.parent),
            }
        )
    return rows


def run_campaign(
    study: Study, build: Path, scheduler: str | None = None, workers: int | None = None
) -> Outcome:
    """The whole campaign; a rerun runs only the steps that are not done."""
    if workers is None:
        workers = os.cpu_count() or 1
    folder = campaign_folder(build, study.name)
    graph = prepare(study, build)
    if all(graph.is_done(k) for k in graph.tasks):  # nothing to run: no cluster
        scheduler, workers = None, 0
    with executor(scheduler, workers, graph.store_root) as client:
        meta = run_graph(graph, client, study.name)
    rows = collect(study, graph)
    meta |= {
        "study": str(study.file),
        "cases": len(rows),
        "scheduler": scheduler
        or ("this process" if workers == 0 else f"LocalCluster of {workers} workers"),
    }
    return Outcome(rows, meta, graph, write_results(study, rows, folder, meta))

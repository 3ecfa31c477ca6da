"""Run a campaign's tasks: on Dask (a LocalCluster of single-threaded worker processes, or a
running ``dask scheduler``) or in this process, only those not yet done.

A task is one plan step run by the CLI's own command code (:func:`run_step`), on whichever worker
Dask gives it; its outputs go to its store folder, atomically, and ``step.json`` last. Dask keys
are the step keys, so a task that a killed client left running, or that a lost worker had,
is the same task on a rerun; Dask retries a task whose worker died. Workers must see the build
folder at the same path (a shared file system): :func:`check_workers` refuses one that cannot.
"""

from __future__ import annotations

import os
import socket
import time
import uuid
from pathlib import Path
from typing import Callable

from models.runtime.errors import InputError
from pipeline.artifacts import write_json
from pipeline.campaign.graph import DONE, task_done

PROBE = ".campaign-probe"


class StepFailed(RuntimeError):
    """A step exited non-zero or raised (its message names the step and the cause)."""


class StepBadInput(StepFailed):
    """A step refused its input (a case's value the stage cannot take): exit 2 on the client."""


def run_step(spec: dict, *upstream: object) -> dict:
    """Run one step (on a worker or here); returns ``{"key", "ran", "seconds", "host"}``.

    ``upstream`` are the results of the tasks it depends on (Dask passes them; they only order
    the graph). A step already done (its ``step.json`` and outputs present) is not run again.
    """
    from models.runtime.progress import is_quiet, set_quiet
    from pipeline.runner import run_command

    store = Path(spec["store"])
    if not store.parent.is_dir():
        raise StepFailed(
            f"worker {socket.gethostname()} pid {os.getpid()}: cannot see the "
            f"campaign store {store.parent} (campaign workers need the build folder "
            "on a shared file system, at the same path)"
        )
    if task_done(spec):
        return {"key": spec["key"], "ran": False, "seconds": 0.0, "host": socket.gethostname()}
    store.mkdir(exist_ok=True)
    running = store / f".running-{socket.gethostname()}-{os.getpid()}"
    running.write_text(spec["name"] + "\n")
    os.environ.setdefault("MPLBACKEND", "Agg")
    quiet = is_quiet()
    set_quiet(True)  # the stages' bars and lines: the campaign has its own bar
    t0 = time.perf_counter()
    try:
        try:  # the command module's own parser and code, as `durability run` calls it
            code = run_command(spec["command"], spec["argv"], spec["name"])
        except InputError as exc:
            raise StepBadInput(f"step '{spec['name']}': {exc}") from None
        if code != 0:
            raise StepFailed(f"step '{spec['name']}' exited with status {code}")
        seconds = time.perf_counter() - t0
        _log_execution(store.parent, spec, seconds)
        write_json(
            store / DONE,
            {
                "key": spec["key"],
                "name": spec["name"],
                "command": ["durability", spec["command"], *spec["argv"]],
                "seconds": seconds,
                "host": socket.gethostname(),
                "pid": os.getpid(),
            },
        )
    finally:
        set_quiet(quiet)
        running.unlink(missing_ok=True)
    return {"key": spec["key"], "ran": True, "seconds": seconds, "host": socket.gethostname()}


EXECUTIONS = "executions.log"


def _log_execution(store_root: Path, spec: dict, seconds: float) -> None:
    """One line per execution of a step (key, host, pid, seconds) appended to the store's log:
    how many times each step really ran, over every invocation (one short ``O_APPEND`` write)."""
    line = f"{spec['key']} {socket.gethostname()} {os.getpid()} {seconds:.3f}\n".encode()
    fd = os.open(store_root / EXECUTIONS, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line)
    finally:
        os.close(fd)


def executions(store_root: Path) -> dict[str, int]:
    """How many times each step key ran (from the store's log)."""
    counts: dict[str, int] = {}
    log = store_root / EXECUTIONS
    if log.is_file():
        for line in log.read_text().splitlines():
            if line:
                k = line.split()[0]
                counts[k] = counts.get(k, 0) + 1
    return counts


def probe(path: str) -> str:
    """On a worker: the probe file's content, or why it cannot be read."""
    try:
        return Path(path).read_text()
    except OSError as exc:
        return f"unreadable: {exc.strerror or exc}"


def check_workers(client, folder: Path) -> int:
    """Every worker of ``client`` sees ``folder`` (a file written here is read there), else an
    :class:`InputError` naming the worker; returns the number of workers."""
    token = uuid.uuid4().hex
    path = folder / PROBE
    path.write_text(token)
    try:
        replies = client.run(probe, str(path))
    finally:
        path.unlink(missing_ok=True)
    if not replies:
        raise InputError(None, "--scheduler", "a scheduler with at least one worker", "none")
    for worker, got in sorted(replies.items()):
        if got != token:
            raise InputError(
                None,
                "--build",
                f"a build folder every worker sees at the same path "
                f"(a shared file system): worker {worker} cannot read {path}",
                got if got.startswith("unreadable") else "another file",
            )
    return len(replies)


def run_here(
    specs: list[dict], deps: dict[str, tuple[str, ...]], on_done: Callable[[dict], None]
) -> None:
    """The tasks in this process, in their (topological) order."""
    for spec in specs:
        try:
            on_done(run_step(spec))
        except StepBadInput as exc:
            raise InputError(None, "campaign", "case inputs every step accepts", str(exc)) from None


def run_dask(
    client, specs: list[dict], deps: dict[str, tuple[str, ...]], on_done: Callable[[dict], None]
) -> None:
    """The tasks on the cluster behind ``client``; ``on_done`` for each as it finishes. A task
    that fails is retried twice (a worker lost mid-task is rescheduled by Dask itself)."""
    from distributed import as_completed

    futures = {}
    for spec in specs:
        up = [futures[k] for k in deps[spec["key"]] if k in futures]
        futures[spec["key"]] = client.submit(
            run_step, spec, *up, key=spec["key"], retries=2, pure=False
        )
    try:
        for fut in as_completed(list(futures.values())):
            try:
                on_done(fut.result())
            except StepBadInput as exc:
                raise InputError(
                    None, "campaign", "case inputs every step accepts", str(exc)
                ) from None
    finally:
        for f in futures.values():
            if not f.done():
                f.cancel()

"""The one runner: a plan of steps, each one CLI sub-command on files, run in order when stale.

A :class:`Step` is a sub-command with its arguments, the files it reads and the files it
writes. ``durability run`` executes a plan in this process through the very same command code
as ``durability <stage>`` (it parses the step's argument list with the CLI's own parser and
calls the command's ``run``); ``make durability`` executes the same plan through Make, from the
rules :func:`make_rules` writes (one rule per step: its first output is the target, its inputs
the prerequisites, the recipe the same command line). So the CLI and Make cannot disagree on
what a stage is given, and both rerun only what is stale:

a step is stale when its first output is missing or older than any of its inputs (Make's rule;
every output is written atomically and the first output last, so its time stamp is the step's).

A step's inputs are its data files, the artifacts it reads, the project's own Python sources
it imports (found by reading the command module's imports, transitively, inside the project
only), so an edit of a stage's code reruns that stage and what follows it, and its **options
file**: ``<build>/.options/<target>.json``, the step's command line, rewritten only when it
changes (:func:`write_options`, run by ``durability run`` and by ``--make-rules`` before
anything is compared), so an edit of a stage's options in the run file reruns that stage and
what follows it, and a build folder shared by two run files reruns what the other one changed.

Every path and argument of a step must be one line of plain text (:func:`check_step`): a
newline or a Make special character in a run-file value would end or change a rule.
"""

from __future__ import annotations

import argparse
import ast
import importlib
import json
import os
import re
import shlex
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from models.runtime.errors import InputError
from models.runtime.paths import PROJECT_ROOT
from models.runtime.progress import say

_PROJECT_PACKAGES = ("pipeline", "stages", "models", "meshes")


@dataclass(frozen=True)
class Step:
    """One sub-command on files: ``durability <command> <argv>`` reads ``inputs`` and writes
    ``outputs`` (the first output last: it is the step's target and time stamp)."""

    name: str
    command: str
    argv: tuple[str, ...]
    inputs: tuple[Path, ...]
    outputs: tuple[Path, ...]
    stage: str = ""  # the stage it belongs to, for timings ("simulate")
    code: tuple[Path, ...] = field(default=(), compare=False)
    options: Path | None = None  # its options file (one of ``inputs``), see with_options

    @property
    def target(self) -> Path:
        return self.outputs[0]

    def command_line(self) -> str:
        return " ".join(shlex.quote(a) for a in ("durability", self.command, *self.argv))


def _module_file(name: str) -> Path | None:
    """The project file of module ``name`` (a .py or a package's __init__.py), if any."""
    base = PROJECT_ROOT.joinpath(*name.split("."))
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports(path: Path) -> set[str]:
    """Project modules imported by one source file (absolute imports; ``from a import b`` may
    name a module ``a.b`` or a name in ``a``: both are tried)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
    return {n for n in names if n.split(".")[0] in _PROJECT_PACKAGES}


def command_sources(command: str) -> tuple[Path, ...]:
    """The project's Python files that ``pipeline/commands/<command>.py`` imports, transitively
    (with the packages' ``__init__`` files on the way), sorted; third-party code is not followed."""
    script = PROJECT_ROOT / "pipeline" / "commands" / f"{command}.py"
    if not script.is_file():
        raise InputError(
            script,
            None,
            f"the module of the command 'durability {command}' "
            "(a stage of the plan that is not installed)",
        )
    seen: set[Path] = set()
    todo = [script]
    while todo:
        f = todo.pop()
        if f in seen:
            continue
        seen.add(f)
        for name in _imports(f):
            parts = name.split(".")
            for k in range(1, len(parts) + 1):  # the module and its parent packages
                m = _module_file(".".join(parts[:k]))
                if m is not None and m not in seen:
                    todo.append(m)
    return tuple(sorted(seen))


def with_code(steps: Sequence[Step]) -> list[Step]:
    """The steps with their commands' sources added as inputs (computed once per command)."""
    cache: dict[str, tuple[Path, ...]] = {}
    out = []
    for s in steps:
        if s.command not in cache:
            cache[s.command] = command_sources(s.command)
        out.append(
            Step(
                s.name, s.command, s.argv, s.inputs, s.outputs, s.stage, cache[s.command], s.options
            )
        )
    return out


OPTIONS_DIR = ".options"


def run_mark(build: Path) -> Path:
    """``<build>/.options/run``: the file naming the run file whose options are in place."""
    return build / OPTIONS_DIR / "run"


def with_options(steps: Sequence[Step], build: Path) -> list[Step]:
    """The steps, each checked (:func:`check_step`) and with its options file as an input:
    ``<build>/.options/<target below build>.json``."""
    out = []
    for s in steps:
        check_step(s)
        try:
            rel = s.target.relative_to(build)
        except ValueError:
            rel = Path(s.target.name)
        opt = build / OPTIONS_DIR / rel.with_name(rel.name + ".json")
        out.append(
            Step(s.name, s.command, s.argv, (*s.inputs, opt), s.outputs, s.stage, s.code, opt)
        )
    return out


def options_text(step: Step) -> str:
    """What a step's options file holds: its command and arguments (JSON, one per line)."""
    return json.dumps({"command": step.command, "argv": list(step.argv)}, indent=0) + "\n"


def write_options(
    steps: Sequence[Step], build: Path | None = None, run_file: Path | None = None
) -> int:
    """Write each step's options file whose content differs (only those: an unchanged one keeps
    its time stamp, so its step stays up to date), and ``<build>/.options/run`` naming the run
    file (Make rereads its rules when another run file used the folder). Returns how many
    options files changed."""
    from pipeline.artifacts import write_bytes  # pipeline.artifacts imports nothing of ours

    changed = 0
    for s in steps:
        if s.options is None:
            continue
        text = options_text(s)
        try:
            same = s.options.read_text() == text
        except (FileNotFoundError, UnicodeDecodeError):
            same = False
        if not same:
            write_bytes(s.options, text.encode())
            changed += 1
    if build is not None and run_file is not None:
        mark = run_mark(build)
        text = str(Path(run_file).resolve()) + "\n"
        if not mark.is_file() or mark.read_text() != text:
            write_bytes(mark, text.encode())
    return changed


# One line of printable text without the characters that are special to Make in a rule's
# target or prerequisite list (a path) or that could end a recipe line (an argument).
_SAFE_PATH = re.compile(r"[A-Za-z0-9_.,+@=/-]+")
_SAFE_ARG = re.compile(r"[^\x00-\x1f\x7f]*")


def check_step(step: Step) -> None:
    """Refuse a step whose paths Make cannot name or whose arguments could break a rule:
    InputError naming the step (a run-file value with a newline, a path with a space)."""
    for p in (*step.inputs, *step.outputs):
        text = display_path(p)
        if not _SAFE_PATH.fullmatch(text):
            raise InputError(
                text,
                None,
                f"a path of letters, digits and _.,+@=/- only (step "
                f"'{step.name}': Make cannot name other paths safely)",
            )
    for a in step.argv:
        if not _SAFE_ARG.fullmatch(a) or a.endswith("\\"):
            raise InputError(
                None,
                f"step '{step.name}'",
                "option values of one line of printable "
                "text (no newline or control character, no trailing backslash)",
                a,
            )


def _mtime(path: Path) -> float | None:
    try:
        return path.stat().st_mtime
    except FileNotFoundError:
        return None


def is_stale(step: Step) -> bool:
    """Make's rule: the target is missing or older than an input (or a source file)."""
    target = _mtime(step.target)
    if target is None:
        return True
    for p in (*step.inputs, *step.code):
        t = _mtime(p)
        if t is None or t > target:
            return True
    return False


def needs_run(step: Step, force: bool, rewritten: set[Path]) -> bool:
    """Whether a run executes ``step``: with ``force`` always, else when it is stale or reads a
    file that an earlier step of this run (re)writes (``rewritten``)."""
    return force or is_stale(step) or not rewritten.isdisjoint(step.inputs)


def steps_to_run(steps: Sequence[Step], force: bool = False) -> list[Step]:
    """The steps a run executes, in plan order (what ``durability run --dry-run`` lists)."""
    out: list[Step] = []
    made: set[Path] = set()
    for s in steps:
        if needs_run(s, force, made):
            out.append(s)
            made.update(s.outputs)
    return out


def steps_for(steps: Sequence[Step], targets: Sequence[Path]) -> list[Step]:
    """The steps (in plan order) that ``targets`` need: the steps writing them and, transitively,
    those writing their inputs (what Make would visit for these goals)."""
    writer = {o: s for s in steps for o in s.outputs}
    need: set[str] = set()
    todo = [writer[t] for t in targets if t in writer]
    missing = [t for t in targets if t not in writer]
    if missing:
        raise InputError(missing[0], None, "an artifact the plan makes")
    while todo:
        s = todo.pop()
        if s.name in need:
            continue
        need.add(s.name)
        todo += [writer[p] for p in s.inputs if p in writer]
    return [s for s in steps if s.name in need]


@dataclass
class StepResult:
    step: Step
    ran: bool
    seconds: float


def stage_seconds(results: Sequence[StepResult]) -> dict[str, float]:
    """Wall time (s) of the steps that ran, summed per stage, in the order the stages came."""
    out: dict[str, float] = {}
    for r in results:
        if r.ran:
            out[r.step.stage] = out.get(r.step.stage, 0.0) + r.seconds
    return out


def execute(
    steps: Sequence[Step],
    *,
    force: bool = False,
    on_step: Callable[[StepResult], None] | None = None,
    jobs: int = 1,
) -> list[StepResult]:
    """Run the stale steps through the CLI's commands (InputError propagates: exit 2), in plan
    order in this process (``jobs`` 1), or on ``jobs`` worker processes (:func:`_execute_jobs`).

    A step whose input is neither present nor made by an earlier step is refused before
    anything runs, naming the file. Results come in plan order either way.
    """
    write_options(steps)
    made = {s.target for s in steps} | {o for s in steps for o in s.outputs}
    for s in steps:
        for p in s.inputs:
            if p not in made and not p.exists():
                raise InputError(p, None, f"an existing input of step '{s.name}'")
    if jobs > 1:
        return _execute_jobs(steps, force, on_step, jobs)
    results = []
    dirty: set[Path] = set()
    for i, s in enumerate(steps, 1):
        rerun = needs_run(s, force, dirty)
        t0 = time.perf_counter()
        if rerun:
            say(f"[{i}/{len(steps)}] {s.name}")
            code = run_command(s.command, s.argv, s.name)
            if code != 0:
                raise RuntimeError(f"step '{s.name}' exited with status {code}")
            dirty.update(s.outputs)
        r = StepResult(s, rerun, time.perf_counter() - t0)
        results.append(r)
        if on_step is not None:
            on_step(r)
    return results


def step_graph(steps: Sequence[Step]) -> tuple[list[set[int]], list[int]]:
    """For each step, the steps (indices) writing its inputs, and its height: the number of
    steps on the longest chain from it to the end of the plan (itself included). The plan lists
    a step after the steps it reads from, so one backward pass gives the heights."""
    writer = {o: i for i, s in enumerate(steps) for o in s.outputs}
    needs = [{writer[p] for p in s.inputs if p in writer} - {i} for i, s in enumerate(steps)]
    for i, deps in enumerate(needs):
        if any(d > i for d in deps):
            raise ValueError(f"step '{steps[i].name}' comes before a step writing its input")
    height = [1] * len(steps)
    for i in reversed(range(len(steps))):
        for d in needs[i]:
            height[d] = max(height[d], height[i] + 1)
    return needs, height


def _worker_start(quiet: bool) -> None:
    from models.runtime.progress import set_quiet

    set_quiet(quiet)


def _worker_step(command: str, argv: tuple[str, ...], name: str) -> tuple[int, float, tuple]:
    """One step in a worker: (exit status, seconds, the InputError's parts or ()). An
    InputError travels as its parts: its constructor's arguments are not its pickled ones."""
    t0 = time.perf_counter()
    try:
        code = run_command(command, argv, name)
    except InputError as exc:
        return 2, time.perf_counter() - t0, (str(exc), exc.file, exc.field, exc.expected)
    return code, time.perf_counter() - t0, ()


def _input_error(parts: tuple) -> InputError:
    message, file, field, expected = parts
    exc = InputError.__new__(InputError)
    Exception.__init__(exc, message)
    exc.file, exc.field, exc.expected, exc.got = file, field, expected, None
    return exc


def _execute_jobs(
    steps: Sequence[Step],
    force: bool,
    on_step: Callable[[StepResult], None] | None,
    jobs: int,
) -> list[StepResult]:
    """The steps on ``jobs`` worker processes, each step as soon as the steps writing its
    inputs are done, the longest remaining chain first (:func:`step_graph`; ties in plan
    order). A step reruns by the serial rule (stale, forced, or an input rewritten by this
    run), decided when it becomes ready, so the same steps run with the same inputs and write
    the same bytes. The workers live for the whole run: each imports the commands' code (and
    Exudyn, numba's compiled kernels) once, not once per step as Make's processes do.
    Processes are spawned (no fork of a parent holding library threads)."""
    import heapq
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    from models.runtime.progress import is_quiet

    needs, height = step_graph(steps)
    waiting = [len(d) for d in needs]
    children: list[list[int]] = [[] for _ in steps]
    for i, deps in enumerate(needs):
        for d in deps:
            children[d].append(i)
    ready = [(-height[i], i) for i in range(len(steps)) if not waiting[i]]
    heapq.heapify(ready)
    results: list[StepResult | None] = [None] * len(steps)
    dirty: set[Path] = set()

    def finish(i: int, ran: bool, seconds: float) -> None:
        results[i] = r = StepResult(steps[i], ran, seconds)
        if on_step is not None:
            on_step(r)
        for c in children[i]:
            waiting[c] -= 1
            if not waiting[c]:
                heapq.heappush(ready, (-height[c], c))

    pool = ProcessPoolExecutor(
        max_workers=jobs,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_worker_start,
        initargs=(is_quiet(),),
    )
    running: dict = {}
    try:
        while ready or running:
            while ready and len(running) < jobs:
                _, i = heapq.heappop(ready)
                s = steps[i]
                if not needs_run(s, force, dirty):
                    finish(i, False, 0.0)
                    continue
                say(f"[{i + 1}/{len(steps)}] {s.name}")
                running[pool.submit(_worker_step, s.command, s.argv, s.name)] = i
            if not running:
                continue
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in sorted(done, key=lambda f: running[f]):
                i = running.pop(fut)
                code, seconds, error = fut.result()
                if error:
                    raise _input_error(error)
                if code != 0:
                    raise RuntimeError(f"step '{steps[i].name}' exited with status {code}")
                dirty.update(steps[i].outputs)
                finish(i, True, seconds)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return [r for r in results if r is not None]


class _StepParser(argparse.ArgumentParser):
    """A step's arguments come from the plan: a usage error is bad input (the run file's)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise InputError(None, self.prog, "arguments the command accepts", message)


def run_command(command: str, argv: Sequence[str], name: str = "") -> int:
    """Run ``durability <command> <argv>`` in this process: the command module's own parser
    and ``run`` (the same code the CLI dispatches to)."""
    module = importlib.import_module(f"pipeline.commands.{command}")
    parser = _StepParser(prog=f"step '{name or command}'")
    module.add_arguments(parser)
    args = parser.parse_args(list(argv))
    return int(module.run(args) or 0)


def display_path(p: Path) -> str:
    """A path as a command line or Make should show it: relative to the working directory
    when it lies below it, else absolute."""
    try:
        rel = os.path.relpath(p)
    except ValueError:
        rel = str(p)
    return str(p) if rel.startswith("..") else rel


def make_rules(
    steps: Sequence[Step],
    *,
    rules_file: Path | None = None,
    rules_inputs: Sequence[Path] = (),
    durability: str = "$(DUR)",
    order_only: Sequence[str] = ("$(STAMP)",),
) -> str:
    """GNU Make rules for the plan: one per step, target = first output, recipe = the step's
    command line; ``order_only`` prerequisites (the installed environment) do not make a
    target stale. ``rules_file`` depends on ``rules_inputs`` (the data files the plan itself
    is read from), so Make regenerates it when they change. Returns an includable makefile."""
    lines = [
        "# Generated by `durability run --make-rules` from the plan of `durability run`",
        "# (pipeline/runner.py): do not edit, edit the run file or the plan instead.",
        "",
    ]
    options = [display_path(s.options) for s in steps if s.options is not None]
    if rules_file is not None and (rules_inputs or options):
        # a missing options file (or run mark) has an empty rule, so Make rewrites these rules,
        # which writes it, instead of stopping at "no rule to make target"
        own = [display_path(p) for p in rules_inputs]
        lines += [
            f"{display_path(rules_file)}: {' '.join(own + options)}",
            "",
            " ".join(
                options + [display_path(p) for p in rules_inputs if p.parent.name == OPTIONS_DIR]
            )
            + ":",
            "",
        ]
    targets = []
    # A file a step writes besides its target is reached through that target.
    made_by = {o: s.target for s in steps for o in s.outputs}
    for s in steps:
        prereqs = dict.fromkeys(made_by.get(p, p) for p in (*s.inputs, *s.code))
        prereq = " ".join(display_path(p) for p in prereqs)
        target = display_path(s.target)
        targets.append(target)
        oo = f" | {' '.join(order_only)}" if order_only else ""
        lines.append(f"{target}: {prereq}{oo}")
        args = " ".join(shlex.quote(a).replace("$", "$$") for a in s.argv)
        lines.append(f"\t{durability} {s.command} {args}")
        lines.append("")
    lines.append("DURABILITY_TARGETS := " + " ".join(targets))
    for stage in dict.fromkeys(s.stage for s in steps if s.stage):  # `make <stage>`
        lines.append(
            f"DURABILITY_TARGETS_{stage} := "
            + " ".join(display_path(s.target) for s in steps if s.stage == stage)
        )
    return "\n".join(lines) + "\n"

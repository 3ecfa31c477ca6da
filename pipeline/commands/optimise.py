"""``durability optimise``: the lightest design that meets a bound, each evaluation a campaign case.

``durability optimise --study studies/arm-web.toml --minimise arm.mass --subject-to
'fvm.life_km >= 300000' [--scheduler ADDRESS] [--workers N] [--build DIR]`` searches every
axis of the study (a Latin-hypercube screen, then a pattern search: :mod:`pipeline.campaign.
optimise`) and writes ``DIR/campaigns/<study>/optimise.json`` (the best design, its mesh, mass
and life, the constraint's margin, every evaluation), ``history.csv`` (the evaluations in the
order made) and the campaign's ``results.csv`` and ``index.html``.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from models.runtime.progress import say
from pipeline.artifacts import write_bytes, write_json
from pipeline.campaign.constraint import parse_constraint
from pipeline.campaign.driver import campaign_folder, collect, executor, prepare, run_graph
from pipeline.campaign.optimise import Evaluation, history_csv, optimise, settings_of
from pipeline.campaign.results import write_results
from pipeline.campaign.study import check_output, load_study
from pipeline.commands.campaign import add_cluster_arguments, check_cluster_arguments
from pipeline.plan import Artifacts

HELP = "the lightest design meeting a bound (every axis of a study, evaluations on Dask)"
ORDER = 96


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_cluster_arguments(p)
    p.add_argument(
        "--minimise", required=True, metavar="OUTPUT", help="the output to minimise, e.g. arm.mass"
    )
    p.add_argument(
        "--subject-to",
        required=True,
        metavar="'OUTPUT >= NUMBER'",
        help="the constraint, e.g. 'fvm.life_km >= 300000' (>=, <=, >, <)",
    )


def run(args: argparse.Namespace) -> int:
    check_cluster_arguments(args)
    constraint = parse_constraint(args.subject_to)
    study = load_study(args.study)
    check_output(study.file, "--minimise", args.minimise, study.run)
    check_output(study.file, "--subject-to", constraint.key, study.run)
    settings = settings_of(study, args.minimise, constraint)
    units = {a.name: a.unit for a in study.axes}
    build = Path(os.path.abspath(args.build))
    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    folder = campaign_folder(build, study.name)
    rows: dict[str, dict] = {}
    counts = {"steps_total": 0, "steps_ran": 0, "steps_reused": 0}
    t0 = time.perf_counter()
    (build / "store").mkdir(parents=True, exist_ok=True)

    def case_id(x: dict[str, float]) -> str:
        return "_".join(f"{n}-{x[n]:.6g}" for n in settings.names)

    try:
        with executor(args.scheduler, workers, build / "store") as client:

            def evaluate(points: list[dict[str, float]], phase: str) -> list[Evaluation]:
                cases = [study.case(case_id(x), x) for x in points]
                graph = prepare(study, build, cases)
                meta = run_graph(graph, client, study.name)
                for k in counts:
                    counts[k] += meta[k]
                out = []
                for r, plan in zip(collect(study, graph), graph.cases):
                    rows[r["case"]] = r
                    c = r["outputs"][constraint.key]
                    e = Evaluation(
                        r["case"],
                        dict(r["values"]),
                        r["outputs"][args.minimise],
                        c,
                        constraint.holds(c),
                        str(plan.folder),
                    )
                    out.append(e)
                    say(
                        f"optimise ({phase}): "
                        + ", ".join(f"{n} = {e.x[n]:.6g} {units[n]}" for n in settings.names)
                        + f": {args.minimise} {e.objective:.6g}, {constraint.key} {c:.6g} "
                        f"({'meets' if e.feasible else 'fails'} {constraint})"
                    )
                return out

            search = optimise(evaluate, settings, constraint)
    except KeyboardInterrupt:
        say(
            f"optimise {study.name}: interrupted; finished evaluations are kept (a rerun "
            "reuses them)"
        )
        return 130
    wall = time.perf_counter() - t0
    ordered = [rows[e.case] for e in search.evaluations]
    best = search.best()
    result = {
        "study": str(study.file),
        "minimise": args.minimise,
        "subject_to": str(constraint),
        "axes": [
            {
                "name": a.name,
                "file": a.file,
                "key": a.key,
                "unit": a.unit,
                "range": list(a.bounds),
                "tolerance": float(t),
            }
            for a, t in zip(study.axes, settings.tolerance)
        ],
        "method": "seeded Latin-hypercube screen, then a pattern search with the extreme "
        "barrier (pipeline/campaign/optimise.py)",
        "settings": {
            "screen": settings.screen,
            "seed": settings.seed,
            "step": settings.step,
            "batch": settings.batch,
            "max_evaluations": settings.max_evaluations,
        },
        "rounds": search.rounds,
        "final_step": search.step,
        "converged": search.converged,
        "wall_seconds": wall,
        "evaluations": [e.__dict__ for e in search.evaluations],
        "notes": search.notes,
        "best": None,
    }
    if best is not None:
        plan = prepare(study, build, [study.case(best.case, best.x)]).cases[0]
        a = Artifacts(plan.folder, plan.run)
        mesh = a.generated_mesh if plan.run.arm_generator is not None else plan.run.mesh_file
        result["best"] = best.__dict__ | {
            "mesh": str(mesh),
            "flex": str(a.flex),
            "margin": constraint.margin(best.constrained),
        }
    design = (
        "no evaluated design meets " + str(constraint)
        if best is None
        else "best design "
        + ", ".join(f"{n} = {best.x[n]:.6g} {units[n]}" for n in settings.names)
        + f": {args.minimise} {best.objective:.6g}, {constraint.key} {best.constrained:.6g} "
        f"(margin {constraint.margin(best.constrained):.6g}), case {best.case}"
    )
    how = (
        f"{len(search.evaluations)} evaluations ({settings.screen} screen, {search.rounds} "
        f"polls), {'converged: step within the tolerances' if search.converged else 'not converged'}"
        f", {wall:.0f} s"
    )
    write_results(
        study,
        ordered,
        folder,
        counts | {"wall_seconds": wall, "cases": len(rows)},
        notes=(
            f"Design loop: minimise {args.minimise} subject to {constraint}: {design}; {how}"
            " (history.csv: the evaluations in order).",
            *search.notes,
        ),
    )
    write_bytes(folder / "history.csv", history_csv(search, units).encode())
    write_json(folder / "optimise.json", result)
    say(f"optimise {study.name}: {design}; {how} -> {folder / 'optimise.json'}")
    return 0

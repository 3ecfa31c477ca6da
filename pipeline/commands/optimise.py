"""``durability optimise``: the lightest design that meets a bound, each evaluation a campaign case.

``durability optimise --study studies/arm-web.toml --minimise arm.mass --subject-to
'fvm.life_km >= 300000' [--scheduler ADDRESS] [--workers N] [--build DIR]`` searches the
study's one design axis (method: :mod:`pipeline.campaign.optimise`) and writes
``DIR/campaigns/<study>/optimise.json`` (the best design, its mesh and life, every evaluation)
with ``results.csv`` and ``index.html`` of the evaluations.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from models.progress import say
from pipeline.artifacts import write_json
from pipeline.campaign.constraint import parse_constraint
from pipeline.campaign.driver import campaign_folder, collect, executor, prepare, run_graph
from pipeline.campaign.optimise import Evaluation, check_study, optimise_axis
from pipeline.campaign.results import write_results
from pipeline.campaign.study import check_output, load_study
from pipeline.commands.campaign import add_cluster_arguments, check_cluster_arguments
from pipeline.plan import Artifacts

HELP = "the lightest design meeting a bound (one design axis of a study, evaluations on Dask)"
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
    lo, hi, tol = check_study(study, args.minimise, constraint)
    axis = study.axes[0]
    build = Path(os.path.abspath(args.build))
    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    folder = campaign_folder(build, study.name)
    rows: dict[str, dict] = {}
    counts = {"steps_total": 0, "steps_ran": 0, "steps_reused": 0}
    (build / "store").mkdir(parents=True, exist_ok=True)
    try:
        with executor(args.scheduler, workers, build / "store") as client:
            n = 1 if client is None else len(client.scheduler_info()["workers"])

            def evaluate(xs: list[float]) -> list[Evaluation]:
                cases = [study.case(f"{axis.name}-{x:.6g}", {axis.name: x}) for x in xs]
                graph = prepare(study, build, cases)
                meta = run_graph(graph, client, study.name)
                for k in counts:
                    counts[k] += meta[k]
                out = []
                for r, plan in zip(collect(study, graph), graph.cases):
                    rows[r["case"]] = r
                    c = r["outputs"][constraint.key]
                    out.append(
                        Evaluation(
                            r["case"],
                            r["values"][axis.name],
                            r["outputs"][args.minimise],
                            c,
                            constraint.holds(c),
                            str(plan.folder),
                        )
                    )
                    say(
                        f"optimise: {axis.name} = {out[-1].x:.6g} {axis.unit}: "
                        f"{args.minimise} {out[-1].objective:.6g}, {constraint.key} {c:.6g} "
                        f"({'meets' if out[-1].feasible else 'fails'} {constraint})"
                    )
                return out

            search = optimise_axis(evaluate, lo, hi, tol, per_round=n)
    except KeyboardInterrupt:
        say(
            f"optimise {study.name}: interrupted; finished evaluations are kept (a rerun "
            "reuses them)"
        )
        return 130
    ordered = sorted(rows.values(), key=lambda r: r["values"][axis.name])
    best = search.best()
    result = {
        "study": str(study.file),
        "minimise": args.minimise,
        "subject_to": str(constraint),
        "axis": {
            "name": axis.name,
            "file": axis.file,
            "key": axis.key,
            "unit": axis.unit,
            "range": [lo, hi],
            "tolerance": tol,
        },
        "method": "parallel bracketing of the constraint boundary (pipeline/campaign/optimise.py)",
        "rounds": search.rounds,
        "evaluations": [e.__dict__ for e in search.evaluations],
        "notes": search.notes,
        "best": None,
    }
    if best is not None:
        plan = next(
            c for c in prepare(study, build, [study.case(best.case, {axis.name: best.x})]).cases
        )
        a = Artifacts(plan.folder, plan.run)
        mesh = a.generated_mesh if plan.run.arm_generator is not None else plan.run.mesh_file
        result["best"] = best.__dict__ | {"mesh": str(mesh), "flex": str(a.flex)}
    write_results(study, ordered, folder, counts | {"wall_seconds": 0.0, "cases": len(rows)})
    write_json(folder / "optimise.json", result)
    if best is None:
        say(
            f"optimise {study.name}: no evaluated design meets {constraint} "
            f"({'; '.join(search.notes)}) -> {folder / 'optimise.json'}"
        )
        return 0
    say(
        f"optimise {study.name}: best {axis.name} = {best.x:.6g} {axis.unit}: "
        f"{args.minimise} {best.objective:.6g}, {constraint.key} {best.constrained:.6g}; "
        f"{len(search.evaluations)} evaluations in {search.rounds} rounds; mesh "
        f"{result['best']['mesh']} -> {folder / 'optimise.json'}"
    )
    return 0

"""`spg eval`: the paper's Tables 1-4, measured, beside the paper's numbers."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from spg.cli.app import app
from spg.cli.console import stdout_console
from spg.cli.options import (
    BACKEND_HELP,
    RAY_ADDRESS_HELP,
    WORKERS_HELP,
    UsageError,
    parallel_config,
    parse_sizes,
)
from spg.concepts import CURRICULUM
from spg.robot.registry import DEFAULT_ROBOT, ROBOTS, check_robot

if TYPE_CHECKING:
    from spg.baselines.checkpoint import NeuralBaseline
    from spg.eval.results import EvalReport


@app.command("eval")
def eval_command(
    library: Path = typer.Option(..., "--library", help="Library learned on Dataset I (used for I and III)."),
    library_ii: Path | None = typer.Option(
        None, "--library-ii", help="Library learned on Dataset II (reversed names)."
    ),
    datasets: str = typer.Option("I,II,III", "--datasets"),
    concepts: str = typer.Option(
        "", "--concepts", help="Only these paper concepts, e.g. tower,row (default: all 15)."
    ),
    sizes: str = typer.Option(
        "", "--sizes", help="Only these sizes, e.g. 3 or 3-5 (default: each dataset's)."
    ),
    physics: bool = typer.Option(
        True, "--physics/--no-physics", help="Execute with PyBullet (default) or on the lattice."
    ),
    fast_path: bool = typer.Option(
        False, "--fast-path", help="Skip physics when learned and gold actions are identical."
    ),
    neural_execution: bool = typer.Option(
        False, "--neural-execution", help="Execute learned programs with the neural move_head."
    ),
    per_size: int | None = typer.Option(
        None, "--per-size", help="Scenes per size (default I/II: 2, III: 1)."
    ),
    seed: int = typer.Option(0, "--seed"),
    baseline: Path | None = typer.Option(
        None, "--baseline", help="A model from `spg baseline train`: measured SD / SD+G rows beside ours."
    ),
    baseline_ii: Path | None = typer.Option(
        None, "--baseline-ii", help="Baseline trained on Dataset II (default: --baseline for every dataset)."
    ),
    as_json: bool = typer.Option(False, "--json"),
    perception: bool = typer.Option(
        False, "--perception", help="Learned programs' filter grounded on rendered images (physics only)."
    ),
    neural_dir: Path | None = typer.Option(
        None, "--neural-dir", help="Where grounding.pt is (default $SPG_NEURAL_DIR or .spg/neural)."
    ),
    workers: int | None = typer.Option(None, "--workers", help=WORKERS_HELP),
    backend: str = typer.Option("processes", "--backend", help=BACKEND_HELP),
    ray_address: str | None = typer.Option(None, "--ray-address", help=RAY_ADDRESS_HELP),
    robot: str = typer.Option(
        DEFAULT_ROBOT,
        "--robot",
        help=f"What places the blocks in physics: {', '.join(ROBOTS)} (panda: scenes laid out within its reach).",
    ),
) -> None:
    """Execute the test tasks with the learned library and score them against the paper's programs."""
    from spg.eval.evaluate import evaluate
    from spg.eval.results import EvalConfig
    from spg.eval.tables import paper_tables, rich_table, tables_json
    from spg.library import load_library

    names = tuple(c.strip() for c in concepts.split(",") if c.strip())
    unknown = [c for c in names if c not in CURRICULUM]
    if unknown:
        raise UsageError(f"--concepts: unknown concept {unknown[0]!r} (the paper's: {', '.join(CURRICULUM)})")
    task_sizes = tuple(parse_sizes(sizes)) if sizes else ()
    wanted = [d.strip().upper() for d in datasets.split(",") if d.strip()]
    libs = {"I": load_library(library), "III": load_library(library)}
    if "II" in wanted:
        if library_ii is None:
            raise UsageError(
                "Dataset II uses reversed names: give --library-ii LIB learned with `spg curriculum --dataset II`"
            )
        libs["II"] = load_library(library_ii)
    grounding_dir = ""
    if perception:
        if not physics:
            raise UsageError("--perception renders the scene: it needs --physics")
        from spg.cli.console import stderr_console
        from spg.neural.planner_modules import default_dir
        from spg.perception.models import DEFAULT_GROUNDER, GROUNDERS

        directory = neural_dir or default_dir()
        GROUNDERS.get(DEFAULT_GROUNDER).ensure(
            directory, stderr_console().print
        )  # trained once here, read by every worker
        grounding_dir = str(directory)
    models = _baseline_models(wanted, baseline, baseline_ii) if baseline is not None else None
    report = evaluate(
        libs,
        wanted,
        EvalConfig(
            physics=physics,
            fast_path=fast_path,
            per_size=per_size,
            seed=seed,
            neural_execution=neural_execution,
            perception=perception,
            grounding_dir=grounding_dir,
            robot=check_robot(robot),
            concepts=names,
            sizes=task_sizes,
        ),
        progress=not as_json,
        parallel=parallel_config(workers, backend, ray_address),
    )
    if models is not None:
        report = _with_baselines(report, wanted, models, physics, per_size, seed)
    if as_json:
        print(json.dumps({"report": report.to_json(), "tables": tables_json(report)}))
        return
    out = stdout_console()
    for t in paper_tables(report):
        out.print(rich_table(t))
    for note in report.notes:
        out.print(f"[dim]note: {note}[/]")
    for b in report.baselines:
        out.print(f"[dim]note: {b.model} (measured): {b.description}[/]")
    out.print(
        f"{len(report.tasks)} tasks in {report.seconds:.1f} s ({'physics' if report.physics_used else 'lattice'})"
    )


def _baseline_models(
    wanted: list[str], baseline: Path, baseline_ii: Path | None
) -> dict[str, NeuralBaseline]:
    """dataset -> baseline model (loaded first, so a bad file fails before the evaluation runs)."""
    from spg.baselines.checkpoint import load_baseline

    model = load_baseline(baseline)
    models = {d: model for d in wanted}
    if baseline_ii is not None and "II" in wanted:
        models["II"] = load_baseline(baseline_ii)
    return models


def _with_baselines(
    report: EvalReport,
    wanted: list[str],
    models: dict[str, NeuralBaseline],
    physics: bool,
    per_size: int | None,
    seed: int,
) -> EvalReport:
    """The report with measured baseline rows and notes on how they were made."""
    import dataclasses

    from spg.baselines.evaluate import baseline_notes, evaluate_baseline
    from spg.eval.results import EvalConfig

    rows = evaluate_baseline(models, wanted, EvalConfig(physics=physics, per_size=per_size, seed=seed))
    notes = (*report.notes, *baseline_notes(rows, models))
    return dataclasses.replace(report, baselines=rows, notes=notes)

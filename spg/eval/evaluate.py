"""Evaluate a learned library on the test tasks of Datasets I, II, III: schedule every task and
program-accuracy check on the workers (spg.eval.workers), aggregate the records into reports.

How one task is scored is spg.eval.scoring's.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from contextlib import nullcontext

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from spg.concepts import CURRICULUM
from spg.eval.results import CONCEPT_KINDS, ConceptAccuracy, EvalConfig, EvalReport, TaskRecord, summarise
from spg.eval.scoring import EvalError, LibraryArg, library_for, physics_available
from spg.eval.tasks import DATASETS, all_tasks
from spg.eval.workers import AccuracyJob, TaskJob, close_worker_env, longest_first, run_eval_job
from spg.parallel import ParallelConfig, make_runner


def _progress(enabled: bool) -> Progress | nullcontext[None]:
    """A rich progress bar on stderr (stdout stays clean for --json), or nothing."""
    if not enabled:
        return nullcontext()
    return Progress(
        TextColumn("[bold]eval[/] {task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=False,
    )


def shared_options(config: EvalConfig) -> EvalConfig:
    """What evaluations scored in one pass must share: everything but how learned programs execute."""
    return dataclasses.replace(
        config, fast_path=True, neural_execution=False, perception=False, grounding_dir=""
    )


def evaluate(
    library: LibraryArg,
    datasets: tuple[str, ...] | list[str] = DATASETS,
    config: EvalConfig = EvalConfig(),
    progress: bool = True,
    parallel: ParallelConfig = ParallelConfig(),
) -> EvalReport:
    """Run every test task and the program-accuracy checks; aggregate per dataset and kind.

    `parallel` spreads the tasks over processes or Ray; every task draws its randomness from its
    own seed, so the report is the same whatever the workers.
    """
    return evaluate_settings(library, datasets, (config,), progress, parallel)[0]


def evaluate_settings(
    library: LibraryArg,
    datasets: tuple[str, ...] | list[str],
    configs: Sequence[EvalConfig],
    progress: bool = True,
    parallel: ParallelConfig = ParallelConfig(),
) -> tuple[EvalReport, ...]:
    """One report per config, from one pass over the tasks (e.g. analytic and neural move_head).

    The configs must agree on the tasks and the world (`shared_options`); each task's layout and
    gold runs are then made once, and the program-accuracy checks (lattice, the same for every
    config) run once. Each report equals what `evaluate` gives for its config alone.
    """
    t0 = time.perf_counter()
    configs = tuple(configs)
    if not configs or any(shared_options(c) != shared_options(configs[0]) for c in configs):
        raise EvalError("evaluations run together must differ only in how the learned programs execute")
    config = configs[0]
    datasets = tuple(d.upper() for d in datasets)
    bad = [d for d in datasets if d not in DATASETS]
    if bad:
        raise EvalError(f"unknown dataset(s) {', '.join(bad)} (expected: {', '.join(DATASETS)})")
    libs = {d: library_for(library, d) for d in datasets}
    names = config.concepts or CURRICULUM
    tasks = all_tasks(datasets, config.per_size, config.seed, names, config.sizes or None)
    acc_jobs = [AccuracyJob(d, c, libs[d], config) for d in datasets if d != "III" for c in names]
    task_jobs = [TaskJob(t, libs[t.dataset], configs) for t in tasks]
    physics_used = config.physics and physics_available()
    runner = make_runner(parallel)
    try:
        with _progress(progress) as bar:
            job = bar.add_task("", total=len(task_jobs) + len(acc_jobs)) if bar is not None else None

            def tick(what: str) -> Callable[[int], None] | None:
                if bar is None or job is None:
                    return None
                bar.update(job, description=what)
                return lambda _i: bar.advance(job)

            # One map over both kinds of job: a process pool (and its workers' start-up) serves both.
            jobs: list[AccuracyJob | TaskJob] = [*acc_jobs, *task_jobs]
            order = longest_first(jobs)
            ran = runner.map(
                run_eval_job,
                [jobs[i] for i in order],
                tick(f"accuracy and test tasks of {', '.join(datasets)}"),
            )
            done: list[ConceptAccuracy | list[TaskRecord]] = [ran[0]] * len(jobs)
            for k, i in enumerate(order):
                done[i] = ran[k]
    finally:
        close_worker_env()
    accs = [r for r in done if isinstance(r, ConceptAccuracy)]
    per_task = [r for r in done if isinstance(r, list)]
    seconds = time.perf_counter() - t0
    reports = []
    for k, cfg in enumerate(configs):
        records = [rs[k] for rs in per_task]
        notes = [*_config_notes(cfg, physics_used), *_notes(records)]
        summaries = tuple(summarise(d, kind, records, accs) for d in datasets for kind in CONCEPT_KINDS)
        reports.append(
            EvalReport(
                cfg, datasets, tuple(records), tuple(accs), summaries, physics_used, seconds, tuple(notes)
            )
        )
    return tuple(reports)


def _config_notes(config: EvalConfig, physics_used: bool) -> list[str]:
    """Report notes on how the learned programs were executed."""
    notes = []
    if config.neural_execution and physics_used:
        notes.append("learned programs executed with the neural move_head (gold programs: analytic)")
    if config.perception and physics_used:
        notes.append(
            "learned programs' filter grounded by the visual grounding network on rendered RGB-D "
            "(gold programs: the simulator's attributes)"
        )
    if config.physics and not physics_used:
        notes.append(
            "physics requested but spg.world.tabletop is not available: the analytic lattice was used"
        )
    return notes


def _notes(records: list[TaskRecord]) -> list[str]:
    """Report notes: fast-path use, missing concepts, unscored tasks."""
    out = []
    fast = sum(r.execution == "fast-path" for r in records)
    if fast:
        out.append(
            f"fast path: {fast} of {len(records)} tasks had a learned trace identical to the gold trace "
            "on the lattice and scored IoU 1 / MSE 0 without a physics run (identical actions on the "
            "same deterministic simulation give identical states)"
        )
    missing = sorted({r.name for r in records if r.missing})
    if missing:
        out.append(f"missing or unreadable concepts scored IoU 0: {', '.join(missing)}")
    unscored = sum(not r.scored for r in records)
    if unscored:
        out.append(f"{unscored} tasks not scored (the gold program could not be laid out or failed)")
    return out

"""Evaluate a learned library on the test tasks of Datasets I, II, III against the paper's programs.

Per task: the instruction is read by the sketch parser (the grounded sketch); its concept is
looked up in the learned library; the scene is laid out for the gold (paper) program; the
learned call and the gold call run on that same layout (PyBullet physics, or the analytic
lattice); the final states are scored object by object (spg.eval.metrics).

Fast path (``EvalConfig.fast_path``, on by default, physics only): both calls are first run on the
lattice; when their primitive traces are identical (same steps, same objects, same targets, no
error) the programs issue identical actions, and identical actions on the identical
deterministic simulation give identical states, so the task scores IoU 1, MSE 0 without the
physics runs. Such tasks are recorded with ``execution='fast-path'``.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import time
from collections.abc import Callable, Sequence
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

import spg.neural.planner_modules  # noqa: F401  (registers the neural head mover)
from spg.concepts import CURRICULUM, paper_concepts
from spg.core.errors import SpgError
from spg.core.movers import HeadMover
from spg.demos.episode import EpisodeResult, layout_for, run_episode, run_lattice_episode
from spg.eval.metrics import moved_ids, score_state
from spg.eval.results import CONCEPT_KINDS, ConceptAccuracy, EvalConfig, EvalReport, TaskRecord, summarise
from spg.eval.tasks import (
    DATASETS,
    EvalTask,
    all_tasks,
    concept_kind,
    dataset_name,
    lookup_concept,
)
from spg.generalize import program_accuracy
from spg.lang import ConceptDef, parse_call
from spg.lang.interpreter import Selector
from spg.lang.program import program_name
from spg.library import Library
from spg.parallel import ParallelConfig, make_runner
from spg.plan.part_registry import HEAD_MOVERS, PartsContext
from spg.robot.registry import make_robot, robot_region
from spg.sketch import SketchError, parse_instruction
from spg.world.tabletop import TabletopEnv

if TYPE_CHECKING:
    from spg.perception.grounding_net import Grounder

Concepts = Mapping[str, ConceptDef]
LibraryArg = Library | Mapping[str, Library]


class EvalError(SpgError):
    """An evaluation cannot start (no library for a dataset, unknown dataset)."""


def physics_available() -> bool:
    """Whether the PyBullet tabletop simulator (spg.world.tabletop) is installed."""
    return importlib.util.find_spec("spg.world.tabletop") is not None


def library_for(library: LibraryArg, dataset: str) -> Library:
    """The learned library of a dataset: one library for all, or a mapping (III falls back to I)."""
    if isinstance(library, Library):
        return library
    if dataset in library:
        return library[dataset]
    if dataset == "III" and "I" in library:
        return library["I"]
    raise EvalError(f"no learned library given for Dataset {dataset}")


def same_trace(a: EpisodeResult, b: EpisodeResult) -> bool:
    """Identical primitive actions: steps, placed objects and targets, and neither run failed."""
    if a.error or b.error or a.trace.steps != b.trace.steps:
        return False
    return [(p.object_id, p.target) for p in a.trace.placements] == [
        (p.object_id, p.target) for p in b.trace.placements
    ]


def _safe_run(
    fn: Callable[..., EpisodeResult], *args: object, **kwargs: object
) -> tuple[EpisodeResult | None, str]:
    """Run an episode; any failure of a learned program becomes a message, not an exception."""
    try:
        return fn(*args, **kwargs), ""
    except Exception as err:  # noqa: BLE001 - a learned program must never crash the evaluation
        return None, f"{type(err).__name__}: {err}"


def _record(task: EvalTask, **kw: Any) -> TaskRecord:
    """A TaskRecord with the task's fixed fields filled in."""
    return TaskRecord(
        task.dataset,
        task.paper_concept,
        task.kind,
        task.task.concept,
        task.task.sizes,
        task.instruction,
        task.seed,
        **kw,
    )


@dataclass(frozen=True)
class Setting:
    """One way to execute the learned programs on a task: the evaluation options, the learned
    program's head mover (None: analytic) and how its `filter` selects (None: the simulator's
    attributes; else a selector per environment, e.g. grounded on rendered images)."""

    config: EvalConfig
    learned_mover: HeadMover | None = None
    selector_for: Callable[[TabletopEnv], Selector] | None = None


def run_task(
    task: EvalTask,
    learned: Concepts,
    gold: Concepts,
    config: EvalConfig,
    env: TabletopEnv | None = None,
    learned_mover: HeadMover | None = None,
    selector_for: Callable[[TabletopEnv], Selector] | None = None,
) -> TaskRecord:
    """Evaluate one task: grounded sketch -> learned call vs gold call on one layout -> score.

    `selector_for(env)`: how the learned program's `filter` selects (e.g. grounded on rendered
    images by spg.perception.selector.GroundedSelector); default the simulator's attributes.
    """
    return run_task_settings(task, learned, gold, (Setting(config, learned_mover, selector_for),), env)[0]


def run_task_settings(
    task: EvalTask,
    learned: Concepts,
    gold: Concepts,
    settings: Sequence[Setting],
    env: TabletopEnv | None = None,
) -> list[TaskRecord]:
    """One task scored under several settings (e.g. analytic and neural move_head), one record each.

    The settings share the task's layout, its grounded sketch and the gold program's runs
    (lattice and physics, each done once); only the learned program runs once per setting.
    They must agree on everything but how the learned program executes (see `shared_options`).
    """
    t0 = time.perf_counter()
    first = settings[0].config
    gold_call = task.gold_task().call_text()
    world = first.world
    try:
        layout = layout_for(
            gold,
            parse_call(gold_call, gold),
            task.rng("layout"),
            world,
            first.n_distractors,
            region=robot_region(first.robot) if first.physics else None,
        )
    except (SpgError, ValueError) as err:
        unlaid = _record(
            task,
            call="",
            gold_call=gold_call,
            iou=None,
            mse_e3=None,
            execution="none",
            gold_error=str(err),
            note="no layout for the gold structure; not scored",
        )
        return [unlaid] * len(settings)
    call, note = "", ""
    try:
        sketch = parse_instruction(task.instruction)
        name = lookup_concept(sketch.concept, learned)
        call = sketch.call_text(name or program_name(sketch.concept))
        if name is None:
            note = f"concept {sketch.concept!r} missing from the learned library"
    except SketchError as err:
        note = f"instruction not understood: {err}"
    gold_lat = run_lattice_episode(gold, gold_call, layout, world)
    learned_lat, lat_err = (
        (None, "") if note else _safe_run(run_lattice_episode, learned, call, layout, world)
    )
    shared = time.perf_counter() - t0
    gold_physics: tuple[EpisodeResult | None, str] | None = None
    records = []
    for setting in settings:
        t1 = time.perf_counter()
        config, mover, selector_for = setting.config, setting.learned_mover, setting.selector_for
        physics = config.physics and env is not None
        if (
            physics
            and mover is None
            and selector_for is None
            and learned_lat is not None
            and config.fast_path
            and same_trace(learned_lat, gold_lat)
        ):
            n = len(moved_ids(gold_lat.initial, gold_lat.final, world.edge / 4))
            records.append(
                _record(
                    task,
                    call=call,
                    gold_call=gold_call,
                    iou=1.0,
                    mse_e3=0.0,
                    n_objects=n,
                    execution="fast-path",
                    seconds=shared + time.perf_counter() - t1,
                )
            )
            continue
        if physics:
            if gold_physics is None:  # the gold program's physics run, shared by the settings
                gold_physics = _safe_run(run_episode, gold, gold_call, layout, world, task.seed, env)
                shared += time.perf_counter() - t1
                t1 = time.perf_counter()
            gold_run, g_err = gold_physics
            learned_run, l_err = (
                (None, "")
                if note
                else _safe_run(
                    run_episode,
                    learned,
                    call,
                    layout,
                    world,
                    task.seed,
                    env,
                    head_mover=mover,
                    selector_for=selector_for,
                )
            )
        else:
            gold_run, g_err, learned_run, l_err = gold_lat, "", learned_lat, lat_err
        records.append(
            _score(
                task,
                call,
                gold_call,
                gold_run,
                g_err,
                learned_run,
                l_err,
                note,
                "physics" if physics else "lattice",
                shared + time.perf_counter() - t1,
            )
        )
    return records


def _score(
    task: EvalTask,
    call: str,
    gold_call: str,
    gold_run: EpisodeResult | None,
    g_err: str,
    learned_run: EpisodeResult | None,
    l_err: str,
    note: str,
    execution: str,
    seconds: float,
) -> TaskRecord:
    """Score the learned run against the gold run (missing concept: IoU 0, MSE of doing nothing)."""
    if gold_run is None or gold_run.error:
        return _record(
            task,
            call=call,
            gold_call=gold_call,
            iou=None,
            mse_e3=None,
            execution=execution,
            gold_error=g_err or (gold_run.error if gold_run else ""),
            note="the gold program failed; not scored",
            seconds=seconds,
        )
    if note:
        s = score_state(gold_run.initial, gold_run.initial, gold_run.final, gold_run.edge)
        return _record(
            task,
            call=call,
            gold_call=gold_call,
            iou=0.0,
            mse_e3=s.mse_e3,
            n_objects=s.n_objects,
            execution=execution,
            missing=True,
            note=note,
            seconds=seconds,
        )
    final = learned_run.final if learned_run is not None else gold_run.initial
    s = score_state(gold_run.initial, final, gold_run.final, gold_run.edge)
    err = l_err or (learned_run.error if learned_run is not None else "")
    return _record(
        task,
        call=call,
        gold_call=gold_call,
        iou=s.iou,
        mse_e3=s.mse_e3,
        n_objects=s.n_objects,
        execution=execution,
        learned_error=err,
        seconds=seconds,
    )


def concept_accuracy(
    dataset: str, paper_concept: str, library: Library, gold: Concepts, config: EvalConfig
) -> ConceptAccuracy:
    """Program accuracy of the learned concept vs the paper's, sizes 1..10 on fresh lattice scenes."""
    kind, learned = concept_kind(paper_concept), library.concepts()
    name = lookup_concept(dataset_name(dataset, paper_concept), learned) or dataset_name(
        dataset, paper_concept
    )
    if name not in learned:
        return ConceptAccuracy(
            dataset, paper_concept, kind, name, 0.0, config.accuracy_sizes, "missing from the library"
        )
    try:
        rep = program_accuracy(
            learned[name],
            learned,
            gold[paper_concept],
            gold,
            config.accuracy_sizes,
            config.accuracy_seeds,
            config.world,
        )
    except Exception as err:  # noqa: BLE001 - a learned program must never crash the evaluation
        return ConceptAccuracy(
            dataset, paper_concept, kind, name, 0.0, config.accuracy_sizes, f"{type(err).__name__}: {err}"
        )
    return ConceptAccuracy(
        dataset, paper_concept, kind, name, rep.accuracy, tuple(s[0] for s in rep.failed_sizes)
    )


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


def _open_env(config: EvalConfig) -> TabletopEnv | None:
    """A TabletopEnv reused by every physics episode, or None when physics is off/unavailable."""
    if not config.physics or not physics_available():
        return None
    return TabletopEnv(config.world, placer=make_robot(config.robot).placer)


@dataclass(frozen=True)
class TaskJob:
    """One test task with what it needs, sent to a worker (picklable): scored under each config."""

    task: EvalTask
    learned: Library
    configs: tuple[EvalConfig, ...]


@dataclass(frozen=True)
class AccuracyJob:
    """One program-accuracy check, sent to a worker (picklable)."""

    dataset: str
    paper_concept: str
    learned: Library
    config: EvalConfig


# This process's simulator and neural move_head (one PyBullet client per process), under "env"/"mover".
_WORKER_ENV: dict[str, TabletopEnv | None] = {}
_WORKER_MOVER: dict[str, HeadMover | None] = {}
_WORKER_GROUNDER: dict[str, Grounder] = {}
_GOLD: dict[str, Concepts] = {}


def _gold() -> Concepts:
    """The paper's programs, parsed once per process (every task of a worker reads the same)."""
    if "paper" not in _GOLD:
        _GOLD["paper"] = paper_concepts()
    return _GOLD["paper"]


def _worker_env(configs: Sequence[EvalConfig]) -> TabletopEnv | None:
    """This process's simulator (one PyBullet client per process, opened on first use), with the
    neural move_head and the grounding network when one of the configs executes with them."""
    if "env" not in _WORKER_ENV:
        env = _WORKER_ENV["env"] = _open_env(configs[0])
        neural = any(c.neural_execution for c in configs)
        _WORKER_MOVER["mover"] = _neural_mover() if neural and env is not None else None
        grounded = [c for c in configs if c.perception]
        if grounded and env is not None:
            _WORKER_GROUNDER["grounder"] = _load_grounder(Path(grounded[0].grounding_dir))
    return _WORKER_ENV["env"]


def _load_grounder(directory: Path) -> Grounder:
    """The visual grounding network of `directory`.

    spg.perception (and torch, 2 s of every worker's start-up) is imported only here, when an
    evaluation grounds its programs on images.
    """
    from spg.perception.grounding_train import CHECKPOINT_FILE, load_grounder

    return load_grounder(directory / CHECKPOINT_FILE)


def _grounded_selectors(grounder: Grounder) -> Callable[[TabletopEnv], Selector]:
    """The learned programs' `filter`, grounded by `grounder` on each environment's images."""
    from spg.perception.selector import GroundedSelector

    return lambda env: GroundedSelector(env, grounder)


def _close_worker_env() -> None:
    """Close this process's simulator (the in-process run closes it at the end)."""
    env = _WORKER_ENV.pop("env", None)
    _WORKER_MOVER.pop("mover", None)
    _WORKER_GROUNDER.pop("grounder", None)
    if env is not None:
        env.close()


def run_task_job(job: TaskJob) -> list[TaskRecord]:
    """A worker's entry point for one test task, one record per config (randomness: the task's seed)."""
    env = _worker_env(job.configs)
    mover = _WORKER_MOVER.get("mover")
    grounder = _WORKER_GROUNDER.get("grounder")
    selector_for = None if grounder is None else _grounded_selectors(grounder)
    settings = [
        Setting(c, mover if c.neural_execution else None, selector_for if c.perception else None)
        for c in job.configs
    ]
    return run_task_settings(job.task, job.learned.concepts(), _gold(), settings, env)


def run_eval_job(job: AccuracyJob | TaskJob) -> ConceptAccuracy | list[TaskRecord]:
    """A worker's entry point for either kind of evaluation job."""
    return run_accuracy_job(job) if isinstance(job, AccuracyJob) else run_task_job(job)


def run_accuracy_job(job: AccuracyJob) -> ConceptAccuracy:
    """A worker's entry point for one program-accuracy check."""
    return concept_accuracy(job.dataset, job.paper_concept, job.learned, _gold(), job.config)


def job_cost(job: AccuracyJob | TaskJob) -> tuple[int, int]:
    """A job's expected cost, for ordering only: its largest size, complex concepts first.

    A task's physics time grows with its blocks (a pyramid or arch bridge of size 10 takes
    seconds, a tower of 3 a tenth of that); a program-accuracy check is a few lattice runs.
    """
    if isinstance(job, AccuracyJob):
        return (0, 0)
    return (max(job.task.task.sizes), int(job.task.kind == "complex"))


def longest_first(jobs: list[AccuracyJob | TaskJob]) -> list[int]:
    """Job indices, the most expensive first (stable): workers finish together, no long tail."""
    return sorted(range(len(jobs)), key=lambda i: job_cost(jobs[i]), reverse=True)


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
        _close_worker_env()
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


def _neural_mover() -> HeadMover:
    """The pre-trained neural move_head (trained first if no checkpoint exists)."""
    return HEAD_MOVERS.get("neural")(PartsContext(log=lambda m: None))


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

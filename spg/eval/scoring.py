"""Score a learned library on one test task at a time against the paper's programs (Datasets I, II, III).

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

import importlib.util
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

from spg.core.errors import SpgError
from spg.core.movers import HeadMover
from spg.demos.episode import EpisodeResult, layout_for, run_episode, run_lattice_episode
from spg.eval.metrics import moved_ids, score_state
from spg.eval.results import ConceptAccuracy, EvalConfig, TaskRecord
from spg.eval.tasks import (
    EvalTask,
    concept_kind,
    dataset_name,
    lookup_concept,
)
from spg.generalize import program_accuracy
from spg.lang import ConceptDef, parse_call
from spg.lang.interpreter import Selector
from spg.lang.program import program_name
from spg.library import Library
from spg.robot.registry import robot_region
from spg.sketch import SketchError, parse_instruction
from spg.world.tabletop import TabletopEnv

if TYPE_CHECKING:
    pass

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

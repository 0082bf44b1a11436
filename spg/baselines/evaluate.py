"""Score the neural baseline on the test tasks of Datasets I, II, III, like spg.eval scores SPG.

Same tasks (spg.eval.tasks), same layouts (the gold program's layout from the task's own rng),
same gold run (PyBullet physics, or the lattice), same metric (spg.eval.metrics.score_state).
The baseline's predicted targets are placed block by block, lowest first, in the same simulator
(spg.baselines.evaluate_scenes, which also matches same-kind blocks to the gold's before
scoring). The gold runs come first; the predictions of every task are then made in one batch
per (model, variant), each scene's noise from its own seed.

Program accuracy: the baseline has no program. Its column holds *structure accuracy*
(spg.baselines.accuracy): the predicted structure (lattice, no physics) matches the gold one
block for block (IoU >= 0.9 each) at every size 1..10.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from spg.baselines.accuracy import structure_accuracy
from spg.baselines.checkpoint import NeuralBaseline
from spg.baselines.evaluate_scenes import lattice_final, physics_final, query_of, relabel, world_targets
from spg.baselines.predict import Prediction, predict_many
from spg.baselines.registry import REPORT_VARIANTS, VARIANTS, Variant
from spg.concepts import CURRICULUM, paper_concepts
from spg.core.errors import SpgError
from spg.core.types import Scene
from spg.demos.episode import Layout, layout_for, run_episode, run_lattice_episode
from spg.eval.metrics import moved_ids, score_state
from spg.eval.results import (
    CONCEPT_KINDS,
    ConceptAccuracy,
    EvalConfig,
    MeasuredBaseline,
    TaskRecord,
    summarise,
)
from spg.eval.tasks import DATASETS, EvalTask, all_tasks
from spg.lang import ConceptDef, parse_call
from spg.world.config import WorldConfig

if TYPE_CHECKING:
    from spg.world.tabletop import TabletopEnv

ACCURACY_LABEL = "structure accuracy (sizes 1-10, lattice): the baseline has no program"


@dataclass(frozen=True)
class BaselineEvalConfig:
    """Which variants to score, and the program-accuracy stand-in's seeds (fewer: faster)."""

    variants: tuple[str, ...] = REPORT_VARIANTS
    accuracy_seeds: tuple[int, ...] = (0, 1)
    accuracy: bool = True
    early_exit: bool = (
        True  # stop a concept's structure check at its first failing size (binary verdict exact)
    )


def _record(task: EvalTask, model: str, **kw: Any) -> TaskRecord:
    """A task record of a baseline run."""
    return TaskRecord(
        task.dataset, task.paper_concept, task.kind, model, task.task.sizes, task.instruction, task.seed, **kw
    )


@dataclass(frozen=True)
class GoldRun:
    """A task's gold run (shared by every variant), or why there is none."""

    task: EvalTask
    gold_call: str
    layout: Layout | None = None
    initial: Scene | None = None
    final: Scene | None = None
    error: str = ""
    seconds: float = 0.0

    def moved(self, world: WorldConfig) -> set[int]:
        """The gold structure's blocks."""
        assert self.initial is not None and self.final is not None
        return moved_ids(self.initial, self.final, world.edge / 4)


def gold_run_of(
    task: EvalTask, gold: Mapping[str, ConceptDef], config: EvalConfig, env: TabletopEnv | None
) -> GoldRun:
    """The gold program's run of a task (physics with `env`, else the lattice)."""
    t0 = time.perf_counter()
    world = config.world
    gold_call = task.gold_task().call_text()
    try:
        layout = layout_for(
            gold, parse_call(gold_call, gold), task.rng("layout"), world, config.n_distractors
        )
        run = (
            run_episode(gold, gold_call, layout, world, task.seed, env)
            if env is not None
            else run_lattice_episode(gold, gold_call, layout, world)
        )
    except (SpgError, ValueError) as err:
        return GoldRun(task, gold_call, error=str(err))
    return GoldRun(task, gold_call, layout, run.initial, run.final, seconds=time.perf_counter() - t0)


def _unscored(g: GoldRun, v: Variant) -> TaskRecord:
    """The record of a task without a gold run."""
    return _record(
        g.task, v.model, call="", gold_call=g.gold_call, iou=None, mse_e3=None, execution="none",
        gold_error=g.error, note="no gold run; not scored",
    )  # fmt: skip


def _scored(g: GoldRun, v: Variant, p: Prediction, world: WorldConfig, env: TabletopEnv | None) -> TaskRecord:
    """Place a prediction (physics or lattice) and score it against the gold run."""
    t0 = time.perf_counter()
    assert g.layout is not None and g.initial is not None and g.final is not None
    placements = world_targets(p, g.initial, g.layout.start, world.edge)
    final = (
        physics_final(env, g.layout, g.task.seed, placements)
        if env is not None
        else lattice_final(g.layout, placements, world)
    )
    final = relabel(g.initial, final, g.final, world.edge)
    s = score_state(g.initial, final, g.final, world.edge)
    note = (
        f"{v.discriminator} discriminator: score {p.plausibility:.2f}, {p.rejected} of {p.samples} samples ranked lower"
        if p.samples > 1
        else "one sample"
    )
    return _record(
        g.task, v.model, call=f"{len(p.moved_ids)} blocks placed", gold_call=g.gold_call, iou=s.iou,
        mse_e3=s.mse_e3, n_objects=s.n_objects, execution="physics" if env is not None else "lattice",
        note=note, seconds=g.seconds + time.perf_counter() - t0,
    )  # fmt: skip


def task_records(
    runs: Sequence[GoldRun],
    models: Mapping[str, NeuralBaseline],
    variants: Sequence[Variant],
    world: WorldConfig,
    env: TabletopEnv | None,
) -> list[TaskRecord]:
    """Every variant's record of every task: predictions batched per (model, variant), then scored."""
    preds: dict[tuple[int, str], Prediction] = {}
    for v in variants:
        for ds in sorted({g.task.dataset for g in runs}):
            idx = [i for i, g in enumerate(runs) if g.task.dataset == ds and not g.error]
            queries = []
            for i in idx:
                g = runs[i]
                assert g.layout is not None and g.initial is not None
                queries.append(
                    query_of(v, g.task.instruction, g.initial, g.layout, g.moved(world), world, g.task.seed)
                )
            for i, p in zip(idx, predict_many(models[ds], queries, v.discriminator)):
                preds[(i, v.model)] = p
    return [
        _unscored(g, v) if g.error else _scored(g, v, preds[(i, v.model)], world, env)
        for i, g in enumerate(runs)
        for v in variants
    ]


def evaluate_baseline(
    models: Mapping[str, NeuralBaseline],
    datasets: Sequence[str] = DATASETS,
    config: EvalConfig = EvalConfig(),
    options: BaselineEvalConfig = BaselineEvalConfig(),
    progress: object | None = None,
) -> tuple[MeasuredBaseline, ...]:
    """Measured rows (one per variant) on the datasets' test tasks; `models` maps dataset -> model."""
    t0 = time.perf_counter()
    datasets = tuple(d.upper() for d in datasets)
    missing = [d for d in datasets if d not in models]
    if missing:
        raise SpgError(f"no baseline model given for Dataset {', '.join(missing)}")
    variants = [VARIANTS[k] for k in options.variants]
    gold = paper_concepts()
    names = config.concepts or CURRICULUM
    tasks = all_tasks(datasets, config.per_size, config.seed, names)
    env = _open_env(config)
    try:
        runs = [gold_run_of(task, gold, config, env) for task in tasks]
        records = task_records(runs, models, variants, config.world, env)
    finally:
        if env is not None:
            env.close()
    accs: list[ConceptAccuracy] = []
    if options.accuracy:
        for d in (d for d in datasets if d != "III"):
            accs.extend(
                structure_accuracy(
                    d,
                    names,
                    models[d],
                    variants,
                    gold,
                    config.accuracy_sizes,
                    options.accuracy_seeds,
                    config.world,
                    config.n_distractors,
                    options.early_exit,
                )
            )
    seconds = time.perf_counter() - t0
    out = []
    for v in variants:
        mine = [r for r in records if r.name == v.model]
        acc_v = [a for a in accs if a.name == v.model]
        summaries = tuple(summarise(d, k, mine, acc_v) for d in datasets for k in CONCEPT_KINDS)
        training = {d: dict(models[d].training) for d in datasets}
        out.append(
            MeasuredBaseline(
                v.model,
                v.description,
                summaries,
                tuple(mine),
                tuple(acc_v),
                ACCURACY_LABEL if options.accuracy else "n/a",
                training,
                seconds,
                "physics" if env is not None else "lattice",
            )
        )
    return tuple(out)


def _open_env(config: EvalConfig) -> TabletopEnv | None:
    """A TabletopEnv when physics is on (and installed), else None (the lattice)."""
    from spg.eval.scoring import physics_available

    if not config.physics or not physics_available():
        return None
    from spg.world.tabletop import TabletopEnv

    return TabletopEnv(config.world)


def baseline_notes(rows: Sequence[MeasuredBaseline], models: Mapping[str, NeuralBaseline]) -> list[str]:
    """Report notes: that the rows are measured, how the models were trained, on how much data."""
    if not rows:
        return []
    out = [
        f"baseline rows {', '.join(r.model + ' (measured)' for r in rows)} are measured in this run on the "
        f"same test tasks ({rows[0].execution}), in {rows[0].seconds:.1f} s; "
        + "; ".join(f"{r.model}: {r.description}" for r in rows)
    ]
    seen: set[int] = set()
    for m in models.values():
        if id(m) in seen:
            continue
        seen.add(id(m))
        t = m.training
        used = ", ".join(k for k, v in models.items() if v is m)
        disc = t.get("discriminator")
        learned = (
            f"; its SD+G discriminator learned from {disc['states']} demonstration keyframes against perturbed "
            f"copies ({disc['examples_seen']} examples seen; held-out accuracy {disc['held_out_accuracy']})"
            if isinstance(disc, dict)
            else "; no learned discriminator (checkpoint version 1)"
        )
        out.append(
            f"baseline model for Dataset {used}: {m.path or 'in memory'}, trained on "
            f"{t.get('demonstrations')} learning demonstrations ({t.get('examples_seen')} examples seen) "
            f"in {t.get('seconds')} s" + learned
        )
    out.append(
        "baseline accuracy columns hold structure accuracy: the baseline has no program; the predicted "
        "structure must equal the gold one block for block (IoU >= 0.9) at every size 1..10"
    )
    return out

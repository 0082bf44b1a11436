"""Score the neural baseline on the test tasks of Datasets I, II, III, like spg.eval scores SPG.

Same tasks (spg.eval.tasks), same layouts (the gold program's layout from the task's own rng),
same gold run (PyBullet physics, or the lattice), same metric (spg.eval.metrics.score_state).
The baseline's predicted targets are placed block by block, lowest first, in the same simulator.
Blocks of one colour and shape are interchangeable, so before scoring the moved blocks are
matched to the gold structure's blocks of the same kind (nearest first): the baseline is not
penalised for picking another red cube than the gold program.

Program accuracy: the baseline has no program. Its column holds *structure accuracy*: the
predicted structure (lattice, no physics) matches the gold one block for block (IoU >= 0.9 each)
at every size 1..10 -- the same yardstick as program accuracy, applied to the output.
"""

from __future__ import annotations

import time
from collections import defaultdict
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from spg.baselines.checkpoint import NeuralBaseline
from spg.baselines.features import scene_example
from spg.baselines.predict import Prediction, predict
from spg.baselines.registry import REPORT_VARIANTS, VARIANTS, Variant
from spg.concepts import CURRICULUM, paper_concepts
from spg.core.errors import SpgError
from spg.core.types import Scene, box_iou
from spg.demos.synthetic import observe
from spg.demos.types import TaskSpec
from spg.eval.metrics import moved_ids, score_state
from spg.eval.results import KINDS, ConceptAccuracy, EvalConfig, MeasuredBaseline, TaskRecord, summarise
from spg.eval.tasks import DATASETS, EvalTask, all_tasks, concept_kind, dataset_name
from spg.lang import ConceptDef, parse_call
from spg.sketch import instruction_for
from spg.world.config import COLORS, SHAPES, WorldConfig
from spg.world.episode import Layout, layout_for, run_episode, run_lattice_episode
from spg.world.geometry import Camera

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


def _relabel(initial: Scene, final: Scene, gold: Scene, edge: float) -> Scene:
    """`final` with same-kind blocks renamed so the moved ones line up with the gold's moved ones."""
    tol = edge / 4
    mine, theirs = moved_ids(initial, final, tol), moved_ids(initial, gold, tol)
    kinds: dict[tuple[str, str], list[int]] = defaultdict(list)
    for o in final.objects:
        kinds[(o.color, o.shape)].append(o.id)
    perm: dict[int, int] = {}
    for ids in kinds.values():
        src = sorted(i for i in ids if i in mine)
        dst = sorted(i for i in ids if i in theirs)
        pairs = sorted(
            (
                float(np.linalg.norm(np.subtract(final.by_id(s).pose.position, gold.by_id(d).pose.position))),
                s,
                d,
            )
            for s in src
            for d in dst
        )
        m: dict[int, int] = {}
        for _, s, d in pairs:
            if s not in m and d not in m.values():
                m[s] = d
        rest_src = [i for i in ids if i not in m]
        rest_dst = [i for i in ids if i not in m.values()]
        keep = set(rest_src) & set(rest_dst)
        m.update({i: i for i in keep})
        m.update(zip([i for i in rest_src if i not in keep], [i for i in rest_dst if i not in keep]))
        perm.update(m)
    objs = [o for o in final.objects]
    renamed = [
        type(o)(perm[o.id], final.by_id(perm[o.id]).color, final.by_id(perm[o.id]).shape, o.box, o.pose)
        for o in objs
    ]
    return Scene(tuple(sorted(renamed, key=lambda o: o.id)))


def _table_z(start_z: float, world: WorldConfig) -> float:
    """z (edges, relative to the head's start) of a block resting on the table."""
    return (world.edge / 2 - start_z) / world.edge


def _predict(
    model: NeuralBaseline,
    v: Variant,
    instruction: str,
    initial: Scene,
    layout: Layout,
    gold_moved: set[int],
    world: WorldConfig,
    seed: int,
) -> Prediction:
    """The variant's prediction for one scene."""
    ex = scene_example(instruction, initial, layout.start, world.edge)
    grounded = frozenset(gold_moved) if v.grounder else None
    return predict(model, ex, _table_z(layout.start[2], world), grounded, v.samples, seed, v.discriminator)


def _world_targets(
    p: Prediction, initial: Scene, start: tuple[float, float, float], edge: float
) -> list[tuple[int, tuple[float, float, float]]]:
    """(id, world target) of the moved blocks, lowest first."""
    index = {o.id: k for k, o in enumerate(initial.objects)}
    out = []
    for i in p.moved_ids:
        rel = p.targets[index[i]]
        out.append((i, (start[0] + rel[0] * edge, start[1] + rel[1] * edge, start[2] + rel[2] * edge)))
    return sorted(out, key=lambda x: (x[1][2], x[0]))


def _lattice_final(
    layout: Layout, placements: Sequence[tuple[int, tuple[float, float, float]]], world: WorldConfig
) -> Scene:
    """The scene with blocks put exactly at their targets (no physics: nothing falls)."""
    positions = {b.id: b.position for b in layout.blocks}
    yaws = {b.id: b.yaw for b in layout.blocks}
    for i, target in placements:
        positions[i] = target
        yaws[i] = 0.0
    return observe(layout.blocks, positions, yaws, Camera(world.camera), world.edge)


def _physics_final(
    env: TabletopEnv, layout: Layout, seed: int, placements: Sequence[tuple[int, tuple[float, float, float]]]
) -> Scene:
    """Place the blocks one by one (lowest first) in PyBullet and observe the settled scene."""
    env.reset(seed=seed, blocks=layout.blocks)
    for i, target in placements:
        env.place(i, target)
    return env.observe()


def _record(task: EvalTask, model: str, **kw: Any) -> TaskRecord:
    """A task record of a baseline run."""
    return TaskRecord(
        task.dataset, task.paper_concept, task.kind, model, task.task.sizes, task.instruction, task.seed, **kw
    )


def _task_records(
    task: EvalTask,
    models: Mapping[str, NeuralBaseline],
    gold: Mapping[str, ConceptDef],
    variants: Sequence[Variant],
    config: EvalConfig,
    env: TabletopEnv | None,
) -> list[TaskRecord]:
    """Every variant's record for one task (the gold run shared)."""
    t0 = time.perf_counter()
    world = config.world
    gold_call = task.gold_task().call_text()
    model = models[task.dataset]
    try:
        layout = layout_for(
            gold, parse_call(gold_call, gold), task.rng("layout"), world, config.n_distractors
        )
        gold_run = (
            run_episode(gold, gold_call, layout, world, task.seed, env)
            if env is not None
            else run_lattice_episode(gold, gold_call, layout, world)
        )
    except (SpgError, ValueError) as err:
        return [
            _record(
                task,
                v.model,
                call="",
                gold_call=gold_call,
                iou=None,
                mse_e3=None,
                execution="none",
                gold_error=str(err),
                note="no gold run; not scored",
            )
            for v in variants
        ]
    gold_moved = moved_ids(gold_run.initial, gold_run.final, world.edge / 4)
    out = []
    for v in variants:
        p = _predict(model, v, task.instruction, gold_run.initial, layout, gold_moved, world, task.seed)
        placements = _world_targets(p, gold_run.initial, layout.start, world.edge)
        final = (
            _physics_final(env, layout, task.seed, placements)
            if env is not None
            else _lattice_final(layout, placements, world)
        )
        final = _relabel(gold_run.initial, final, gold_run.final, world.edge)
        s = score_state(gold_run.initial, final, gold_run.final, world.edge)
        out.append(
            _record(
                task,
                v.model,
                call=f"{len(p.moved_ids)} blocks placed",
                gold_call=gold_call,
                iou=s.iou,
                mse_e3=s.mse_e3,
                n_objects=s.n_objects,
                execution="physics" if env is not None else "lattice",
                note=(
                    f"{v.discriminator} discriminator: score {p.plausibility:.2f}, {p.rejected} of "
                    f"{p.samples} samples ranked lower"
                    if p.samples > 1
                    else "one sample"
                ),
                seconds=time.perf_counter() - t0,
            )
        )
    return out


def structure_accuracy(
    dataset: str,
    paper_concept: str,
    model: NeuralBaseline,
    v: Variant,
    gold: Mapping[str, ConceptDef],
    sizes: Sequence[int],
    seeds: Sequence[int],
    world: WorldConfig,
    n_distractors: int,
    early_exit: bool = False,
) -> ConceptAccuracy:
    """Fraction of sizes at which the predicted structure equals the gold one (lattice, every seed).

    early_exit: stop at the first failing size (the binary verdict stays exact; the fraction is
    then a lower bound, and the note says so).
    """
    failed: list[int] = []
    checked = 0
    for size in sizes:
        if early_exit and failed:
            break
        checked += 1
        ok = True
        for seed in seeds:
            rng = np.random.default_rng([7, seed, size, CURRICULUM.index(paper_concept)])
            colour, shape = COLORS[int(rng.integers(len(COLORS)))], SHAPES[int(rng.integers(len(SHAPES)))]
            gold_call = TaskSpec(paper_concept, (size,), colour, shape).call_text()
            layout = layout_for(gold, parse_call(gold_call, gold), rng, world, n_distractors)
            gold_run = run_lattice_episode(gold, gold_call, layout, world)
            instruction = instruction_for(
                TaskSpec(dataset_name(dataset, paper_concept), (size,), colour, shape), rng
            )
            gm = moved_ids(gold_run.initial, gold_run.final, world.edge / 4)
            p = _predict(model, v, instruction, gold_run.initial, layout, gm, world, seed)
            final = _lattice_final(
                layout, _world_targets(p, gold_run.initial, layout.start, world.edge), world
            )
            final = _relabel(gold_run.initial, final, gold_run.final, world.edge)
            mine = moved_ids(gold_run.initial, final, world.edge / 4)
            if mine != gm or any(
                box_iou(final.by_id(i).box.as_tuple(), gold_run.final.by_id(i).box.as_tuple()) < 0.9
                for i in gm
            ):
                ok = False
                break
        if not ok:
            failed.append(size)
    acc = (checked - len(failed)) / len(sizes) if sizes else 0.0
    note = "structure accuracy (no program)" + (
        f"; stopped at the first failing size: {acc:.2f} is a lower bound" if checked < len(sizes) else ""
    )
    return ConceptAccuracy(
        dataset, paper_concept, concept_kind(paper_concept), v.model, acc, tuple(failed), note
    )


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
    records: list[TaskRecord] = []
    try:
        for task in tasks:
            records.extend(_task_records(task, models, gold, variants, config, env))
    finally:
        if env is not None:
            env.close()
    accs: list[ConceptAccuracy] = []
    if options.accuracy:
        for d in (d for d in datasets if d != "III"):
            for v in variants:
                accs.extend(
                    structure_accuracy(
                        d,
                        c,
                        models[d],
                        v,
                        gold,
                        config.accuracy_sizes,
                        options.accuracy_seeds,
                        config.world,
                        config.n_distractors,
                        options.early_exit,
                    )
                    for c in names
                )
    seconds = time.perf_counter() - t0
    out = []
    for v in variants:
        mine = [r for r in records if r.name == v.model]
        acc_v = [a for a in accs if a.name == v.model]
        summaries = tuple(summarise(d, k, mine, acc_v) for d in datasets for k in KINDS)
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
    from spg.eval.evaluate import physics_available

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
        out.append(
            f"baseline model for Dataset {used}: {m.path or 'in memory'}, trained on "
            f"{t.get('demonstrations')} learning demonstrations ({t.get('examples_seen')} examples seen) "
            f"in {t.get('seconds')} s"
        )
    out.append(
        "baseline accuracy columns hold structure accuracy: the baseline has no program; the predicted "
        "structure must equal the gold one block for block (IoU >= 0.9) at every size 1..10"
    )
    return out

"""Structure accuracy: the baseline's stand-in for program accuracy (it has no program).

The predicted structure (lattice, no physics) must equal the gold one block for block (IoU >= 0.9
each, after same-kind blocks are matched) at every size, for every seed -- the yardstick of
program accuracy, applied to the output. Sizes are checked in rounds, every concept and variant
still standing predicted in one batch per round; with early exit a (concept, variant) leaves at
its first failing size.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from spg.baselines.checkpoint import NeuralBaseline
from spg.baselines.evaluate_scenes import lattice_final, query_of, relabel, world_targets
from spg.baselines.predict import predict_many
from spg.baselines.registry import Variant
from spg.concepts import CURRICULUM
from spg.core.types import Scene, box_iou
from spg.demos.episode import Layout, layout_for, run_lattice_episode
from spg.eval.metrics import moved_ids
from spg.eval.results import ConceptAccuracy
from spg.eval.tasks import concept_kind, dataset_name
from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, parse_call
from spg.sketch import instruction_for
from spg.world.config import COLORS, SHAPES, WorldConfig


@dataclass(frozen=True)
class _Case:
    """One (concept, size, seed) scene: its instruction, layout and gold run."""

    concept: str
    size: int
    seed: int
    instruction: str
    layout: Layout
    initial: Scene
    final: Scene


def _case(
    dataset: str,
    concept: str,
    size: int,
    seed: int,
    gold: Mapping[str, ConceptDef],
    world: WorldConfig,
    n_distractors: int,
) -> _Case:
    """The seeded scene of a concept at a size (the same for every variant)."""
    rng = np.random.default_rng([7, seed, size, CURRICULUM.index(concept)])
    colour, shape = COLORS[int(rng.integers(len(COLORS)))], SHAPES[int(rng.integers(len(SHAPES)))]
    gold_call = TaskSpec(concept, (size,), colour, shape).call_text()
    layout = layout_for(gold, parse_call(gold_call, gold), rng, world, n_distractors)
    run = run_lattice_episode(gold, gold_call, layout, world)
    instruction = instruction_for(TaskSpec(dataset_name(dataset, concept), (size,), colour, shape), rng)
    return _Case(concept, size, seed, instruction, layout, run.initial, run.final)


def _matches(
    case: _Case, targets: Sequence[tuple[int, tuple[float, float, float]]], world: WorldConfig
) -> bool:
    """The predicted structure equals the gold one block for block."""
    final = relabel(case.initial, lattice_final(case.layout, targets, world), case.final, world.edge)
    gm = moved_ids(case.initial, case.final, world.edge / 4)
    if moved_ids(case.initial, final, world.edge / 4) != gm:
        return False
    mine, theirs = {o.id: o for o in final.objects}, {o.id: o for o in case.final.objects}
    return all(box_iou(mine[i].box.as_tuple(), theirs[i].box.as_tuple()) >= 0.9 for i in gm)


def structure_accuracy(
    dataset: str,
    concepts: Sequence[str],
    model: NeuralBaseline,
    variants: Sequence[Variant],
    gold: Mapping[str, ConceptDef],
    sizes: Sequence[int],
    seeds: Sequence[int],
    world: WorldConfig,
    n_distractors: int,
    early_exit: bool = False,
) -> list[ConceptAccuracy]:
    """Per (variant, concept): the fraction of sizes at which the prediction equals the gold structure.

    early_exit: stop a (concept, variant) at its first failing size (the binary verdict stays
    exact; the fraction is then a lower bound, and the note says so).
    """
    failed: dict[tuple[str, str], list[int]] = {(v.model, c): [] for v in variants for c in concepts}
    checked: dict[tuple[str, str], int] = {key: 0 for key in failed}
    for size in sizes:
        alive = [(v, c) for v in variants for c in concepts if not (early_exit and failed[(v.model, c)])]
        if not alive:
            break
        cases = {
            c: [_case(dataset, c, size, s, gold, world, n_distractors) for s in seeds]
            for c in {c for _, c in alive}
        }
        for v in variants:
            mine = [c for w, c in alive if w is v]
            flat = [case for c in mine for case in cases[c]]
            queries = [
                query_of(
                    v,
                    k.instruction,
                    k.initial,
                    k.layout,
                    moved_ids(k.initial, k.final, world.edge / 4),
                    world,
                    k.seed,
                )
                for k in flat
            ]
            preds = predict_many(model, queries, v.discriminator)
            ok: dict[str, bool] = {c: True for c in mine}
            for k, p in zip(flat, preds):
                ok[k.concept] = ok[k.concept] and _matches(
                    k, world_targets(p, k.initial, k.layout.start, world.edge), world
                )
            for c in mine:
                checked[(v.model, c)] += 1
                if not ok[c]:
                    failed[(v.model, c)].append(size)
    out = []
    for v in variants:
        for c in concepts:
            fails, n = failed[(v.model, c)], checked[(v.model, c)]
            acc = (n - len(fails)) / len(sizes) if sizes else 0.0
            note = "structure accuracy (no program)" + (
                f"; stopped at the first failing size: {acc:.2f} is a lower bound" if n < len(sizes) else ""
            )
            out.append(ConceptAccuracy(dataset, c, concept_kind(c), v.model, acc, tuple(fails), note))
    return out

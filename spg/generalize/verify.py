"""Verification by execution: run a candidate on a demonstration's initial scene, compare placements.

The candidate runs on the analytic lattice world built from the demonstration's first keyframe
(objects, positions, head start); its placements, in order, are compared step by step with the
boxes the demonstration placed (`placement_steps`), by depth-aware box IoU.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Mapping

from spg.core.types import Box, box_similarity
from spg.ground.alignment import placement_steps
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, InterpreterConfig, parse_call
from spg.lang.builder import ObjectInfo
from spg.world.config import WorldConfig
from spg.world.geometry import Camera
from spg.world.lattice import LatticeBuilder


@dataclass(frozen=True)
class VerifyConfig:
    """How placements are compared.

    `full_credit`: a placement whose similarity to the demonstrated box reaches this earns full
    credit (box jitter of ~10% of an edge gives ~0.65-0.9, a neighbouring cell <= ~0.25);
    below it the credit is similarity / full_credit. Unsupported placements earn nothing.
    """

    full_credit: float = 0.5
    world: WorldConfig = field(default_factory=WorldConfig)
    max_steps: int = 100_000


@dataclass(frozen=True)
class DemoScore:
    """How well one execution explains one demonstration."""

    score: float
    placed: int
    expected: int
    error: str = ""


def scene_builder(demo: Demonstration, world: WorldConfig) -> LatticeBuilder:
    """A lattice world holding the demonstration's initial objects, with its head start."""
    objs = [ObjectInfo(o.id, o.color, o.shape) for o in demo.initial.objects]
    positions = {o.id: o.pose.position for o in demo.initial.objects}
    return LatticeBuilder(
        objs, positions, demo.start_head, demo.edge, (world.table_half_x, world.table_half_y)
    )


def _credit(sim: float, full: float) -> float:
    """Credit for one placement: similarity scaled so that `full` earns 1."""
    return min(1.0, sim / full) if full > 0 else sim


def _best_matching(got: list[tuple[Box, bool]], want: list[Box], edge: float, full: float) -> float:
    """Summed credit of the best one-to-one matching inside one demonstration step."""
    if not got or not want:
        return 0.0
    best = 0.0
    for perm in itertools.permutations(range(len(got)), min(len(got), len(want))):
        total = sum(
            _credit(box_similarity(got[g][0], want[w], edge), full) if got[g][1] else 0.0
            for w, g in enumerate(perm)
        )
        best = max(best, total)
    return best


def score_placements(
    placed: list[tuple[Box, bool]],
    demo: Demonstration,
    full_credit: float,
    steps: list[list[Box]] | None = None,
) -> DemoScore:
    """Compare executed (box, supported) placements in order with the demonstration's steps."""
    steps = placement_steps(demo) if steps is None else steps
    expected = sum(len(s) for s in steps)
    total, k = 0.0, 0
    for step in steps:
        group = placed[k : k + len(step)]
        k += len(step)
        total += _best_matching(group, step, demo.edge, full_credit)
    denom = max(expected, len(placed))
    return DemoScore(total / denom if denom else 1.0, len(placed), expected)


def run_on_demo(
    concepts: Mapping[str, ConceptDef],
    name: str,
    task: TaskSpec,
    demo: Demonstration,
    config: VerifyConfig,
    steps: list[list[Box]] | None = None,
) -> DemoScore:
    """Execute `name(task sizes, filter(colour, shape))` on the demonstration's scene and score it."""
    steps = placement_steps(demo) if steps is None else steps
    builder = scene_builder(demo, config.world)
    camera = Camera(config.world.camera)
    interp = Interpreter(concepts, builder, InterpreterConfig(max_steps=config.max_steps))
    expected = sum(len(s) for s in steps)
    try:
        trace = interp.run(parse_call(task.call_text(name), concepts))
        records = trace.placements
        error = ""
    except ExecutionError as err:
        records = tuple(interp.placements)
        error = str(err)
    placed = [(camera.box_of_block(r.final, demo.edge), r.supported) for r in records]
    result = score_placements(placed, demo, config.full_credit, steps)
    if error:  # the failed step counts as one more wrong placement
        credit = result.score * max(expected, len(placed))
        return DemoScore(credit / max(expected, len(placed) + 1), len(placed), expected, error)
    return result

"""How well a trained baseline fits demonstrations: per-block error (edges) and IoU of its scenes.

`fit` predicts every demonstration's scene with the blocks of its structure given (the grounded
denoiser, one diffusion sample per scene, seeded) and compares the result with the scene the
demonstration ends in:

* error: the mean distance, in block edges, between a structure block's predicted and
  demonstrated target, after the predicted blocks are matched to the demonstrated ones (blocks of
  one kind are interchangeable: a minimum-cost assignment, scipy's linear_sum_assignment);
* IoU: the predicted final scene (blocks put exactly at their targets, the lattice) scored against
  the demonstration's last keyframe with spg.eval.metrics.score_state, the metric of the test rows.

The training record reports both on the training and validation split of the demonstrations; the
stopping rule watches the validation error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment

from spg.baselines.checkpoint import NeuralBaseline
from spg.baselines.evaluate_scenes import relabel
from spg.baselines.features import Example
from spg.baselines.predict import Query, predict_many
from spg.core.types import BlockSpec
from spg.demos.synthetic import observe
from spg.eval.metrics import score_state
from spg.ground.demonstration import Demonstration
from spg.world.geometry import Camera

SEED = 12345  # the diffusion noise of the fit check (fixed: the same scenes give the same numbers)


@dataclass(frozen=True)
class Fit:
    """Mean per-block error (edges) and mean IoU over some demonstrations' scenes."""

    error: float
    iou: float
    n: int

    def to_dict(self) -> dict[str, float | int]:
        """JSON-able form (rounded)."""
        return {"error_edges": round(self.error, 4), "iou": round(self.iou, 4), "n": self.n}


def matched_error(pred: np.ndarray, true: np.ndarray) -> float:
    """Mean distance (edges) between two sets of positions (k, 3) under the best one-to-one matching."""
    if len(true) == 0:
        return 0.0
    cost = np.linalg.norm(pred[:, None, :] - true[None, :, :], axis=2)
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].mean())


def _table_z(demo: Demonstration) -> float:
    """z (edges, relative to the head's start) of a block resting on the table."""
    return (demo.edge / 2 - demo.start_head[2]) / demo.edge


def _yaw(q: tuple[float, float, float, float]) -> float:
    """Yaw of a quaternion (x, y, z, w)."""
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def scene_iou(demo: Demonstration, example: Example, targets: np.ndarray) -> float:
    """IoU of the demonstration's scene with the structure's blocks (example.moved) put at `targets`
    (edges from the head's start, one row per object of `example`) against its last keyframe
    (spg.eval.metrics)."""
    first, last = demo.keyframes[0], demo.keyframes[-1]
    blocks = [
        BlockSpec(o.id, o.color, o.shape, o.pose.position, _yaw(o.pose.orientation)) for o in first.objects
    ]
    start = np.asarray(demo.start_head, dtype=np.float64)
    at: dict[int, tuple[float, float, float]] = {}
    for k, i in enumerate(example.ids):
        if not example.moved[k]:
            continue  # only the structure's blocks are placed; the others stay where the scene has them
        x, y, z = (float(v) for v in start + targets[k] * demo.edge)
        at[i] = (x, y, z)
    positions = {b.id: at.get(b.id, b.position) for b in blocks}
    yaws = {b.id: b.yaw for b in blocks}
    camera = Camera(_camera_config())
    initial = observe(blocks, {b.id: b.position for b in blocks}, yaws, camera, demo.edge)
    final = observe(blocks, positions, yaws, camera, demo.edge)
    final = relabel(initial, final, last, demo.edge)
    return score_state(initial, final, last, demo.edge).iou


def _camera_config():  # type: ignore[no-untyped-def]
    """The default world's camera (the one demonstrations are recorded with)."""
    from spg.world.config import WorldConfig

    return WorldConfig().camera


def fit(
    model: NeuralBaseline,
    demos: Sequence[Demonstration],
    examples: Sequence[Example],
    iou: bool = True,
) -> Fit:
    """Per-block error and (iou) scene IoU of the grounded model on these demonstrations' scenes."""
    if not examples:
        return Fit(float("nan"), float("nan"), 0)
    queries = [
        Query(
            e,
            _table_z(d),
            frozenset(i for i, m in zip(e.ids, e.moved) if m),
            1,
            SEED + k,
        )
        for k, (d, e) in enumerate(zip(demos, examples))
    ]
    preds = predict_many(model, queries, "analytic")
    errors, ious = [], []
    for d, e, p in zip(demos, examples, preds):
        errors.append(matched_error(p.targets[e.moved], e.targets[e.moved]))
        if iou:
            ious.append(scene_iou(d, e, p.targets))
    return Fit(float(np.mean(errors)), float(np.mean(ious)) if ious else float("nan"), len(examples))


def recoloured(examples: Sequence[Example], seed: int = 0) -> list[Example]:
    """The examples built with blocks of another colour and shape: the instruction says so and the
    scene's blocks of the demonstrated and the new kind are exchanged (augment.swap_kinds) -- the
    audit's shortcut check: a model keyed on attributes fails it."""
    import dataclasses

    from spg.baselines.augment import swap_kinds, task_of
    from spg.ground.demonstration import TaskSpec
    from spg.sketch.phrasing import instruction_for
    from spg.world.config import COLORS, SHAPES

    rng = np.random.default_rng(seed)
    out = []
    for e in examples:
        task = task_of(e.instruction)
        if task is None:
            out.append(e)
            continue
        colour = str(rng.choice([c for c in COLORS if c != task.color]))
        shape = str(rng.choice([s for s in SHAPES if s != task.shape]))
        text = instruction_for(TaskSpec(task.concept, task.sizes, colour, shape), rng)
        swapped = swap_kinds(e, (task.color, task.shape), (colour, shape))
        out.append(dataclasses.replace(swapped, instruction=text))
    return out


def relaid(examples: Sequence[Example], seed: int = 0, jitter: float = 2.0) -> list[Example]:
    """The examples with their initial positions permuted among the scene's blocks and shifted in
    x, y by up to `jitter` edges (targets of the structure kept; the others follow their block)."""
    import dataclasses

    rng = np.random.default_rng(seed)
    out = []
    for e in examples:
        pos = e.positions[rng.permutation(len(e.ids))].copy()
        pos[:, :2] += rng.uniform(-jitter, jitter, size=(len(e.ids), 2))
        targets = np.where(e.moved[:, None], e.targets, pos)
        out.append(dataclasses.replace(e, positions=pos, targets=targets))
    return out

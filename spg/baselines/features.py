"""Tensors of the neural baseline: language tokens, object tokens, target positions.

Positions are expressed relative to the head's start (the task's anchor, which the learner reads
too) in units of the block edge, so a structure is the same set of numbers wherever it is built.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from spg.core.types import Scene, Vec3
from spg.ground.demonstration import Demonstration
from spg.sketch.parser import normalise_text
from spg.sketch.words import NUMBER_WORDS, number_value
from spg.world.config import COLORS, HELD_OUT_COLORS, SHAPES

PAD, UNK = "<pad>", "<unk>"
ATTR_COLORS: tuple[str, ...] = (UNK, *COLORS, *HELD_OUT_COLORS)
ATTR_SHAPES: tuple[str, ...] = (UNK, *SHAPES)
MAX_WORDS = 24
MOVE_TOLERANCE = 0.25  # edges: a block that moved further than this is part of the structure


def words(instruction: str) -> list[str]:
    """The instruction's words, normalised as the sketch parser normalises them.

    The tokenizer's only world knowledge: number words are written as digits ("three" -> "3")
    and underscores split words ("arch_bridge" -> "arch", "bridge").
    """
    text = normalise_text(instruction).replace("_", " ")
    out = []
    for w in text.split():
        w = w.strip(".,;:!?()")
        if w:
            out.append(str(number_value(w)) if w in NUMBER_WORDS[1:] else w)
    return out[:MAX_WORDS]


def build_vocab(instructions: Iterable[str]) -> tuple[str, ...]:
    """PAD, UNK and every word of the training instructions, sorted (deterministic)."""
    seen = sorted({w for text in instructions for w in words(text)})
    return (PAD, UNK, *seen)


def encode_words(instruction: str, vocab: Sequence[str]) -> list[int]:
    """Word indices (UNK for words never seen in training)."""
    index = {w: i for i, w in enumerate(vocab)}
    return [index.get(w, 1) for w in words(instruction)] or [1]


@dataclass(frozen=True)
class Example:
    """One scene to rearrange: instruction, objects (attributes, positions), which move and where.

    `positions` and `targets` are (n, 3) arrays in edges relative to the head's start; `moved`
    marks the blocks of the structure; `targets` of unmoved blocks equal their positions;
    `order` (n,) is each moved block's slot 0, 1, ... (training: the order the demonstration
    placed them in; prediction: scene order, since blocks of one kind are interchangeable), -1
    for the others.
    """

    instruction: str
    ids: tuple[int, ...]
    colors: tuple[int, ...]
    shapes: tuple[int, ...]
    positions: np.ndarray
    moved: np.ndarray
    targets: np.ndarray
    order: np.ndarray | None = None

    def slots(self) -> np.ndarray:
        """`order`, or scene order of the moved blocks when none was recorded; -1 for unmoved."""
        if self.order is not None:
            return self.order
        ranks = np.cumsum(self.moved.astype(np.int64)) - 1
        return np.where(self.moved, ranks, -1)


def _index(values: Sequence[str], value: str) -> int:
    """Index of an attribute value, 0 (UNK) when unknown."""
    return values.index(value) if value in values else 0


def scene_arrays(scene: Scene, start: Vec3, edge: float) -> tuple[tuple[int, ...], np.ndarray]:
    """Object ids and their positions in edges relative to `start`."""
    ids = tuple(o.id for o in scene.objects)
    pos = np.array([o.pose.position for o in scene.objects], dtype=np.float64).reshape(-1, 3)
    return ids, (pos - np.asarray(start, dtype=np.float64)) / edge


def scene_example(instruction: str, scene: Scene, start: Vec3, edge: float) -> Example:
    """An example to predict for (nothing known about what moves)."""
    ids, pos = scene_arrays(scene, start, edge)
    return Example(
        instruction,
        ids,
        tuple(_index(ATTR_COLORS, o.color) for o in scene.objects),
        tuple(_index(ATTR_SHAPES, o.shape) for o in scene.objects),
        pos,
        np.zeros(len(ids), dtype=bool),
        pos.copy(),
    )


def demo_example(demo: Demonstration) -> Example:
    """A training example: the initial keyframe, and where each block is in the last keyframe."""
    first, last = demo.keyframes[0], demo.keyframes[-1]
    base = scene_example(demo.instruction, first, demo.start_head, demo.edge)
    _, final = scene_arrays(last, demo.start_head, demo.edge)
    by_id = {i: k for k, i in enumerate(scene_arrays(last, demo.start_head, demo.edge)[0])}
    targets = np.array([final[by_id[i]] for i in base.ids]).reshape(-1, 3)
    moved = np.linalg.norm(targets - base.positions, axis=1) > MOVE_TOLERANCE
    placed_at = np.full(len(base.ids), len(demo.keyframes), dtype=np.int64)
    for k, frame in enumerate(demo.keyframes[1:], start=1):
        ids, pos = scene_arrays(frame, demo.start_head, demo.edge)
        at = dict(zip(ids, pos))
        for j, i in enumerate(base.ids):
            if (
                placed_at[j] == len(demo.keyframes)
                and np.linalg.norm(at[i] - base.positions[j]) > MOVE_TOLERANCE
            ):
                placed_at[j] = k
    order = np.full(len(base.ids), -1, dtype=np.int64)
    placed = sorted((int(placed_at[j]), j) for j in range(len(base.ids)) if moved[j])
    for slot, (_, j) in enumerate(placed):
        order[j] = slot
    return Example(
        base.instruction, base.ids, base.colors, base.shapes, base.positions, moved, targets, order
    )

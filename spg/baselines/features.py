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

PAD, UNK, NUM = "<pad>", "<unk>", "<num>"
ATTR_COLORS: tuple[str, ...] = (UNK, *COLORS, *HELD_OUT_COLORS)
ATTR_SHAPES: tuple[str, ...] = (UNK, *SHAPES)
MAX_WORDS = 24
MOVE_TOLERANCE = 0.25  # edges: a block that moved further than this is part of the structure


NAME_DIGITS = "_"  # marks the digits of an underscore-joined name ("513_lanogaid" -> "_513", "lanogaid")


def words(instruction: str) -> list[str]:
    """The instruction's words, normalised as the sketch parser normalises them.

    The tokenizer's only world knowledge: number words are written as digits ("three" -> "3")
    and underscores split words ("arch_bridge" -> "arch", "bridge"); the digits of such a name are
    a word, not a number ("diagonal_315" -> "diagonal", "_315"): read as values, Dataset II's
    "513_lanogaid", "522_lanogaid" and "531_lanogaid" were three nearly equal numbers, one concept.
    """
    out = []
    for raw in normalise_text(instruction).split():
        parts = [p.strip(".,;:!?()") for p in raw.split("_")]
        joined = len([p for p in parts if p]) > 1
        for w in parts:
            if not w:
                continue
            if joined and w.isdigit():
                out.append(NAME_DIGITS + w)
            else:
                out.append(str(number_value(w)) if w in NUMBER_WORDS[1:] else w)
    return out[:MAX_WORDS]


def _known(w: str, index: dict[str, int]) -> str:
    """A name's digits as the vocabulary knows them: the word ("_315"), or, in a vocabulary built
    before names kept their digits as words (checkpoints of 2026-12-23 and earlier), the number."""
    return w[len(NAME_DIGITS) :] if w.startswith(NAME_DIGITS) and w not in index else w


def build_vocab(instructions: Iterable[str], numbers: bool = True) -> tuple[str, ...]:
    """PAD, UNK (, NUM) and every word of the training instructions, sorted (deterministic).

    numbers: digits are read as values (one NUM token carrying the number, see encode_numbers), so
    a size never seen in training (6..10 of Dataset III) is a number, not an unknown word.
    """
    seen = sorted({w for text in instructions for w in words(text) if not (numbers and w.isdigit())})
    return (PAD, UNK, NUM, *seen) if numbers else (PAD, UNK, *seen)


def encode_words(instruction: str, vocab: Sequence[str]) -> list[int]:
    """Word indices (UNK for words never seen in training; NUM for numbers when the vocabulary has it)."""
    index = {w: i for i, w in enumerate(vocab)}
    num = index.get(NUM)
    known = [_known(w, index) for w in words(instruction)]
    return [num if num is not None and w.isdigit() else index.get(w, 1) for w in known] or [1]


def encode_numbers(instruction: str, vocab: Sequence[str] = ()) -> list[float]:
    """Each word's value as a number (0 for words that are not numbers), aligned with encode_words."""
    index = {w: i for i, w in enumerate(vocab)}
    known = [_known(w, index) for w in words(instruction)]
    return [float(w) if w.isdigit() else 0.0 for w in known] or [0.0]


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


def only_moved(e: Example) -> Example:
    """The example cut to the blocks that move (what a denoiser without scene context sees)."""
    keep = np.flatnonzero(e.moved)
    return Example(
        e.instruction,
        tuple(e.ids[k] for k in keep),
        tuple(e.colors[k] for k in keep),
        tuple(e.shapes[k] for k in keep),
        e.positions[keep],
        e.moved[keep],
        e.targets[keep],
        None if e.order is None else e.order[keep],
    )

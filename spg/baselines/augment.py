"""Training-data augmentation of the neural baseline: paraphrased instructions, scenes re-laid.

The 45 learning demonstrations of Dataset I show each (concept, size) once, in one phrasing and
one colour and shape. Without augmentation the model keys on those (an audit measured it:
recolouring a training scene's structure raised its error from 0.08 to 1.96 edges; a test task
given its training instruction scored 0.57 IoU instead of 0.31). The augmentations here remove
what the targets do not depend on:

* paraphrases: the instruction re-phrased by the sketch grammar's generator
  (spg.sketch.phrasing.instruction_for, the templates the test instructions come from too), the
  demonstration's concept and sizes kept -- read back from its instruction by the sketch parser;
* colour and shape: the paraphrase names a random colour and shape and the scene's blocks of the
  demonstrated kind and of the named kind are exchanged (`swap_kinds`): which blocks make the
  structure follows the words, where it goes does not depend on what its blocks look like (the
  grounded denoiser does not see colour or shape at all, spg.baselines.model.ModelConfig);
* initial positions permuted among the scene's blocks and jittered (`relay_scene`): the targets
  are relative to the head's start and do not depend on where the blocks lie.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np
import torch

from spg.baselines.batching import Batch
from spg.baselines.features import ATTR_COLORS, ATTR_SHAPES, Example
from spg.baselines.model import POSITION_SCALE
from spg.ground.demonstration import TaskSpec
from spg.sketch.parser import parse_instruction
from spg.sketch.phrasing import instruction_for
from spg.sketch.types import SketchError
from spg.world.config import COLORS, SHAPES


def task_of(instruction: str) -> TaskSpec | None:
    """The task an instruction asks for (the sketch parser), or None when it cannot be read."""
    try:
        return parse_instruction(instruction).to_task()
    except (SketchError, ValueError):
        return None


def paraphrases(instruction: str, k: int, rng: np.random.Generator, random_attributes: bool) -> list[str]:
    """The instruction and k - 1 paraphrases (same concept and sizes; with random_attributes, random
    colour and shape words). An instruction the grammar cannot read is kept as it is, k times."""
    return [text for text, _ in _phrasings(instruction, task_of(instruction), k, rng, random_attributes)]


def _phrasings(
    instruction: str, task: TaskSpec | None, k: int, rng: np.random.Generator, random_attributes: bool
) -> list[tuple[str, TaskSpec | None]]:
    """`paraphrases` with the task each one says."""
    if task is None or k <= 1:
        return [(instruction, task)] * max(k, 1)
    out: list[tuple[str, TaskSpec | None]] = [(instruction, task)]
    for _ in range(k - 1):
        t = task
        if random_attributes:
            colour, shape = COLORS[int(rng.integers(len(COLORS)))], SHAPES[int(rng.integers(len(SHAPES)))]
            t = TaskSpec(task.concept, task.sizes, colour, shape)
        try:
            out.append((instruction_for(t, rng), t))
        except ValueError:
            out.append((instruction, task))
    return out


def swap_kinds(e: Example, old: tuple[str, str], new: tuple[str, str]) -> Example:
    """The scene with the blocks of kind `old` (colour, shape) and those of kind `new` exchanged --
    what the scene would be had the demonstration used `new` blocks (every block stays one of a
    kind: the instruction's blocks are still the ones of its colour and shape)."""
    if old == new or old[0] not in ATTR_COLORS or old[1] not in ATTR_SHAPES:
        return e
    o = (ATTR_COLORS.index(old[0]), ATTR_SHAPES.index(old[1]))
    n = (ATTR_COLORS.index(new[0]), ATTR_SHAPES.index(new[1]))
    kinds = [n if (c, s) == o else o if (c, s) == n else (c, s) for c, s in zip(e.colors, e.shapes)]
    return dataclasses.replace(e, colors=tuple(c for c, _ in kinds), shapes=tuple(s for _, s in kinds))


def expand(
    examples: Sequence[Example], k: int, rng: np.random.Generator, random_attributes: bool
) -> list[Example]:
    """Every example k times, each copy with its own phrasing (rows i * k .. i * k + k - 1); with
    random_attributes the phrasing names a random colour and shape and the scene's blocks of the
    demonstrated kind and of the named one are exchanged (swap_kinds)."""
    out: list[Example] = []
    for e in examples:
        task = task_of(e.instruction)
        for text, said in _phrasings(e.instruction, task, k, rng, random_attributes):
            copy = dataclasses.replace(e, instruction=text)
            if random_attributes and task is not None and said is not None:
                copy = swap_kinds(copy, (task.color, task.shape), (said.color, said.shape))
            out.append(copy)
    return out


def relay_scene(b: Batch, jitter: float, dropout: float, gen: torch.Generator, permute: bool = True) -> Batch:
    """Initial positions permuted (permute) among each scene's blocks and shifted in x, y by up to
    `jitter` edges; blocks outside the structure left out with probability `dropout`."""
    real = b.mask
    pos = b.positions
    if permute:
        keys = torch.rand(real.shape, generator=gen).masked_fill(~real, 2.0)
        perm = keys.argsort(dim=1)  # real objects (a prefix of each row) permuted among themselves
        pos = b.positions.gather(1, perm[..., None].expand_as(b.positions))
    shift = (torch.rand(pos.shape, generator=gen) * 2 - 1) * (jitter / POSITION_SCALE)
    shift[..., 2] = 0.0
    pos = torch.where(real[..., None], pos + shift, b.positions)
    drop = (torch.rand(real.shape, generator=gen) < dropout) & ~b.moved
    return dataclasses.replace(b, positions=pos, mask=real & ~drop)

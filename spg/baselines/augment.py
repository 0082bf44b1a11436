"""Training-data augmentation of the neural baseline: paraphrased instructions, scenes re-laid.

The 45 learning demonstrations of Dataset I show each (concept, size) once, in one phrasing and
one colour and shape. Without augmentation the model keys on those (an audit measured it:
recolouring a training scene's structure raised its error from 0.08 to 1.96 edges; a test task
given its training instruction scored 0.57 IoU instead of 0.31). The augmentations here remove
what the targets do not depend on:

* paraphrases: the instruction re-phrased by the sketch grammar's generator
  (spg.sketch.phrasing.instruction_for, the templates the test instructions come from too), the
  demonstration's concept and sizes kept -- read back from its instruction by the sketch parser;
* for the denoiser (which is told the blocks to move), the colour and shape words of the
  paraphrase are random: where a structure goes does not depend on what its blocks look like;
* initial positions permuted among the scene's blocks and jittered (`relay_scene`): the targets
  are relative to the head's start and do not depend on where the blocks lie.
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np
import torch

from spg.baselines.batching import Batch
from spg.baselines.features import Example
from spg.baselines.model import POSITION_SCALE
from spg.demos.types import TaskSpec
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
    task = task_of(instruction)
    if task is None or k <= 1:
        return [instruction] * max(k, 1)
    out = [instruction]
    for _ in range(k - 1):
        t = task
        if random_attributes:
            colour, shape = COLORS[int(rng.integers(len(COLORS)))], SHAPES[int(rng.integers(len(SHAPES)))]
            t = TaskSpec(task.concept, task.sizes, colour, shape)
        try:
            out.append(instruction_for(t, rng))
        except ValueError:
            out.append(instruction)
    return out


def expand(
    examples: Sequence[Example], k: int, rng: np.random.Generator, random_attributes: bool
) -> list[Example]:
    """Every example k times, each copy with its own phrasing (rows i * k .. i * k + k - 1)."""
    out: list[Example] = []
    for e in examples:
        out.extend(
            dataclasses.replace(e, instruction=text)
            for text in paraphrases(e.instruction, k, rng, random_attributes)
        )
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

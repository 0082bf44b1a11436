"""Examples -> padded tensors for the StructDiffusion-style transformer."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import torch

from spg.baselines.features import Example, encode_numbers, encode_words
from spg.baselines.model import MAX_RANK, POSITION_SCALE, TARGET_SCALE


@dataclass(frozen=True)
class Batch:
    """Padded tensors of several examples (see StructTransformer.forward for the shapes)."""

    words: torch.Tensor
    colors: torch.Tensor
    shapes: torch.Tensor
    positions: torch.Tensor
    moved: torch.Tensor
    targets: torch.Tensor  # scaled by TARGET_SCALE, relative to the head's start
    mask: torch.Tensor
    rank: torch.Tensor  # (B, N) each moved block's slot (Example.slots), else 0
    values: torch.Tensor  # (B, W) each word's number (0: not a number)

    def rows(self, idx: torch.Tensor) -> Batch:
        """The batch of rows `idx` (repeats allowed), trimmed to their longest words and objects."""
        words, mask = self.words[idx], self.mask[idx]
        w = max(int((words != 0).sum(1).max()), 1) if len(idx) else 1
        n = max(int(mask.sum(1).max()), 1) if len(idx) else 1
        return Batch(
            words[:, :w], self.colors[idx, :n], self.shapes[idx, :n], self.positions[idx, :n],
            self.moved[idx, :n], self.targets[idx, :n], mask[:, :n], self.rank[idx, :n],
            self.values[idx, :w],
        )  # fmt: skip

    def repeat(self, k: int) -> Batch:
        """Every example k times (for drawing k samples at once)."""
        return Batch(*(x.repeat_interleave(k, dim=0) for x in self.__dict__.values()))


def collate(examples: Sequence[Example], vocab: Sequence[str]) -> Batch:
    """Pad words and objects to the longest example."""
    b = len(examples)
    toks = [encode_words(e.instruction, vocab) for e in examples]
    w = max(len(t) for t in toks)
    n = max(max(len(e.ids) for e in examples), 1)
    words = torch.zeros(b, w, dtype=torch.long)
    values = torch.zeros(b, w)
    colors = torch.zeros(b, n, dtype=torch.long)
    shapes = torch.zeros(b, n, dtype=torch.long)
    positions = torch.zeros(b, n, 3)
    moved = torch.zeros(b, n, dtype=torch.bool)
    targets = torch.zeros(b, n, 3)
    mask = torch.zeros(b, n, dtype=torch.bool)
    rank = torch.zeros(b, n, dtype=torch.long)
    for i, (e, t) in enumerate(zip(examples, toks)):
        k = len(e.ids)
        words[i, : len(t)] = torch.tensor(t)
        values[i, : len(t)] = torch.tensor(encode_numbers(e.instruction, vocab)[: len(t)])
        colors[i, :k] = torch.tensor(e.colors)
        shapes[i, :k] = torch.tensor(e.shapes)
        positions[i, :k] = torch.from_numpy(np.asarray(e.positions, dtype=np.float32) / POSITION_SCALE)
        moved[i, :k] = torch.from_numpy(np.asarray(e.moved, dtype=bool))
        targets[i, :k] = torch.from_numpy(np.asarray(e.targets, dtype=np.float32) / TARGET_SCALE)
        mask[i, :k] = True
        # each moved block's slot: the demonstration's placement order in training, scene order at
        # prediction (Example.slots); the k-th slot is the k-th cell the structure fills
        rank[i, :k] = torch.from_numpy(np.asarray(e.slots(), dtype=np.int64).clip(0, MAX_RANK - 1))
    return Batch(words, colors, shapes, positions, moved, targets, mask, rank, values)

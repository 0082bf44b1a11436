"""Sample target positions with the trained baseline, and (the +G variant) reject implausible ones.

Among several diffusion samples the +G variant keeps the one a discriminator ranks first. The
discriminators are registered in DISCRIMINATORS: ``learned`` (the default; the classifier of
spg.baselines.discriminator, trained with the model, as StructDiffusion's) and ``analytic``
(``plausibility``: the fraction of moved blocks resting on the table or on a block, none
overlapping).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import torch

from spg.baselines.batching import Batch, collate
from spg.baselines.checkpoint import BaselineError, NeuralBaseline
from spg.baselines.discriminator import score_arrangements
from spg.baselines.features import Example
from spg.baselines.model import TARGET_SCALE, Schedule
from spg.core.registry import Registry


@dataclass(frozen=True)
class Prediction:
    """Which blocks move and where (edges relative to the head's start), and the check's verdict.

    `plausibility` is the discriminator's score of the chosen sample (1.0 when only one was
    drawn); `samples` how many were drawn; `rejected` how many scored lower.
    """

    moved_ids: tuple[int, ...]
    targets: np.ndarray
    plausibility: float
    samples: int
    rejected: int


def select(model: NeuralBaseline, example: Example) -> np.ndarray:
    """The selector's choice of blocks (probability > 0.5), as a boolean mask."""
    b = collate([example], model.vocab)
    with torch.no_grad():
        logits = model.selector(
            b.words,
            b.colors,
            b.shapes,
            b.positions,
            b.mask & False,
            b.targets * 0,
            torch.zeros(1, dtype=torch.long),
            b.mask,
        )
    return (logits[0, : len(example.ids)] > 0).numpy()


def sample_targets(
    model: NeuralBaseline, example: Example, moved: np.ndarray, k: int, seed: int
) -> np.ndarray:
    """k DDPM samples of the moved blocks' targets: (k, n, 3) in edges relative to the head's start."""
    ex = Example(
        example.instruction,
        example.ids,
        example.colors,
        example.shapes,
        example.positions,
        moved,
        example.targets,
    )
    b: Batch = collate([ex], model.vocab).repeat(k)
    if model.objective == "regression":  # one deterministic answer, k times
        with torch.no_grad():
            zero_t = torch.zeros(k, dtype=torch.long)
            out = model.denoiser(
                b.words,
                b.colors,
                b.shapes,
                b.positions,
                b.moved,
                torch.zeros_like(b.targets),
                zero_t,
                b.mask,
                b.rank,
            )
        return out[:, : len(example.ids)].numpy().astype(np.float64) * TARGET_SCALE
    sched = Schedule(model.diffusion_steps)
    ab, betas = sched.alphas_bar(), sched.betas()
    gen = torch.Generator().manual_seed(int(seed) % (2**63))
    x = torch.randn(b.targets.shape, generator=gen)
    with torch.no_grad():
        for t in reversed(range(model.diffusion_steps)):
            tt = torch.full((k,), t, dtype=torch.long)
            eps = model.denoiser(b.words, b.colors, b.shapes, b.positions, b.moved, x, tt, b.mask, b.rank)
            a, beta = ab[t], betas[t]
            a_prev = ab[t - 1] if t > 0 else torch.tensor(1.0)
            x0 = ((x - (1 - a).sqrt() * eps) / a.sqrt()).clamp(-6.0, 6.0)
            mean = (a_prev.sqrt() * beta / (1 - a)) * x0 + ((1 - beta).sqrt() * (1 - a_prev) / (1 - a)) * x
            if t > 0:
                var = beta * (1 - a_prev) / (1 - a)
                x = mean + var.sqrt() * torch.randn(x.shape, generator=gen)
            else:
                x = mean
    return x[:, : len(example.ids)].numpy().astype(np.float64) * TARGET_SCALE


def plausibility(positions: np.ndarray, moved: np.ndarray, targets: np.ndarray, table_z: float) -> float:
    """Fraction of moved blocks that rest on the table or on a block and overlap no block.

    positions: (n, 3) current positions, targets: (n, 3) predicted ones (edges); moved: (n,) mask;
    table_z: the z (edges, same frame) of a block resting on the table.
    """
    idx = np.flatnonzero(moved)
    if len(idx) == 0:
        return 1.0
    final = positions.copy()
    final[idx] = targets[idx]
    ok = 0
    for i in idx:
        d = np.abs(final - final[i])
        others = np.arange(len(final)) != i
        overlap = others & (d[:, 0] < 0.7) & (d[:, 1] < 0.7) & (d[:, 2] < 0.7)
        if overlap.any():
            continue
        on_table = abs(final[i, 2] - table_z) < 0.3
        below = others & (d[:, 0] < 0.6) & (d[:, 1] < 0.6)
        dz = final[i, 2] - final[:, 2]
        on_block = (below & (dz > 0.7) & (dz < 1.3)).any()
        ok += bool(on_table or on_block)
    return ok / len(idx)


Discriminator = Callable[[NeuralBaseline, np.ndarray, np.ndarray, np.ndarray, float], np.ndarray]
DISCRIMINATORS: Registry[Discriminator] = Registry("SD+G discriminator")


@DISCRIMINATORS.register("analytic")
def analytic_scores(
    model: NeuralBaseline, positions: np.ndarray, moved: np.ndarray, draws: np.ndarray, table_z: float
) -> np.ndarray:
    """`plausibility` of each sample (0..1; higher: more blocks supported and none overlapping)."""
    return np.array([plausibility(positions, moved, d, table_z) for d in draws])


@DISCRIMINATORS.register("learned")
def learned_scores(
    model: NeuralBaseline, positions: np.ndarray, moved: np.ndarray, draws: np.ndarray, table_z: float
) -> np.ndarray:
    """The trained discriminator's probability that each sample is a real arrangement."""
    if model.discriminator is None:
        where = f"{model.path}: " if model.path else ""
        raise BaselineError(
            f"{where}this baseline model has no learned discriminator (trained before checkpoint "
            "version 2); re-train it with `spg baseline train`, or rank with the analytic check"
        )
    logits = score_arrangements(model.discriminator, positions, moved, draws, table_z)
    return 1.0 / (1.0 + np.exp(-logits))


def predict(
    model: NeuralBaseline,
    example: Example,
    table_z: float,
    grounded: frozenset[int] | None = None,
    samples: int = 1,
    seed: int = 0,
    discriminator: str = "learned",
) -> Prediction:
    """Blocks and targets for one scene.

    grounded: the blocks to move (a perfect grounder, SD+G) or None (the selector chooses, SD);
    samples: diffusion samples drawn, the one `discriminator` (a DISCRIMINATORS name) ranks first
    kept (1: no ranking, the score still reported); table_z: z in edges relative to the head's
    start of a block resting on the table; seed: sampling seed.
    """
    torch.set_num_threads(1)  # tiny matrices: more threads only spin (measured 7x slower on 2 shared cores)
    if grounded is None:
        moved = select(model, example)
    else:
        moved = np.array([i in grounded for i in example.ids], dtype=bool)
    if not moved.any():
        return Prediction((), example.positions.copy(), 1.0, 0, 0)
    draws = sample_targets(model, example, moved, max(samples, 1), seed)
    rank = DISCRIMINATORS.get(discriminator)
    scores = list(rank(model, example.positions, moved, draws, table_z)) if len(draws) > 1 else [1.0]
    best = int(np.argmax(scores))
    targets = example.positions.copy()
    targets[moved] = draws[best][moved]
    ids = tuple(i for i, m in zip(example.ids, moved) if m)
    rejected = sum(s < scores[best] for s in scores)
    return Prediction(ids, targets, float(scores[best]), len(draws), rejected)

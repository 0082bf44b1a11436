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
from spg.baselines.features import Example, only_moved
from spg.baselines.model import TARGET_SCALE, Schedule
from spg.baselines.registry import Variant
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


@dataclass(frozen=True)
class Query:
    """One scene to predict for.

    example: the scene (spg.baselines.features.scene_example); table_z: z in edges relative to the
    head's start of a block resting on the table; grounded: the blocks to move (a perfect
    grounder, SD+G) or None (the selector chooses, SD); samples: diffusion samples drawn; seed:
    the seed of this scene's noise (its samples do not depend on the other scenes of a batch).
    """

    example: Example
    table_z: float
    grounded: frozenset[int] | None = None
    samples: int = 1
    seed: int = 0


def _with_moved(example: Example, moved: np.ndarray) -> Example:
    """The example with the blocks to move marked."""
    e = example
    return Example(e.instruction, e.ids, e.colors, e.shapes, e.positions, moved, e.targets)


def select_many(model: NeuralBaseline, examples: list[Example]) -> list[np.ndarray]:
    """The selector's choice of blocks per example (expected_count_choice), as boolean masks (one pass)."""
    if not examples:
        return []
    b = collate(examples, model.vocab)
    with torch.no_grad():
        logits = model.selector(
            b.words,
            b.colors,
            b.shapes,
            b.positions,
            b.mask & False,
            b.targets * 0,
            torch.zeros(len(examples), dtype=torch.long),
            b.mask,
            values=b.values,
        )
    return [expected_count_choice(logits[i, : len(e.ids)].numpy()) for i, e in enumerate(examples)]


def expected_count_choice(logits: np.ndarray) -> np.ndarray:
    """The round(sum of probabilities) blocks of highest probability (at least one).

    Blocks of one kind are interchangeable: with spare blocks of the structure's kind in the scene
    each gets a probability near needed / available, so thresholding at 0.5 picks all or none of
    them; the expected count picks as many as the selector believes the structure needs.
    """
    p = 1.0 / (1.0 + np.exp(-logits.astype(np.float64)))
    k = min(max(int(round(float(p.sum()))), 1), len(p))
    out = np.zeros(len(p), dtype=bool)
    out[np.argsort(-p, kind="stable")[:k]] = True
    return out


def select(model: NeuralBaseline, example: Example) -> np.ndarray:
    """The selector's choice of blocks for one example."""
    return select_many(model, [example])[0]


def _noise(
    shape: tuple[int, int, int], counts: list[tuple[int, int]], gens: list[torch.Generator]
) -> torch.Tensor:
    """Gaussian noise (rows, N, 3), each query's block drawn from its own generator (k rows, n objects)."""
    out = torch.zeros(shape)
    row = 0
    for (k, n), g in zip(counts, gens):
        out[row : row + k, :n] = torch.randn((k, n, 3), generator=g)
        row += k
    return out


CHUNK = 64  # rows per forward pass: scenes of similar size together, so little is padded


def sample_many(
    model: NeuralBaseline, examples: list[Example], ks: list[int], seeds: list[int]
) -> list[np.ndarray]:
    """k DDPM samples of each example's moved blocks' targets: a list of (k, n, 3) arrays in edges
    relative to the head's start. Examples are batched by size (CHUNK rows at a time); each
    example's noise comes from its own seed, so its samples do not depend on the batch."""
    if model.denoiser.config.context:
        return _sample_chunks(model, examples, ks, seeds)
    # the denoiser sees the blocks to move only: sample on the cut examples, put back into the scene
    got = _sample_chunks(model, [only_moved(e) for e in examples], ks, seeds)
    out = []
    for e, g in zip(examples, got):
        full = np.repeat(e.positions[None].astype(np.float64), g.shape[0], axis=0)
        full[:, e.moved] = g
        out.append(full)
    return out


def _sample_chunks(
    model: NeuralBaseline, examples: list[Example], ks: list[int], seeds: list[int]
) -> list[np.ndarray]:
    """`sample_many` on examples as the denoiser sees them, CHUNK rows at a time."""
    order = sorted(range(len(examples)), key=lambda i: (len(examples[i].ids), i))
    out: dict[int, np.ndarray] = {}
    start = 0
    while start < len(order):
        chunk: list[int] = []
        rows = 0
        while start < len(order) and (not chunk or rows + ks[order[start]] <= CHUNK):
            chunk.append(order[start])
            rows += ks[order[start]]
            start += 1
        got = _sample_batch(
            model, [examples[i] for i in chunk], [ks[i] for i in chunk], [seeds[i] for i in chunk]
        )
        out.update(zip(chunk, got))
    return [out[i] for i in range(len(examples))]


def _sample_batch(
    model: NeuralBaseline, examples: list[Example], ks: list[int], seeds: list[int]
) -> list[np.ndarray]:
    """`sample_many` for one batch."""
    rows = torch.repeat_interleave(torch.arange(len(examples)), torch.tensor(ks))
    b: Batch = collate(examples, model.vocab).rows(rows)
    total = int(rows.shape[0])
    if model.objective == "regression":  # one deterministic answer, k times
        with torch.no_grad():
            x = model.denoiser(
                b.words, b.colors, b.shapes, b.positions, b.moved, torch.zeros_like(b.targets),
                torch.zeros(total, dtype=torch.long), b.mask, b.rank, b.values,
            )  # fmt: skip
    else:
        sched = Schedule(model.diffusion_steps)
        ab, betas = sched.alphas_bar(), sched.betas()
        gens = [torch.Generator().manual_seed(int(s) % (2**63)) for s in seeds]
        counts = [(k, len(e.ids)) for k, e in zip(ks, examples)]
        shape = (total, b.targets.shape[1], 3)
        x = _noise(shape, counts, gens)
        with torch.no_grad():
            for t in reversed(range(model.diffusion_steps)):
                tt = torch.full((total,), t, dtype=torch.long)
                eps = model.denoiser(
                    b.words, b.colors, b.shapes, b.positions, b.moved, x, tt, b.mask, b.rank, b.values
                )
                a, beta = ab[t], betas[t]
                a_prev = ab[t - 1] if t > 0 else torch.tensor(1.0)
                if model.objective == "diffusion-x0":  # the denoiser predicts the clean targets
                    x0 = eps.clamp(-6.0, 6.0)
                else:
                    x0 = ((x - (1 - a).sqrt() * eps) / a.sqrt()).clamp(-6.0, 6.0)
                mean = (a_prev.sqrt() * beta / (1 - a)) * x0 + (
                    (1 - beta).sqrt() * (1 - a_prev) / (1 - a)
                ) * x
                if t > 0:
                    var = beta * (1 - a_prev) / (1 - a)
                    x = mean + var.sqrt() * _noise(shape, counts, gens)
                else:
                    x = mean
    out, row = [], 0
    for k, e in zip(ks, examples):
        out.append(x[row : row + k, : len(e.ids)].numpy().astype(np.float64) * TARGET_SCALE)
        row += k
    return out


def sample_targets(
    model: NeuralBaseline, example: Example, moved: np.ndarray, k: int, seed: int
) -> np.ndarray:
    """k DDPM samples of one example's moved blocks' targets: (k, n, 3), edges from the head's start."""
    return sample_many(model, [_with_moved(example, moved)], [k], [seed])[0]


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


def predict_many(
    model: NeuralBaseline, queries: list[Query], discriminator: str = "learned"
) -> list[Prediction]:
    """Blocks and targets for many scenes: one selector pass and one batched diffusion run.

    discriminator: the DISCRIMINATORS name ranking each query's samples (the first-ranked kept;
    with one sample, nothing is ranked and the score is 1.0).
    """
    torch.set_num_threads(1)  # tiny matrices: more threads only spin (measured 7x slower on 2 shared cores)
    rank = DISCRIMINATORS.get(discriminator)
    free = [i for i, q in enumerate(queries) if q.grounded is None]
    chosen = dict(zip(free, select_many(model, [queries[i].example for i in free])))
    moved = [
        chosen[i] if q.grounded is None else np.array([j in q.grounded for j in q.example.ids], dtype=bool)
        for i, q in enumerate(queries)
    ]
    live = [i for i, m in enumerate(moved) if m.any()]
    draws = dict(
        zip(
            live,
            sample_many(
                model,
                [_with_moved(queries[i].example, moved[i]) for i in live],
                [max(queries[i].samples, 1) for i in live],
                [queries[i].seed for i in live],
            ),
        )
    )
    out = []
    for i, q in enumerate(queries):
        ex = q.example
        if i not in draws:
            out.append(Prediction((), ex.positions.copy(), 1.0, 0, 0))
            continue
        d, m = draws[i], moved[i]
        scores = list(rank(model, ex.positions, m, d, q.table_z)) if len(d) > 1 else [1.0]
        best = int(np.argmax(scores))
        targets = ex.positions.copy()
        targets[m] = d[best][m]
        ids = tuple(j for j, mm in zip(ex.ids, m) if mm)
        out.append(
            Prediction(ids, targets, float(scores[best]), len(d), sum(sc < scores[best] for sc in scores))
        )
    return out


def predict_variant(model: NeuralBaseline, queries: list[Query], variant: Variant) -> list[Prediction]:
    """The variant's predictions: the networks (ranked by its discriminator), or the nearest
    training demonstration (the memorising calibration row)."""
    if variant.predictor == "nearest":
        from spg.baselines.memorise import predict_nearest

        memory = model.training.get("memory")
        if not isinstance(memory, list):
            where = f"{model.path}: " if model.path else ""
            raise BaselineError(f"{where}field training.memory: missing (re-train with `spg baseline train`)")
        return predict_nearest(memory, queries)
    return predict_many(model, queries, variant.discriminator)


def predict(
    model: NeuralBaseline,
    example: Example,
    table_z: float,
    grounded: frozenset[int] | None = None,
    samples: int = 1,
    seed: int = 0,
    discriminator: str = "learned",
) -> Prediction:
    """Blocks and targets for one scene (see Query for the parameters, predict_many for the ranking)."""
    return predict_many(model, [Query(example, table_z, grounded, samples, seed)], discriminator)[0]

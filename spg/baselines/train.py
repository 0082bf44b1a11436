"""Train the neural baseline on learning demonstrations (the same ones SPG learns from)."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import torch
import torch.nn.functional as F

from spg.baselines.batching import Batch, collate
from spg.baselines.checkpoint import BaselineError, NeuralBaseline
from spg.baselines.discriminator import DiscriminatorConfig, train_discriminator
from spg.baselines.features import ATTR_COLORS, ATTR_SHAPES, MAX_WORDS, Example, build_vocab, demo_example
from spg.baselines.model import POSITION_SCALE, ModelConfig, Schedule, StructTransformer
from spg.demos.schema import load_demonstration
from spg.ground.demonstration import Demonstration
from spg.library.learner import find_demo_files

Log = Callable[[str], None]


@dataclass(frozen=True)
class TrainConfig:
    """How to train: optimiser steps per network, batch size, learning rate, width, depth, seed.

    steps: Adam steps for each of the two networks; batch: examples per step; lr: learning
    rate; d_model/layers: transformer width and depth; diffusion_steps: DDPM steps; seed: torch
    and numpy seed.
    """

    steps: int = 3000
    batch: int = 16
    lr: float = 1e-3
    d_model: int = 64
    layers: int = 2
    diffusion_steps: int = 50
    seed: int = 0
    objective: str = (
        "diffusion-x0"  # "diffusion" (DDPM, noise prediction) | "diffusion-x0" (DDPM, the denoiser
    )
    # predicts the clean targets) | "regression" (targets directly, no noise)
    discriminator_steps: int = 1000  # Adam steps of the SD+G discriminator (0: none is trained)
    discriminator_batch: int = 32  # arrangements per discriminator step (half real, half perturbed)
    word_dropout: float = 0.0  # probability that a training word is replaced by <unk> (regularisation)
    scene_jitter: float = 4.0  # edges: every object's initial x, y shifted by up to this (augmentation)
    distractor_dropout: float = 0.3  # probability that a block outside the structure is left out


OBJECTIVES: tuple[str, ...] = ("diffusion", "diffusion-x0", "regression")
SMALL = TrainConfig(
    steps=200,
    batch=8,
    d_model=32,
    layers=2,
    diffusion_steps=10,
    discriminator_steps=200,
    discriminator_batch=16,
)


def load_demos(paths: Sequence[Path]) -> tuple[list[Demonstration], list[Path]]:
    """Every demo.json below the given folders (BaselineError when there is none)."""
    try:
        files = find_demo_files(list(paths))
    except Exception as err:  # LearningError: no such folder / no demo.json
        raise BaselineError(str(err)) from None
    demos = [load_demonstration(f, check_images=False) for f in files]
    usable = [(d, f) for d, f in zip(demos, files) if d.keyframes and d.keyframes[0].objects]
    if not usable:
        raise BaselineError(
            f"{', '.join(map(str, paths))}: no demonstration with object states (images-only "
            "demonstrations carry no positions to learn from)"
        )
    return [d for d, _ in usable], [f for _, f in usable]


def _batches(examples: Sequence[Example], size: int, rng: np.random.Generator) -> list[int]:
    """Indices of one random batch."""
    return [int(i) for i in rng.integers(len(examples), size=size)]


def _drop_words(b: Batch, p: float, gen: torch.Generator) -> Batch:
    """The batch with each real word replaced by <unk> (index 1) with probability p."""
    drop = (torch.rand(b.words.shape, generator=gen) < p) & (b.words != 0)
    return dataclasses.replace(b, words=torch.where(drop, torch.ones_like(b.words), b.words))


def _augment_scene(b: Batch, jitter: float, dropout: float, gen: torch.Generator) -> Batch:
    """Initial positions shifted in x, y by up to `jitter` edges, blocks outside the structure left
    out with probability `dropout`: the targets do not depend on either, so the model may not either."""
    shift = (torch.rand(b.positions.shape, generator=gen) * 2 - 1) * (jitter / POSITION_SCALE)
    shift[..., 2] = 0.0
    drop = (torch.rand(b.mask.shape, generator=gen) < dropout) & ~b.moved
    return dataclasses.replace(b, positions=b.positions + shift * b.mask[..., None], mask=b.mask & ~drop)


def _select_loss(model: StructTransformer, b: Batch) -> torch.Tensor:
    """Binary cross-entropy of the block selection over real objects."""
    zeros_t = torch.zeros(b.words.shape[0], dtype=torch.long)
    logits = model(b.words, b.colors, b.shapes, b.positions, b.mask & False, b.targets * 0, zeros_t, b.mask)
    return F.binary_cross_entropy_with_logits(logits[b.mask], b.moved[b.mask].float())


def _denoise_loss(
    model: StructTransformer, b: Batch, ab: torch.Tensor, gen: torch.Generator, x0: bool = False
) -> torch.Tensor:
    """DDPM loss over the selected (moved) blocks at random diffusion steps: on the noise, or (x0)
    on the clean targets."""
    t = torch.randint(len(ab), (b.words.shape[0],), generator=gen)
    eps = torch.randn(b.targets.shape, generator=gen)
    a = ab[t][:, None, None]
    noisy = a.sqrt() * b.targets + (1 - a).sqrt() * eps
    pred = model(b.words, b.colors, b.shapes, b.positions, b.moved, noisy, t, b.mask, b.rank)
    sel = b.moved & b.mask
    return F.mse_loss(pred[sel], (b.targets if x0 else eps)[sel])


def _regress_loss(model: StructTransformer, b: Batch) -> torch.Tensor:
    """Direct regression: the moved blocks' targets from clean inputs (no noise, step 0)."""
    t = torch.zeros(b.words.shape[0], dtype=torch.long)
    pred = model(
        b.words, b.colors, b.shapes, b.positions, b.moved, torch.zeros_like(b.targets), t, b.mask, b.rank
    )
    sel = b.moved & b.mask
    return F.mse_loss(pred[sel], b.targets[sel])


def train_baseline(
    demos: Sequence[Demonstration],
    config: TrainConfig = TrainConfig(),
    kind: str = "neural",
    log: Log = lambda m: None,
    sources: Sequence[str] = (),
) -> NeuralBaseline:
    """Train the selector, the diffusion model and the SD+G discriminator; the result carries its
    training record."""
    if config.objective not in OBJECTIVES:
        raise BaselineError(
            f"unknown objective {config.objective!r} (expected one of: {', '.join(OBJECTIVES)})"
        )
    torch.set_num_threads(1)
    torch.manual_seed(config.seed)
    rng = np.random.default_rng(config.seed)
    gen = torch.Generator().manual_seed(config.seed)
    t0 = time.perf_counter()
    examples = [demo_example(d) for d in demos]
    examples = [e for e in examples if e.moved.any()]
    if not examples:
        raise BaselineError("no demonstration moves any block: nothing to learn")
    vocab = build_vocab(e.instruction for e in examples)
    base = ModelConfig(
        len(vocab),
        len(ATTR_COLORS),
        len(ATTR_SHAPES),
        d_model=config.d_model,
        layers=config.layers,
        max_words=MAX_WORDS,
    )
    selector = StructTransformer(dataclasses.replace(base, head="select"))
    denoiser = StructTransformer(base)
    ab = Schedule(config.diffusion_steps).alphas_bar()
    losses: dict[str, float] = {}
    every = collate(examples, vocab)  # padded once; a step's batch is rows of it
    for name, model in (("select", selector), ("denoise", denoiser)):
        opt = torch.optim.Adam(model.parameters(), lr=config.lr)
        sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, max(config.steps, 1))
        model.train()
        running = 0.0
        for step in range(config.steps):
            b = every.rows(torch.tensor(_batches(examples, config.batch, rng), dtype=torch.long))
            if config.word_dropout > 0:
                b = _drop_words(b, config.word_dropout, gen)
            if config.scene_jitter > 0 or config.distractor_dropout > 0:
                b = _augment_scene(b, config.scene_jitter, config.distractor_dropout, gen)
            if name == "select":
                loss = _select_loss(model, b)
            elif config.objective == "regression":
                loss = _regress_loss(model, b)
            else:
                loss = _denoise_loss(model, b, ab, gen, config.objective == "diffusion-x0")
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            value = float(loss.detach())
            running = 0.98 * running + 0.02 * value if step else value
            if (step + 1) % max(config.steps // 4, 1) == 0:
                log(f"{name}: step {step + 1}/{config.steps}, loss {running:.4f}")
        model.eval()
        losses[name] = running
    discriminator, disc_record = None, None
    if config.discriminator_steps > 0:
        discriminator, disc_record = train_discriminator(
            demos,
            DiscriminatorConfig(
                steps=config.discriminator_steps, batch=config.discriminator_batch, seed=config.seed
            ),
        )
        log(f"discriminator: held-out accuracy {disc_record['held_out_accuracy']}")
    seconds = time.perf_counter() - t0
    training = {
        "demonstrations": len(demos),
        "examples": len(examples),
        "examples_seen": 2 * config.steps * config.batch,
        "seconds": round(seconds, 2),
        "final_loss": losses,
        "discriminator": disc_record,
        "config": asdict(config),
        "sources": [str(s) for s in sources][:200],
    }
    return NeuralBaseline(
        kind,
        vocab,
        selector,
        denoiser,
        config.diffusion_steps,
        training,
        None,
        config.objective,
        discriminator,
    )

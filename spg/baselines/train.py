"""Train the neural baseline on learning demonstrations (the same ones SPG learns from), to a
stopping rule on a validation split.

Two networks (StructDiffusion's pipeline): the selector (which blocks make the structure) and the
denoiser (where they go; DDPM over target positions). Each trains until its validation metric
(selector: cross-entropy; denoiser: per-block error in edges of sampled targets) has not improved
for `patience` checks, after the learning rate was lowered `lr_drops` times (or `steps` is
reached, or the time budget runs out); the best weights are kept. With `refit` the best networks
then go on for a quarter of the steps the rule chose on all demonstrations (the training and the
validation split), at the learning rate of the best step. Augmentation: spg.baselines.augment.
"""

from __future__ import annotations

import copy
import dataclasses
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import torch
import torch.nn.functional as F

from spg.baselines.augment import expand, relay_scene, task_of
from spg.baselines.batching import Batch, collate
from spg.baselines.checkpoint import BaselineError, NeuralBaseline
from spg.baselines.discriminator import DiscriminatorConfig, train_discriminator
from spg.baselines.features import (
    ATTR_COLORS,
    ATTR_SHAPES,
    MAX_WORDS,
    Example,
    build_vocab,
    demo_example,
    only_moved,
)
from spg.baselines.model import ModelConfig, Schedule, StructTransformer
from spg.demos.schema import load_demonstration
from spg.ground.demonstration import Demonstration
from spg.library.learner import find_demo_files

Log = Callable[[str], None]
OBJECTIVES: tuple[str, ...] = ("diffusion", "diffusion-x0", "regression")
FIT_SCENES = 300  # training scenes the reported fit is measured on (all of them up to this many)


@dataclass(frozen=True)
class TrainConfig:
    """How the neural baseline is trained.

    Args:
        steps: the most Adam steps per network (the stopping rule usually ends earlier).
        batch: examples per step.
        lr: the initial learning rate (linear warm-up over the first 100 steps, or a tenth of `steps`).
        d_model: transformer width; layers: its depth.
        diffusion_steps: DDPM steps (sampling runs all of them).
        seed: torch and numpy seed (the split, the augmentation, the initial weights).
        objective: "diffusion" (DDPM, noise prediction), "diffusion-x0" (DDPM, the denoiser
            predicts the clean targets) or "regression" (targets directly, no noise).
        eval_every: steps between two checks of the validation metric.
        patience: checks without improvement before the learning rate is lowered (or, after
            `lr_drops` lowerings, training stops).
        lr_drops: how often the learning rate is lowered (x0.3 each) before the rule stops.
        val_fraction: share of the demonstrations held out for the stopping rule (only where the
            same task keeps a demonstration in training; see validation_scenes).
        refit: after the rule stopped, go on on every demonstration (a quarter of the chosen steps).
        paraphrases: phrasings of each instruction (spg.baselines.augment); 1: the original only.
        scene_jitter: edges of the x, y shift of the re-laid initial positions.
        distractor_dropout: probability that a block outside the structure is left out.
        word_dropout: probability that a training word is replaced by <unk>.
        denoiser_attributes: the denoiser sees colour and shape (False: it sees which blocks move,
            not what they look like).
        numbers: numbers in the instruction are values (False: words, as before; for ablations).
        relay: initial positions permuted among the scene's blocks (False: only jittered).
        denoiser_context: the denoiser sees the blocks that do not move too (False: only the blocks
            to place, as StructDiffusion's pose diffusion; shorter sequences, faster steps).
        discriminator_steps: Adam steps of the SD+G discriminator (0: none is trained).
        discriminator_batch: arrangements per discriminator step (half real, half perturbed).
        max_seconds: wall-clock budget of the whole training (None: no budget).
    """

    steps: int = 8000
    batch: int = 32
    lr: float = 1e-3
    d_model: int = 64
    layers: int = 2
    diffusion_steps: int = 50
    seed: int = 0
    objective: str = "diffusion-x0"
    eval_every: int = 200
    patience: int = 2
    lr_drops: int = 3
    val_fraction: float = 0.1
    refit: bool = True
    paraphrases: int = 16
    scene_jitter: float = 4.0
    distractor_dropout: float = 0.3
    word_dropout: float = 0.0
    denoiser_attributes: bool = False
    numbers: bool = True
    relay: bool = True
    denoiser_context: bool = False
    discriminator_steps: int = 1000
    discriminator_batch: int = 32
    max_seconds: float | None = None

    def __post_init__(self) -> None:
        """Refuse settings no training can run with (one line naming the field)."""
        checks = (
            ("steps", self.steps >= 1, "at least 1"),
            ("batch", self.batch >= 1, "at least 1"),
            ("lr", self.lr > 0, "positive"),
            ("d_model", self.d_model >= 4 and self.d_model % 4 == 0, "a positive multiple of 4"),
            ("layers", self.layers >= 1, "at least 1"),
            ("diffusion_steps", self.diffusion_steps >= 1, "at least 1"),
            ("objective", self.objective in OBJECTIVES, "one of " + ", ".join(OBJECTIVES)),
            ("eval_every", self.eval_every >= 1, "at least 1"),
            ("patience", self.patience >= 1, "at least 1"),
            ("lr_drops", self.lr_drops >= 0, "0 or more"),
            ("val_fraction", 0 <= self.val_fraction < 1, "in [0, 1)"),
            ("paraphrases", self.paraphrases >= 1, "at least 1"),
            ("discriminator_steps", self.discriminator_steps >= 0, "0 or more"),
            ("max_seconds", self.max_seconds is None or self.max_seconds > 0, "positive"),
        )
        for field, ok, want in checks:
            if not ok:
                raise BaselineError(
                    f"training config: field {field}: {getattr(self, field)!r}, expected {want}"
                )


SMALL = TrainConfig(d_model=32, diffusion_steps=20, paraphrases=8, discriminator_steps=300, eval_every=200)
DEMO = dataclasses.replace(SMALL, lr=2e-3, eval_every=100, patience=2, max_seconds=20.0)  # `make demo`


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


def _drop_words(b: Batch, p: float, gen: torch.Generator) -> Batch:
    """The batch with each real word replaced by <unk> (index 1) with probability p."""
    drop = (torch.rand(b.words.shape, generator=gen) < p) & (b.words != 0)
    return dataclasses.replace(b, words=torch.where(drop, torch.ones_like(b.words), b.words))


def select_loss(model: StructTransformer, b: Batch) -> torch.Tensor:
    """Binary cross-entropy of the block selection over real objects."""
    zeros_t = torch.zeros(b.words.shape[0], dtype=torch.long)
    logits = model(
        b.words, b.colors, b.shapes, b.positions, b.mask & False, b.targets * 0, zeros_t, b.mask,
        values=b.values,
    )  # fmt: skip
    return F.binary_cross_entropy_with_logits(logits[b.mask], b.moved[b.mask].float())


def denoise_loss(
    model: StructTransformer, b: Batch, ab: torch.Tensor, gen: torch.Generator, objective: str
) -> torch.Tensor:
    """DDPM loss over the moved blocks at random diffusion steps (on the noise, or on the clean
    targets for diffusion-x0); regression: the targets from clean inputs at step 0."""
    sel = b.moved & b.mask
    if objective == "regression":
        t = torch.zeros(b.words.shape[0], dtype=torch.long)
        zero = torch.zeros_like(b.targets)
        pred = model(b.words, b.colors, b.shapes, b.positions, b.moved, zero, t, b.mask, b.rank, b.values)
        return F.mse_loss(pred[sel], b.targets[sel])
    t = torch.randint(len(ab), (b.words.shape[0],), generator=gen)
    eps = torch.randn(b.targets.shape, generator=gen)
    a = ab[t][:, None, None]
    noisy = a.sqrt() * b.targets + (1 - a).sqrt() * eps
    pred = model(b.words, b.colors, b.shapes, b.positions, b.moved, noisy, t, b.mask, b.rank, b.values)
    return F.mse_loss(pred[sel], (b.targets if objective == "diffusion-x0" else eps)[sel])


@dataclass
class _Run:
    """One network's training: what it learns from and how its progress is checked."""

    name: str
    model: StructTransformer
    rows: Batch  # every augmented copy of the training examples (row i * k + j: example i, phrasing j)
    copies: int  # phrasings per example
    loss: Callable[[StructTransformer, Batch], torch.Tensor]
    metric: Callable[[], float] | None  # the validation metric (lower is better); None: no checks


def _lr_at(schedule: Sequence[tuple[int, float]], step: int) -> float:
    """The learning rate of a replayed schedule at a step (last change at or before it)."""
    lr = schedule[0][1]
    for s, v in schedule:
        if s <= step:
            lr = v
    return lr


def _train_network(
    run: _Run,
    config: TrainConfig,
    gen: torch.Generator,
    log: Log,
    deadline: float | None,
    replay: tuple[int, Sequence[tuple[int, float]]] | None = None,
) -> dict[str, Any]:
    """Adam with warm-up; lower the rate on plateaus of the metric, stop after the last one (keep
    the best weights), or replay a schedule (steps, [(step, lr)]) without checks."""
    opt = torch.optim.Adam(run.model.parameters(), lr=config.lr)
    n = run.rows.words.shape[0] // run.copies
    steps = replay[0] if replay else config.steps
    lr, schedule = config.lr, [(0, config.lr)]
    best, best_step, best_state, bad, drops = float("inf"), 0, copy.deepcopy(run.model.state_dict()), 0, 0
    history: list[tuple[int, float]] = []
    stopped, running, step = "steps", 0.0, 0
    for step in range(1, steps + 1):
        if replay:
            lr = _lr_at(replay[1], step)
        for g in opt.param_groups:
            g["lr"] = lr * min(1.0, step / max(min(100, steps // 10), 1))
        run.model.train()
        ex = torch.randint(n, (config.batch,), generator=gen)
        rows = ex * run.copies + torch.randint(run.copies, (config.batch,), generator=gen)
        b = relay_scene(
            run.rows.rows(rows), config.scene_jitter, config.distractor_dropout, gen, config.relay
        )
        if config.word_dropout > 0:
            b = _drop_words(b, config.word_dropout, gen)
        loss = run.loss(run.model, b)
        opt.zero_grad()
        loss.backward()
        opt.step()
        running = 0.98 * running + 0.02 * float(loss.detach()) if step > 1 else float(loss.detach())
        if replay or run.metric is None or (step % config.eval_every and step != steps):
            if deadline is not None and time.perf_counter() > deadline:
                stopped = "time budget"
                break
            continue
        run.model.eval()
        m = run.metric()
        history.append((step, round(m, 4)))
        if m < best - max(1e-4, 0.01 * abs(best)) or best == float("inf"):
            best, best_step, best_state, bad = m, step, copy.deepcopy(run.model.state_dict()), 0
        else:
            bad += 1
        log(
            f"{run.name}: step {step}, loss {running:.4f}, validation {m:.4f} (best {best:.4f} at {best_step})"
        )
        if bad >= config.patience:
            if drops >= config.lr_drops:
                stopped = "stopping rule (no improvement after the last learning-rate drop)"
                break
            drops, bad, lr = drops + 1, 0, lr * 0.3
            schedule.append((step, lr))
        if deadline is not None and time.perf_counter() > deadline:
            stopped = "time budget"
            break
    if not replay and run.metric is not None:
        run.model.load_state_dict(best_state)
    run.model.eval()
    return {
        "steps_run": step,
        "best_step": best_step if not replay else step,
        "stopped_by": stopped if not replay else "refit (replayed schedule)",
        "best_validation": round(best, 4) if best < float("inf") else None,
        "final_loss": round(running, 5),
        "lr_schedule": schedule if not replay else list(replay[1]),
        "history": history,
    }


def validation_scenes(
    pairs: Sequence[tuple[Demonstration, Example]], val_idx: Sequence[int], seed: int
) -> list[tuple[Demonstration, Example]]:
    """What the stopping rule checks (at most 64 scenes): the held-out demonstrations; without any
    (every task has one demonstration), the training scenes recoloured, re-laid and re-phrased
    (spg.baselines.diagnostics.recoloured, relaid): the structure seen, everything else new, as in
    the test tasks."""
    from spg.baselines.diagnostics import recoloured, relaid

    if val_idx:
        return [pairs[i] for i in val_idx][:64]
    some = list(pairs)[:64]
    return list(zip([d for d, _ in some], relaid(recoloured([e for _, e in some], seed), seed)))


def _split(
    examples: Sequence[Example], fraction: float, rng: np.random.Generator
) -> tuple[list[int], list[int]]:
    """Training and validation indices: about `fraction` of the demonstrations held out, but only
    where another demonstration of the same task (concept and sizes) stays in training -- the test
    tasks ask for the structures the demonstrations show, in new scenes, so a held-out
    demonstration must show a structure trained on. None is held out when every task has one."""
    groups: dict[object, list[int]] = {}
    for i, e in enumerate(examples):
        task = task_of(e.instruction)
        groups.setdefault((task.concept, task.sizes) if task else i, []).append(i)
    want = int(round(len(examples) * fraction))
    held: list[int] = []
    left = {key: len(v) - 1 for key, v in groups.items()}
    key_of = {i: key for key, v in groups.items() for i in v}
    for i in (int(j) for j in rng.permutation(len(examples))):
        if len(held) >= want:
            break
        if left[key_of[i]] > 0:
            held.append(i)
            left[key_of[i]] -= 1
    return sorted(set(range(len(examples))) - set(held)), sorted(held)


def train_baseline(
    demos: Sequence[Demonstration],
    config: TrainConfig = TrainConfig(),
    kind: str = "neural",
    log: Log = lambda m: None,
    sources: Sequence[str] = (),
) -> NeuralBaseline:
    """Train the selector, the denoiser and the SD+G discriminator; the result carries its training
    record (data size, steps, time, stopping, error and IoU on the training and validation scenes)."""
    from spg.baselines.diagnostics import fit
    from spg.baselines.memorise import memory_of

    torch.set_num_threads(1)
    torch.manual_seed(config.seed)
    rng = np.random.default_rng(config.seed)
    gen = torch.Generator().manual_seed(config.seed)
    t0 = time.perf_counter()
    deadline = None if config.max_seconds is None else t0 + config.max_seconds
    pairs = [(d, e) for d in demos for e in [demo_example(d)] if e.moved.any()]
    if not pairs:
        raise BaselineError("no demonstration moves any block: nothing to learn")
    train_idx, val_idx = _split([e for _, e in pairs], config.val_fraction, rng)
    # phrasings per demonstration: `paraphrases` for Dataset I's 45, fewer for more demonstrations
    # (each brings its own phrasing and colours; the rows stay about 45 x paraphrases)
    k = (
        max(2, min(config.paraphrases, round(config.paraphrases * 45 / len(pairs))))
        if config.paraphrases > 1
        else 1
    )
    sel_text = {i: expand([pairs[i][1]], k, rng, True) for i in range(len(pairs))}
    den_text = {i: expand([pairs[i][1]], k, rng, True) for i in range(len(pairs))}
    vocab = build_vocab(
        (e.instruction for rows in (sel_text, den_text) for v in rows.values() for e in v), config.numbers
    )
    base = ModelConfig(
        len(vocab), len(ATTR_COLORS), len(ATTR_SHAPES), d_model=config.d_model, layers=config.layers,
        max_words=MAX_WORDS, numbers=config.numbers,
    )  # fmt: skip
    ab = Schedule(config.diffusion_steps).alphas_bar()

    def build(
        idx: Sequence[int], nets: tuple[StructTransformer, StructTransformer] | None = None
    ) -> tuple[_Run, _Run, Callable[[], NeuralBaseline]]:
        """Runs on the examples `idx` (validated on val_idx) of fresh networks, or of `nets`."""
        torch.manual_seed(config.seed)
        selector, denoiser = nets or (
            StructTransformer(dataclasses.replace(base, head="select")),
            StructTransformer(
                dataclasses.replace(
                    base, count=True, attributes=config.denoiser_attributes, context=config.denoiser_context
                )
            ),
        )

        def model() -> NeuralBaseline:
            return NeuralBaseline(
                kind, vocab, selector, denoiser, config.diffusion_steps, {}, None, config.objective
            )

        check = validation_scenes(pairs, val_idx, config.seed)
        originals = collate([e for _, e in check], vocab)

        def sel_metric() -> float:
            with torch.no_grad():
                return float(select_loss(selector, originals))

        def den_metric() -> float:
            return fit(model(), [d for d, _ in check], [e for _, e in check], iou=False).error

        sel = _Run("select", selector, collate([e for i in idx for e in sel_text[i]], vocab), k,
                   select_loss, sel_metric)  # fmt: skip
        den_rows = [e if config.denoiser_context else only_moved(e) for i in idx for e in den_text[i]]
        den = _Run("denoise", denoiser, collate(den_rows, vocab), k,
                   lambda m, b: denoise_loss(m, b, ab, gen, config.objective), den_metric)  # fmt: skip
        return sel, den, model

    sel, den, model = build(train_idx)
    # the budget: the selector may use a fifth of it, the denoiser (the harder task) what is left
    share = {"select": 0.2, "denoise": 0.9}
    records = {
        r.name: _train_network(
            r, config, gen, log, None if deadline is None else t0 + share[r.name] * (deadline - t0)
        )
        for r in (sel, den)
    }
    split_model = model()
    check = validation_scenes(pairs, val_idx, config.seed)
    val_fit = fit(split_model, [d for d, _ in check], [e for _, e in check])
    refit = config.refit and bool(val_idx) and (deadline is None or time.perf_counter() < deadline)
    if refit:  # the held-out demonstrations join: a quarter of the chosen steps more, at the best step's rate
        sel, den, model = build(list(range(len(pairs))), (sel.model, den.model))
        for r in (sel, den):
            rec = records[r.name]
            more = max(rec["best_step"] // 4, config.eval_every)
            again = _train_network(
                r, config, gen, log, None, (more, [(0, _lr_at(rec["lr_schedule"], rec["best_step"]))])
            )
            rec["refit"] = {k2: again[k2] for k2 in ("steps_run", "final_loss", "lr_schedule")}
    final = model()
    # the fit on the training scenes: all of them, or 300 drawn at random for more demonstrations
    some = (
        sorted(rng.permutation(len(pairs))[:FIT_SCENES].tolist())
        if len(pairs) > FIT_SCENES
        else range(len(pairs))
    )
    train_fit = fit(final, [pairs[i][0] for i in some], [pairs[i][1] for i in some])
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
    steps_total = sum(r["steps_run"] + r.get("refit", {}).get("steps_run", 0) for r in records.values())
    training = {
        "demonstrations": len(demos),
        "examples": len(pairs),
        "training_split": len(train_idx),
        "validation_split": len(val_idx),
        "validation": "held-out demonstrations"
        if val_idx
        else "the training scenes recoloured, re-laid and re-phrased (each task has one demonstration)",
        "refit_on_all": refit,
        "examples_seen": steps_total * config.batch,
        "steps": steps_total,
        "seconds": round(seconds, 2),
        "final_loss": {n: r["final_loss"] for n, r in records.items()},
        "networks": records,
        "fit": {"training": train_fit.to_dict(), "validation": val_fit.to_dict()},
        "discriminator": disc_record,
        "memory": memory_of([e for _, e in pairs]),  # for the memorising calibration row
        "config": asdict(config),
        "sources": [str(s) for s in sources][:200],
    }
    log(
        f"trained in {seconds:.1f} s, {steps_total} steps: training scenes {train_fit.error:.3f} edges/block, "
        f"IoU {train_fit.iou:.3f}; validation {val_fit.error:.3f} edges/block, IoU {val_fit.iou:.3f}"
    )
    return dataclasses.replace(final, training=training, discriminator=discriminator)

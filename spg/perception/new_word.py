"""A new colour word learned from demonstrations of a known concept, everything else frozen.

Paper App. "Disentanglement": "construct a tower using chocolate blocks of size 4" names a
colour the grounding network has never seen. The demonstrations say which blocks were used:
at every placement, the block that moved is the one `filter('chocolate', shape)` must select
among the blocks still available. Only the new word's embedding is trained: the selection is
a masked gumbel-softmax over the available blocks' log mask (log P(chocolate) + log P(shape)),
so the frozen CNN, the projections and every other word's embedding stay exactly as they were.
Blocks the network is sure have a known colour are negatives for the new word, and the new
embedding keeps away from the known colours' embeddings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import torch
import torch.nn.functional as F

from spg.core.errors import SpgError
from spg.ground.demonstration import ImagesDemonstration
from spg.perception.demos import SeenFrame, perceive_frames, track_objects
from spg.perception.grounding_net import Grounder, masked_gumbel_select
from spg.sketch.parser import parse_instruction


class NewWordError(SpgError):
    """The demonstrations cannot teach the word (it is known already, or nothing was placed)."""


@dataclass(frozen=True)
class SelectionStep:
    """One placement: the available blocks' colour-space vectors (N, D), log P(shape) (N,), the moved one.

    `known` (N,) bool: blocks the network is sure have a known colour (P >= the config's
    `known_confidence`); the new word should not select them.
    """

    colour_space: torch.Tensor
    log_shape: torch.Tensor
    moved: int
    known: torch.Tensor


@dataclass(frozen=True)
class NewWordConfig:
    """Training of the new embedding: iterations, Adam learning rate, gumbel temperature, seed."""

    iterations: int = 150
    lr: float = 0.05
    tau: float = 0.5
    seed: int = 0
    known_confidence: float = 0.9
    separation: float = 0.3


@dataclass(frozen=True)
class NewWordResult:
    """The grounder that knows the word, and per iteration the training loss and tracked probabilities.

    `curves`: name -> one value per iteration (e.g. the mean probability of the new word on
    blocks of that colour, and of a known word on its blocks).
    """

    grounder: Grounder
    losses: tuple[float, ...]
    curves: dict[str, tuple[float, ...]]


def selection_steps(
    frames: Sequence[SeenFrame],
    grounder: Grounder,
    shape: str | None,
    edge: float,
    known_confidence: float = 0.9,
) -> list[SelectionStep]:
    """Per placement of one demonstration: the blocks still available and the one that moved."""
    tracks, assigned = track_objects(list(frames), edge)
    shapes = grounder.config.shapes
    placed: set[int] = set()
    out = []
    for t in range(len(frames) - 1):
        moved = [
            tr.id
            for tr in tracks
            if math.dist(tr.history[t][0], tr.history[t + 1][0]) > edge / 4 and tr.id not in placed
        ]
        frame = frames[t]
        avail = [(di, tid) for di, tid in enumerate(assigned[t]) if tid not in placed]
        for m in moved:
            placed.add(m)
            index = [k for k, (_di, tid) in enumerate(avail) if tid == m]
            if not index:
                continue  # the block was hidden before it was picked: nothing to learn from
            dets = [di for di, _tid in avail]
            crops = torch.from_numpy(frame.crops[dets])
            with torch.no_grad():
                space, _ = grounder.features(crops)
                colour_logits, shape_logits = grounder(crops)
            if shape is None or shape not in shapes:
                log_shape = torch.zeros(len(dets))
            else:
                log_shape = F.logsigmoid(shape_logits[:, shapes.index(shape)])
            known = torch.sigmoid(colour_logits).max(dim=1).values >= known_confidence
            known[index[0]] = False
            out.append(SelectionStep(space, log_shape, index[0], known))
    return out


def learn_color_word(
    word: str,
    demos: Sequence[tuple[ImagesDemonstration, Path]],
    grounder: Grounder,
    config: NewWordConfig = NewWordConfig(),
    probes: dict[str, torch.Tensor] | None = None,
) -> NewWordResult:
    """Learn `word`'s colour embedding from images-only demonstrations (demo, its folder).

    `probes`: name -> crops (N, 5, 16, 16) whose mean probability of the word named by the
    probe's key before the colon ("chocolate:" or "magenta:") is recorded at every iteration.
    """
    if word in grounder.config.colors:
        raise NewWordError(f"colour {word!r} is known already")
    torch.manual_seed(config.seed)
    steps: list[SelectionStep] = []
    for demo, folder in demos:
        sketch = parse_instruction(demo.instruction)
        frames = perceive_frames(demo, folder, grounder)
        steps += selection_steps(frames, grounder, sketch.shape, demo.edge, config.known_confidence)
    if not steps:
        raise NewWordError(f"the demonstrations of {word!r} place no visible block: nothing to learn from")
    for p in grounder.parameters():
        p.requires_grad_(False)
    mean = torch.stack([s.colour_space[s.moved] for s in steps]).mean(0)
    new = torch.nn.Parameter(mean + 0.5 * torch.randn_like(mean))
    opt = torch.optim.Adam([new], lr=config.lr)
    gen = torch.Generator().manual_seed(config.seed)
    probe_space = {k: grounder.features(v)[0] for k, v in (probes or {}).items()}
    losses: list[float] = []
    curves: dict[str, list[float]] = {k: [] for k in probe_space}
    for _ in range(config.iterations):
        loss = torch.zeros(())
        for s in steps:
            logit = grounder.logits_against(s.colour_space, new.reshape(1, -1))[:, 0]
            log_mask = F.logsigmoid(logit) + s.log_shape
            avail = torch.ones(len(log_mask), dtype=torch.bool)
            sample = masked_gumbel_select(log_mask, avail, config.tau, gen, hard=False)
            loss = loss - torch.log(sample[s.moved] + 1e-9) - F.logsigmoid(logit[s.moved])
            if bool(s.known.any()):
                loss = loss - F.logsigmoid(-logit[s.known]).mean()
        loss = loss / len(steps)
        known = F.normalize(grounder.color_emb, dim=1) @ F.normalize(new, dim=0)
        loss = loss + F.relu(known - config.separation).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
        with torch.no_grad():
            for k, space in probe_space.items():
                name = k.split(":")[0]
                if name == word:
                    logit = grounder.logits_against(space, new.reshape(1, -1))[:, 0]
                else:
                    logit = grounder.logits_against(space, grounder.color_emb)[
                        :, grounder.config.colors.index(name)
                    ]
                curves[k].append(float(torch.sigmoid(logit).mean()))
    out = grounder.with_color(word, new.detach())
    return NewWordResult(out, tuple(losses), {k: tuple(v) for k, v in curves.items()})


def selection_accuracy(grounder: Grounder, crops: torch.Tensor, colors: Sequence[str], word: str) -> float:
    """Fraction of crops on which `filter(word, any)` decides right (mask >= 0.5 exactly for that colour)."""
    with torch.no_grad():
        cl, _ = grounder(crops)
    p = torch.sigmoid(cl[:, grounder.config.colors.index(word)]).numpy()
    truth = np.array([c == word for c in colors])
    return float(((p >= 0.5) == truth).mean())

"""A new shape word learned from demonstrations of a known concept, everything else frozen.

The shape counterpart of spg.perception.new_word (paper App. "Disentanglement"): "build a tower
of size 3 using red cubes" names a shape the grounding network does not know. At every
placement the block that moved is the one `filter(colour, 'cube')` must select among the
blocks still available, so only the new word's embedding in the *shape* space is trained: a
masked gumbel-softmax over log P(colour) + log P(cube), the CNN, both projections and every
other word's embedding frozen. The instruction's colour must be known (two new words at once
are not told apart by one selection). Negatives: blocks not of the instruction's colour that
the network is sure have a known shape (those of the colour may be spares of the new shape:
neither); the new embedding keeps away from the known shapes' embeddings.

The word is learned only when the frozen shape space tells it apart: on the demonstrations'
own placements the moved block must read the word (P >= 0.5) and the negatives must not, each
at least `fit` of the time; else NewWordError (the network has no feature that separates it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import torch
import torch.nn.functional as F

from spg.ground.demonstration import ImagesDemonstration
from spg.perception.demos import SeenFrame, perceive_frames, track_objects
from spg.perception.grounding_net import Grounder, masked_gumbel_select
from spg.perception.new_word import NewWordConfig, NewWordError, NewWordResult
from spg.sketch.parser import parse_instruction

FIT = 0.9
"""Share of placements on which the moved block must read the new word, and negatives must not."""


@dataclass(frozen=True)
class ShapeStep:
    """One placement: the available blocks' shape-space vectors (N, D), log P(colour) (N,), the moved one,
    and the negatives (N,) bool."""

    shape_space: torch.Tensor
    log_color: torch.Tensor
    moved: int
    negative: torch.Tensor


def shape_steps(
    frames: Sequence[SeenFrame], grounder: Grounder, color: str | None, edge: float, sure: float
) -> list[ShapeStep]:
    """Per placement of one demonstration: the blocks still available and the one that moved."""
    tracks, assigned = track_objects(list(frames), edge)
    colors = grounder.config.colors
    placed: set[int] = set()
    out = []
    for t in range(len(frames) - 1):
        moved = [
            tr.id
            for tr in tracks
            if math.dist(tr.history[t][0], tr.history[t + 1][0]) > edge / 4 and tr.id not in placed
        ]
        avail = [(di, tid) for di, tid in enumerate(assigned[t]) if tid not in placed]
        for m in moved:
            placed.add(m)
            index = [k for k, (_di, tid) in enumerate(avail) if tid == m]
            if not index:
                continue  # hidden before it was picked: nothing to learn from
            crops = torch.from_numpy(frames[t].crops[[di for di, _tid in avail]])
            with torch.no_grad():
                _, space = grounder.features(crops)
                colour_logits, shape_logits = grounder(crops)
            if color is None or color not in colors:
                log_color = torch.zeros(len(avail))
                of_colour = torch.ones(len(avail), dtype=torch.bool)
            else:
                log_color = F.logsigmoid(colour_logits[:, colors.index(color)])
                of_colour = log_color.exp() >= 0.5
            negative = (torch.sigmoid(shape_logits).max(dim=1).values >= sure) & ~of_colour
            negative[index[0]] = False
            out.append(ShapeStep(space, log_color, index[0], negative))
    return out


def _fits(steps: Sequence[ShapeStep], grounder: Grounder, new: torch.Tensor) -> tuple[float, float]:
    """Shares of placements where the moved block reads the word, and where no negative does."""
    hit = clean = 0
    for s in steps:
        p = torch.sigmoid(grounder.logits_against(s.shape_space, new.reshape(1, -1))[:, 0])
        hit += bool(p[s.moved] >= 0.5)
        clean += not bool((p[s.negative] >= 0.5).any())
    return hit / len(steps), clean / len(steps)


def learn_shape_word(
    word: str,
    demos: Sequence[tuple[ImagesDemonstration, Path]],
    grounder: Grounder,
    config: NewWordConfig = NewWordConfig(),
    fit: float = FIT,
) -> NewWordResult:
    """Learn `word`'s shape embedding from images-only demonstrations (demo, its folder)."""
    if word in grounder.config.shapes:
        raise NewWordError(f"shape {word!r} is known already")
    torch.manual_seed(config.seed)
    steps: list[ShapeStep] = []
    for demo, folder in demos:
        sketch = parse_instruction(demo.instruction)
        if sketch.color is not None and sketch.color not in grounder.config.colors:
            raise NewWordError(
                f"the instruction names two new words ({sketch.color!r} and {word!r}): one placement "
                "cannot tell which word selects; teach one first"
            )
        frames = perceive_frames(demo, folder, grounder)
        steps += shape_steps(frames, grounder, sketch.color, demo.edge, config.known_confidence)
    if not steps:
        raise NewWordError(f"the demonstrations of {word!r} place no visible block: nothing to learn from")
    for p in grounder.parameters():
        p.requires_grad_(False)
    mean = torch.stack([s.shape_space[s.moved] for s in steps]).mean(0)
    new = torch.nn.Parameter(mean + 0.5 * torch.randn_like(mean))
    opt = torch.optim.Adam([new], lr=config.lr)
    gen = torch.Generator().manual_seed(config.seed)
    losses: list[float] = []
    for _ in range(config.iterations):
        loss = torch.zeros(())
        for s in steps:
            logit = grounder.logits_against(s.shape_space, new.reshape(1, -1))[:, 0]
            log_mask = F.logsigmoid(logit) + s.log_color
            avail = torch.ones(len(log_mask), dtype=torch.bool)
            sample = masked_gumbel_select(log_mask, avail, config.tau, gen, hard=False)
            loss = loss - torch.log(sample[s.moved] + 1e-9) - F.logsigmoid(logit[s.moved])
            if bool(s.negative.any()):
                loss = loss - F.logsigmoid(-logit[s.negative]).mean()
        loss = loss / len(steps)
        known = F.normalize(grounder.shape_emb, dim=1) @ F.normalize(new, dim=0)
        loss = loss + F.relu(known - config.separation).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss.detach()))
    with torch.no_grad():
        hit, clean = _fits(steps, grounder, new.detach())
    if hit < fit or clean < fit:
        raise NewWordError(
            f"the network's frozen shape features do not tell {word!r} apart: the moved block reads it on "
            f"{hit:.0%} of {len(steps)} placements, and no other-shaped block on {clean:.0%} (need {fit:.0%})"
        )
    out = grounder.with_shape(word, new.detach())
    return NewWordResult(out, tuple(losses), {"moved reads the word": (hit,), "negatives do not": (clean,)})

"""A learned structure discriminator (StructDiffusion's +G): real arrangements vs implausible ones.

StructDiffusion (Liu et al. 2023) ranks its diffusion samples with a learned discriminator
trained to tell physically valid scenes from perturbed ones. Ours is a small transformer over
object tokens: every block's position (edges; x, y relative to the head's start, z above the
table) and whether it belongs to the structure; it outputs one logit, "this arrangement is real".

Positives are the states the learning demonstrations show (every keyframe: each prefix of a
build stands), slightly jittered. Negatives are the same states with one structure block
perturbed: a random lateral offset off the lattice, lifted (floating), pushed into another block
(interpenetrating), or sunk into the table. Nothing else is used: the training data stays the
learning demonstrations SPG gets.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Sequence

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from spg.baselines.features import MOVE_TOLERANCE, scene_arrays
from spg.baselines.model import POSITION_SCALE
from spg.ground.demonstration import Demonstration

PERTURBATIONS: tuple[str, ...] = ("offset", "float", "interpenetrate", "sink")
FREQUENCIES: tuple[float, ...] = (0.5, 1.0, 2.0)  # cycles per edge of the positional encoding


def fourier(positions: torch.Tensor) -> torch.Tensor:
    """Positions (..., 3) in edges -> [p / POSITION_SCALE, sin(2 pi f p), cos(2 pi f p) for f in FREQUENCIES].

    The usual sinusoidal encoding (as NeRF's): it lets the network see where a block sits within a
    cell, not only which cell.
    """
    feats = [positions / POSITION_SCALE]
    for f in FREQUENCIES:
        a = 2 * torch.pi * f * positions
        feats += [torch.sin(a), torch.cos(a)]
    return torch.cat(feats, dim=-1)


@dataclass(frozen=True)
class DiscriminatorConfig:
    """Architecture and training: width, depth, attention heads, Adam steps, batch, learning rate.

    jitter: standard deviation (edges) of the noise added to real states, so that near-lattice
    samples are still recognised; seed: torch/numpy seed of the perturbations.
    """

    d_model: int = 32
    layers: int = 2
    n_heads: int = 4
    steps: int = 300
    batch: int = 32
    lr: float = 2e-3
    jitter: float = 0.05
    seed: int = 0

    def to_dict(self) -> dict[str, object]:
        """JSON-able form (stored in the checkpoint)."""
        return asdict(self)


class StructureDiscriminator(nn.Module):
    """Transformer encoder over block tokens -> one logit per arrangement (real vs implausible)."""

    def __init__(self, config: DiscriminatorConfig) -> None:
        """Build the layers of `config` (only d_model, layers and n_heads matter here)."""
        super().__init__()
        d = config.d_model
        self.config = config
        self.position = nn.Linear(3 * (1 + 2 * len(FREQUENCIES)), d)
        self.member = nn.Embedding(2, d)
        layer = nn.TransformerEncoderLayer(
            d, config.n_heads, dim_feedforward=2 * d, dropout=0.0, batch_first=True
        )
        self.encoder = nn.TransformerEncoder(layer, config.layers, enable_nested_tensor=False)
        self.out = nn.Sequential(nn.Linear(2 * d, d), nn.SiLU(), nn.Linear(d, 1))

    def forward(self, positions: torch.Tensor, member: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """Logits (B,) of arrangements.

        positions (B, N, 3): x, y relative to the head's start, z above the table, in edges;
        member (B, N) bool: the block belongs to the structure; mask (B, N) bool: a real block.
        """
        tok = self.position(fourier(positions)) + self.member(member.long())
        h = self.encoder(tok, src_key_padding_mask=~mask)
        m = mask[..., None].float()
        mean = (h * m).sum(1) / m.sum(1).clamp(min=1.0)
        mx = h.masked_fill(~mask[..., None], -1e4).max(1).values
        return self.out(torch.cat([mean, mx], dim=1))[:, 0]


@dataclass(frozen=True)
class States:
    """Padded arrangements: positions (S, N, 3) edges (z above the table), member and mask (S, N)."""

    positions: torch.Tensor
    member: torch.Tensor
    mask: torch.Tensor


def arrangement(positions: np.ndarray, table_z: float) -> np.ndarray:
    """Positions (edges relative to the head's start) with z measured above the table instead."""
    out = np.asarray(positions, dtype=np.float64).copy()
    out[:, 2] -= table_z
    return out


def demo_states(demo: Demonstration) -> list[tuple[np.ndarray, np.ndarray]]:
    """Every keyframe of a demonstration as (positions with z above the table, structure membership)."""
    table_z = (demo.edge / 2 - demo.start_head[2]) / demo.edge
    ids0, first = scene_arrays(demo.keyframes[0], demo.start_head, demo.edge)
    out = []
    for frame in demo.keyframes:
        ids, pos = scene_arrays(frame, demo.start_head, demo.edge)
        at = dict(zip(ids, pos))
        p = np.array([at[i] for i in ids0]).reshape(-1, 3)
        member = np.linalg.norm(p - first, axis=1) > MOVE_TOLERANCE
        out.append((arrangement(p, table_z), member))
    return out


def pad_states(states: Sequence[tuple[np.ndarray, np.ndarray]]) -> States:
    """Stack arrangements of different sizes into padded tensors."""
    n = max(max(len(p) for p, _ in states), 1)
    s = len(states)
    pos = torch.zeros(s, n, 3)
    member = torch.zeros(s, n, dtype=torch.bool)
    mask = torch.zeros(s, n, dtype=torch.bool)
    for i, (p, m) in enumerate(states):
        k = len(p)
        pos[i, :k] = torch.from_numpy(np.asarray(p, dtype=np.float32))
        member[i, :k] = torch.from_numpy(np.asarray(m, dtype=bool))
        mask[i, :k] = True
    return States(pos, member, mask)


def perturb(batch: States, gen: torch.Generator, only: int | None = None) -> States:
    """One block of each arrangement made implausible (a structure block when there is one).

    offset: moved 0.3-0.7 edges sideways (off the lattice) and, when it rests on the table,
    lifted by 0.5-1.5 edges; float: lifted 0.4-2 edges; interpenetrate: put within 0.45 edges of
    another block; sink: lowered 0.4-0.9 edges. only: the index in PERTURBATIONS to apply to
    every arrangement (None: a random one each).
    """
    pos = batch.positions.clone()
    b, n, _ = pos.shape
    rows = torch.arange(b)
    # the perturbed block: uniform among structure blocks, else among all blocks
    weights = torch.where(batch.member.any(1, keepdim=True), batch.member.float(), batch.mask.float())
    j = torch.multinomial(weights + 1e-9 * batch.mask.float(), 1, generator=gen)[:, 0]
    kind = torch.randint(len(PERTURBATIONS), (b,), generator=gen)
    if only is not None:
        kind = torch.full((b,), only, dtype=torch.long)
    u = torch.rand(b, 4, generator=gen)
    sign = torch.where(torch.rand(b, 2, generator=gen) < 0.5, -1.0, 1.0)
    p = pos[rows, j]
    on_table = p[:, 2].abs() < 0.3
    lateral = torch.zeros(b, 3)
    axis = (u[:, 3] < 0.5).long()
    lateral[rows, axis] = sign[:, 0] * (0.3 + 0.4 * u[:, 0])
    lateral[:, 2] = torch.where(on_table, 0.5 + u[:, 1], torch.zeros(b))
    lift = torch.zeros(b, 3)
    lift[:, 2] = 0.4 + 1.6 * u[:, 1]
    sink = torch.zeros(b, 3)
    sink[:, 2] = -(0.4 + 0.5 * u[:, 1])
    # interpenetrate: onto another real block, within 0.45 edges
    other_w = batch.mask.float().clone()
    other_w[rows, j] = 0.0
    has_other = other_w.sum(1) > 0
    k = torch.multinomial(other_w + 1e-9, 1, generator=gen)[:, 0]
    near = (torch.rand(b, 3, generator=gen) - 0.5) * 0.9
    into = torch.where(has_other[:, None], pos[rows, k] + near - p, lift)
    delta = torch.stack([lateral, lift, into, sink], dim=1)[rows, kind]
    pos[rows, j] = p + delta
    return States(pos, batch.member, batch.mask)


def _jitter(batch: States, sigma: float, gen: torch.Generator) -> States:
    """Real arrangements with a little noise on every block."""
    noise = torch.randn(batch.positions.shape, generator=gen) * sigma
    return States(batch.positions + noise * batch.mask[..., None], batch.member, batch.mask)


def _take(states: States, idx: torch.Tensor) -> States:
    """A batch of the given rows, trimmed to their largest scene."""
    mask = states.mask[idx]
    n = max(int(mask.sum(1).max()), 1)
    return States(states.positions[idx, :n], states.member[idx, :n], mask[:, :n])


def _slice(states: States, rows: slice) -> States:
    """Some rows of a batch (same width)."""
    return States(states.positions[rows], states.member[rows], states.mask[rows])


def train_discriminator(
    demos: Sequence[Demonstration], config: DiscriminatorConfig = DiscriminatorConfig()
) -> tuple[StructureDiscriminator, dict[str, object]]:
    """Train on the demonstrations' keyframes (positives) and their perturbations (negatives).

    Returns the model (eval mode) and its training record (states, steps, final loss and
    accuracy on a fresh held-out batch of real and perturbed states).
    """
    torch.manual_seed(config.seed)
    gen = torch.Generator().manual_seed(config.seed)
    states = pad_states([s for d in demos for s in demo_states(d)])
    total = states.positions.shape[0]
    model = StructureDiscriminator(config)
    opt = torch.optim.Adam(model.parameters(), lr=config.lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, max(config.steps, 1))
    half = max(config.batch // 2, 1)
    labels = torch.cat([torch.ones(half), torch.zeros(half)])
    model.train()
    running = 0.0
    for step in range(config.steps):
        both = _take(states, torch.randint(total, (2 * half,), generator=gen))
        real = _jitter(_slice(both, slice(0, half)), config.jitter, gen)
        fake = _jitter(perturb(_slice(both, slice(half, 2 * half)), gen), config.jitter, gen)
        logits = model(
            torch.cat([real.positions, fake.positions]),
            torch.cat([real.member, fake.member]),
            torch.cat([real.mask, fake.mask]),
        )
        loss = F.binary_cross_entropy_with_logits(logits, labels)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        running = 0.98 * running + 0.02 * float(loss.detach()) if step else float(loss.detach())
    model.eval()
    check = _take(states, torch.randint(total, (min(total, 128),), generator=gen))
    with torch.no_grad():
        real = _jitter(check, config.jitter, gen)
        accuracy = {"real": float((model(real.positions, real.member, real.mask) > 0).float().mean())}
        for i, name in enumerate(PERTURBATIONS):
            fake = _jitter(perturb(check, gen, i), config.jitter, gen)
            accuracy[name] = float((model(fake.positions, fake.member, fake.mask) <= 0).float().mean())
    record: dict[str, object] = {
        "states": total,
        "steps": config.steps,
        "examples_seen": config.steps * 2 * half,
        "final_loss": round(running, 4),
        "held_out_accuracy": {k: round(v, 3) for k, v in accuracy.items()},
        "config": config.to_dict(),
    }
    return model, record


def score_arrangements(
    model: StructureDiscriminator,
    positions: np.ndarray,
    member: np.ndarray,
    draws: np.ndarray,
    table_z: float,
) -> np.ndarray:
    """The discriminator's logit for each sample: (k,) from draws (k, n, 3) of the members' targets.

    positions (n, 3): the scene (edges relative to the head's start); member (n,) the blocks that
    move; draws: predicted targets (same frame); table_z: z of a block resting on the table.
    """
    k = len(draws)
    final = np.repeat(np.asarray(positions, dtype=np.float64)[None], k, axis=0)
    final[:, member] = draws[:, member]
    pos = torch.from_numpy(np.stack([arrangement(f, table_z) for f in final]).astype(np.float32))
    mem = torch.from_numpy(np.repeat(np.asarray(member, dtype=bool)[None], k, axis=0))
    mask = torch.ones(mem.shape, dtype=torch.bool)
    with torch.no_grad():
        return model(pos, mem, mask).numpy().astype(np.float64)

"""The StructDiffusion-style transformer: language tokens + object tokens -> per-object outputs.

One architecture, two heads (as in StructDiffusion's pipeline of an object selector and a pose
diffusion model, Liu et al. 2023):

* ``select``: a logit per object, "this block belongs to the structure" (the baseline without a
  grounder chooses its blocks with it);
* ``denoise``: the noise in each selected block's noisy target position at a diffusion step
  (DDPM, epsilon prediction); the time step is one more token.

Tokens: every word of the instruction (learned embedding + position), the time step, and every
object (colour + shape embeddings, its position, whether it is selected, its slot among the
selected blocks -- learned from the order the demonstration placed them in; at prediction the
scene order, blocks of one kind being interchangeable --, its noisy target).
Positions are in block edges relative to the head's start, divided by ``POSITION_SCALE``;
targets divided by ``TARGET_SCALE`` so the diffusion works on numbers of order one.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import torch
import torch.nn as nn

POSITION_SCALE = 10.0  # edges
TARGET_SCALE = 4.0  # edges
MAX_RANK = 128  # slots of the selected blocks (see features.Example.slots)
HEADS: tuple[str, ...] = ("select", "denoise")


@dataclass(frozen=True)
class ModelConfig:
    """Architecture: vocabulary size, attribute counts, width, depth, attention heads, which head."""

    vocab_size: int
    n_colors: int
    n_shapes: int
    head: str = "denoise"
    d_model: int = 64
    layers: int = 2
    n_heads: int = 4
    max_words: int = 24
    numbers: bool = False  # numbers in the instruction are values (a NUM token + its value), not words
    count: bool = False  # the number of selected blocks is an input (a value on the time token)
    attributes: bool = True  # colour and shape of each object are inputs (False: the denoiser of a
    # grounded model, which knows the blocks to move and must not key on what they look like)
    context: bool = True  # the blocks that do not move are inputs too (False: the denoiser sees only
    # the blocks to place, as StructDiffusion's pose diffusion sees only the objects to rearrange)

    def to_dict(self) -> dict[str, object]:
        """JSON-able form (stored in the checkpoint)."""
        return asdict(self)


NUMBER_SCALE = 10.0


def number_features(v: torch.Tensor) -> torch.Tensor:
    """Numbers (...) -> (..., 2): value / NUMBER_SCALE and log(1 + value) (sizes 6..10 stay in range)."""
    return torch.stack([v / NUMBER_SCALE, torch.log1p(v.clamp(min=0))], dim=-1)


def time_features(t: torch.Tensor, dim: int) -> torch.Tensor:
    """Sinusoidal features of integer diffusion steps t (batch,) -> (batch, dim)."""
    half = dim // 2
    freqs = torch.exp(-math.log(1000.0) * torch.arange(half, dtype=torch.float32) / max(half - 1, 1))
    angles = t.float()[:, None] * freqs[None, :]
    return torch.cat([torch.sin(angles), torch.cos(angles)], dim=1)


class StructTransformer(nn.Module):
    """Transformer encoder over [words | time | objects]; outputs per object (1 logit or 3 noise values)."""

    def __init__(self, config: ModelConfig) -> None:
        """Build the layers described by `config` (see ModelConfig)."""
        super().__init__()
        if config.head not in HEADS:
            raise ValueError(f"unknown head {config.head!r} (expected one of: {', '.join(HEADS)})")
        d = config.d_model
        self.config = config
        self.word = nn.Embedding(config.vocab_size, d, padding_idx=0)
        self.word_pos = nn.Embedding(config.max_words, d)
        self.kind = nn.Embedding(3, d)  # word, time, object
        self.color = nn.Embedding(config.n_colors, d)
        self.shape = nn.Embedding(config.n_shapes, d)
        self.position = nn.Linear(3, d)
        self.selected = nn.Embedding(2, d)
        self.rank = nn.Embedding(MAX_RANK, d)
        self.noisy = nn.Linear(3, d)
        self.time = nn.Sequential(nn.Linear(d, d), nn.SiLU(), nn.Linear(d, d))
        layer = nn.TransformerEncoderLayer(
            d, config.n_heads, dim_feedforward=2 * d, dropout=0.0, batch_first=True
        )
        self.encoder = nn.TransformerEncoder(layer, config.layers, enable_nested_tensor=False)
        self.out = nn.Linear(d, 1 if config.head == "select" else 3)
        if config.numbers:
            self.number = nn.Linear(2, d)  # (value / NUMBER_SCALE, log value)
        if config.count:
            self.n_selected = nn.Linear(2, d)

    def forward(
        self,
        words: torch.Tensor,
        colors: torch.Tensor,
        shapes: torch.Tensor,
        positions: torch.Tensor,
        selected: torch.Tensor,
        noisy: torch.Tensor,
        t: torch.Tensor,
        object_mask: torch.Tensor,
        rank: torch.Tensor | None = None,
        values: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Per-object outputs.

        words (B, W) word ids (0 = padding); colors, shapes (B, N) attribute ids; positions (B, N, 3)
        scaled positions; selected (B, N) 0/1; noisy (B, N, 3) scaled noisy targets (ignored where
        not selected); t (B,) diffusion steps; object_mask (B, N) True for real objects; rank (B, N)
        each selected block's slot (None: all 0); values (B, W) each word's number (0: not a number).
        Returns (B, N) logits (select) or (B, N, 3) predicted noise (denoise).
        """
        b, w = words.shape
        wpos = torch.arange(w).clamp(max=self.config.max_words - 1)
        word_tok = self.word(words) + self.word_pos(wpos)[None] + self.kind.weight[0]
        if self.config.numbers and values is not None:
            word_tok = word_tok + self.number(number_features(values)) * (values > 0)[..., None].float()
        time_tok = self.time(time_features(t, self.config.d_model)) + self.kind.weight[1]
        sel = selected.long()
        if self.config.count:
            n = (selected & object_mask).sum(1).float()
            time_tok = time_tok + self.n_selected(number_features(n))
        time_tok = time_tok[:, None]
        attrs = self.color(colors) + self.shape(shapes) if self.config.attributes else 0.0
        obj_tok = (
            attrs
            + self.position(positions)
            + self.selected(sel)
            + self.noisy(noisy) * sel[..., None].float()
            + self.rank(rank if rank is not None else torch.zeros_like(sel)) * sel[..., None].float()
            + self.kind.weight[2]
        )
        tokens = torch.cat([word_tok, time_tok, obj_tok], dim=1)
        pad = torch.cat([words == 0, torch.zeros(b, 1, dtype=torch.bool), ~object_mask], dim=1)
        h = self.encoder(tokens, src_key_padding_mask=pad)[:, w + 1 :]
        out = self.out(h)
        return out[..., 0] if self.config.head == "select" else out


@dataclass(frozen=True)
class Schedule:
    """A DDPM noise schedule (cosine, Nichol & Dhariwal 2021) with `steps` diffusion steps."""

    steps: int = 50

    def alphas_bar(self) -> torch.Tensor:
        """Cumulative signal fractions alpha_bar_t, t = 0..steps-1 (decreasing from ~1)."""
        s = 0.008
        x = torch.arange(self.steps + 1, dtype=torch.float64) / self.steps
        f = torch.cos((x + s) / (1 + s) * math.pi / 2) ** 2
        ab = (f / f[0])[1:]
        return ab.clamp(1e-5, 1.0).float()

    def betas(self) -> torch.Tensor:
        """Per-step noise variances beta_t."""
        ab = self.alphas_bar()
        prev = torch.cat([torch.ones(1), ab[:-1]])
        return (1 - ab / prev).clamp(1e-5, 0.999)

"""The visual grounding module (paper App. "Architecture for neural modules", "Disentanglement").

A small CNN over object crops gives a feature; two projections map it into a colour space and a
shape space, where each word has its own embedding. The probability that an object is `red`
is sigmoid(scale * cos(colour_proj(f), e_red) + bias), independently per word, so colours and
shapes are disentangled and a new word (`chocolate`) is one more embedding row that can be
learned with everything else frozen. `filter(color, shape)` is the product of the two
probabilities over the scene's objects: a probability mask.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import torch
import torch.nn as nn
import torch.nn.functional as F

from spg.perception.crops import CHANNELS

ANY = frozenset({None, "", "any", "block", "blocks", "object", "objects"})


@dataclass(frozen=True)
class GrounderConfig:
    """Architecture: conv widths, feature size, embedding size, the colour and shape words."""

    colors: tuple[str, ...]
    shapes: tuple[str, ...]
    width: int = 32
    feature: int = 64
    embed: int = 16


OWN_STATS = 10
STUD_BAND = (0.58, 0.8)  # heights above the centre (edges) of a lego stud's top: 0.5 + 0.16
PIP_DARKNESS = 0.35  # a die's black pip: an own pixel darker than this fraction of the block's median


def _pip_pixels(crops: torch.Tensor, own: torch.Tensor) -> torch.Tensor:
    """(N,) own pixels of each crop darker than PIP_DARKNESS x the median own brightness.

    A die's pips are black on its faces, so a die shows some at any size (in 96 % of the crops
    of held-out renders, against 0 % of cubes and 1 % of lego bricks: measured; at 0.5 the
    darker outline pixels of a cube count too, in 24 %); shadows darken a whole face, not
    single pixels of it.
    """
    lum = crops[:, :3].mean(dim=1).flatten(1)
    mine = own.flatten(1) > 0.5
    median = torch.where(mine, lum, torch.full_like(lum, float("nan"))).nanmedian(dim=1).values
    median = torch.nan_to_num(median, nan=0.0)
    return ((lum < PIP_DARKNESS * median[:, None]) & mine).float().sum(dim=1)


def own_stats(crops: torch.Tensor) -> torch.Tensor:
    """(N, 10) statistics of each crop's own pixels (mask-weighted): colour, geometry, pips.

    Mean RGB and its chromaticity (RGB / sum): the block's own colour, apart from its neighbours'
    in the window and from how bright it is lit (hue-aware). The fraction of its pixels, and
    their number / 10 (at most 1), standing in the stud band above its top face: lego studs
    seen in depth, however few pixels they cover on a far block. The fraction of its pixels, and
    their number / 3 (at most 1), much darker than the rest (`_pip_pixels`): a die's pips (one
    pixel of pip already says much).
    """
    w = crops[:, 3:4]
    total = w.sum(dim=(2, 3)).clamp_min(1e-6)
    mean = (crops[:, :3] * w).sum(dim=(2, 3)) / total
    chroma = mean / mean.sum(dim=1, keepdim=True).clamp_min(1e-6)
    h = crops[:, 4:5]
    stud = ((h > STUD_BAND[0]) & (h < STUD_BAND[1])).float() * w
    count = stud.sum(dim=(2, 3))
    pips = _pip_pixels(crops, crops[:, 3]).unsqueeze(1)
    return torch.cat(
        [
            mean,
            chroma,
            count / total,
            (count / 10.0).clamp(max=1.0),
            pips / total,
            (pips / 3.0).clamp(max=1.0),
        ],
        dim=1,
    )


class Grounder(nn.Module):
    """Crops (N, 5, 16, 16) -> colour and shape probabilities per word (independent sigmoids).

    The CNN's pooled features and the own pixels' colour and stud statistics (`own_stats`) go through
    one hidden layer into the feature vector both spaces project from.
    """

    def __init__(self, config: GrounderConfig) -> None:
        super().__init__()
        self.config = config
        w = config.width
        self.encoder = nn.Sequential(
            nn.Conv2d(CHANNELS, w, 3, padding=1),
            nn.ReLU(),
            nn.Conv2d(w, w, 3, padding=1, stride=2),
            nn.ReLU(),
            nn.Conv2d(w, 2 * w, 3, padding=1, stride=2),
            nn.ReLU(),
            nn.AdaptiveAvgPool2d(1),
            nn.Flatten(),
        )
        self.head = nn.Sequential(nn.Linear(2 * w + OWN_STATS, config.feature), nn.ReLU())
        self.color_proj = nn.Linear(config.feature, config.embed)
        self.shape_proj = nn.Linear(config.feature, config.embed)
        self.color_emb = nn.Parameter(torch.randn(len(config.colors), config.embed))
        self.shape_emb = nn.Parameter(torch.randn(len(config.shapes), config.embed))
        self.scale = nn.Parameter(torch.tensor(8.0))
        self.bias = nn.Parameter(torch.tensor(-4.0))

    def features(self, crops: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Unit vectors of each crop in the colour space and in the shape space."""
        f = self.head(torch.cat([self.encoder(crops), own_stats(crops)], dim=1))
        return F.normalize(self.color_proj(f), dim=1), F.normalize(self.shape_proj(f), dim=1)

    def logits_against(self, space: torch.Tensor, embeddings: torch.Tensor) -> torch.Tensor:
        """(N, K) logits of N objects (unit vectors in one space) against K word embeddings.

        Word by word: each column is the same computation (an (N, E) @ (E, 1) product) whatever
        the number of words, so a word's logits do not depend on which other words the network
        knows; one (N, E) @ (E, K) product would run a kernel chosen by K (and the CPU), and a
        network that learned one more word (`with_color`) would move the known words' logits in
        their last bits.
        """
        columns = [space @ F.normalize(e.reshape(1, -1), dim=1).T for e in embeddings]
        return self.scale * torch.cat(columns, dim=1) + self.bias

    def forward(self, crops: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(colour logits (N, colours), shape logits (N, shapes))."""
        c, s = self.features(crops)
        return self.logits_against(c, self.color_emb), self.logits_against(s, self.shape_emb)

    def with_color(self, name: str, embedding: torch.Tensor) -> Grounder:
        """A copy that knows one more colour word, with the given embedding (everything else equal)."""
        cfg = GrounderConfig(
            self.config.colors + (name,),
            self.config.shapes,
            self.config.width,
            self.config.feature,
            self.config.embed,
        )
        out = Grounder(cfg)
        state = dict(self.state_dict())
        state["color_emb"] = torch.cat([self.color_emb.detach(), embedding.detach().reshape(1, -1)])
        out.load_state_dict(state)
        out.eval()
        return out

    def with_shape(self, name: str, embedding: torch.Tensor) -> Grounder:
        """A copy that knows one more shape word, with the given embedding (everything else equal)."""
        cfg = GrounderConfig(
            self.config.colors,
            self.config.shapes + (name,),
            self.config.width,
            self.config.feature,
            self.config.embed,
        )
        out = Grounder(cfg)
        state = dict(self.state_dict())
        state["shape_emb"] = torch.cat([self.shape_emb.detach(), embedding.detach().reshape(1, -1)])
        out.load_state_dict(state)
        out.eval()
        return out


@dataclass(frozen=True)
class Attributes:
    """Per object: probability of each colour word and each shape word (independent, in [0, 1])."""

    colors: dict[str, float]
    shapes: dict[str, float]

    @property
    def color(self) -> str:
        """The most probable colour word."""
        return max(self.colors, key=lambda k: self.colors[k])

    @property
    def shape(self) -> str:
        """The most probable shape word."""
        return max(self.shapes, key=lambda k: self.shapes[k])


def attributes(model: Grounder, crops: torch.Tensor) -> list[Attributes]:
    """Colour and shape probabilities of each crop."""
    with torch.no_grad():
        cl, sl = model(crops)
    pc, ps = torch.sigmoid(cl), torch.sigmoid(sl)
    cfg = model.config
    return [
        Attributes(
            {c: float(pc[i, j]) for j, c in enumerate(cfg.colors)},
            {s: float(ps[i, j]) for j, s in enumerate(cfg.shapes)},
        )
        for i in range(len(crops))
    ]


def _word_probability(probs: dict[str, float], word: object) -> float:
    """P(word) of one object; 'any' is certain; 'die' is 'dice'; an unknown word has probability 0."""
    if word in ANY:
        return 1.0
    key = "dice" if word == "die" else str(word)
    return probs.get(key, 0.0)


def filter_mask(objects: Sequence[Attributes], color: object, shape: object) -> list[float]:
    """filter(color, shape) as a probability mask over the objects: P(color) * P(shape)."""
    return [_word_probability(o.colors, color) * _word_probability(o.shapes, shape) for o in objects]


def masked_gumbel_select(
    logits: torch.Tensor,
    available: torch.Tensor,
    tau: float,
    generator: torch.Generator | None = None,
    hard: bool = True,
) -> torch.Tensor:
    """A gumbel-softmax choice of one available object; unavailable ones get probability 0.

    `logits` (N,): log selection weights (e.g. log of the filter mask); `available` (N,) bool:
    objects not yet used; `tau`: temperature. `hard`: one-hot forward with the soft sample's
    gradient (straight-through); else the relaxed sample itself. Gradients flow into `logits`.
    """
    u = torch.rand(logits.shape, generator=generator).clamp(1e-9, 1.0 - 1e-9)
    g = -torch.log(-torch.log(u))
    z = (logits + g) / tau
    z = z.masked_fill(~available, float("-inf"))
    soft = torch.softmax(z, dim=0)
    if not hard:
        return soft
    one_hot = F.one_hot(soft.argmax(), len(soft)).to(soft.dtype)
    return one_hot + soft - soft.detach()

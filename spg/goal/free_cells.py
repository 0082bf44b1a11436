"""Groundings of will-not-be-floating (on the table?) and place-random (where is free table?).

Two back-ends, in a name-keyed registry the configuration (and the CLI) reads:
- "neural": the paper's pre-trained on-table classifier and VAE (`spg.neural`, checkpoints in
  $SPG_NEURAL_DIR): boxes in, P(on table) / sampled boxes out.
- "analytic": the ground truth they are measured against: the centre's height and the table
  extent; positions drawn uniformly over the table.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Protocol

import numpy as np

from spg.core.registry import Registry
from spg.neural.boxes import analytic_on_table, boxes_of_blocks, positions_of_boxes
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

if TYPE_CHECKING:  # torch and the neural modules are imported when the neural grounding is made
    from spg.neural.checkpoints import NeuralModules
    from spg.neural.models import VAE


class Grounding(Protocol):
    """What the planner asks of the world beyond geometry."""

    name: str

    def on_table(self, positions: np.ndarray) -> np.ndarray:
        """(n,) bool: would a block centred at each of `positions` (n, 3, m) rest on the table top."""
        ...

    def sample_table(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n candidate table positions (n, 3, m; centre height edge/2) for place-random."""
        ...


class AnalyticGrounding:
    """The analytic counterpart: height within a quarter edge of the table top, inside the table."""

    name = "analytic"

    def __init__(self, world: WorldConfig) -> None:
        self.world = world

    def on_table(self, positions: np.ndarray) -> np.ndarray:
        """Ground truth of the on-table classifier."""
        return analytic_on_table(np.asarray(positions, float).reshape(-1, 3), self.world)

    def sample_table(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Uniform positions over the table, one edge in from its border."""
        w = self.world
        x = rng.uniform(-w.table_half_x + w.edge, w.table_half_x - w.edge, n)
        y = rng.uniform(-w.table_half_y + w.edge, w.table_half_y - w.edge, n)
        return np.stack([x, y, np.full(n, w.block_z)], axis=1)


class NeuralGrounding:
    """The pre-trained on-table classifier and VAE behind the two precondition/action groundings."""

    name = "neural"

    def __init__(self, modules: NeuralModules, world: WorldConfig) -> None:
        from spg.neural.adapters import NeuralOnTable

        self.world = world
        self.camera = Camera(world.camera)
        self.classifier = NeuralOnTable(modules.table_classifier, world)
        self.vae: VAE = modules.vae.eval()

    def on_table(self, positions: np.ndarray) -> np.ndarray:
        """P(on table) > 0.5 from the classifier, on the boxes of unrotated blocks at `positions`."""
        p = np.asarray(positions, float).reshape(-1, 3)
        return self.classifier.mask(boxes_of_blocks(self.camera, p, self.world.edge))

    def sample_table(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Boxes drawn from the VAE's prior, back-projected, snapped to the table top."""
        import torch

        gen = torch.Generator().manual_seed(int(rng.integers(0, 2**62)))
        threads = torch.get_num_threads()
        torch.set_num_threads(1)
        try:
            boxes = self.vae.sample(n, generator=gen).double().numpy()
        finally:
            torch.set_num_threads(threads)
        pos = positions_of_boxes(self.camera, boxes, self.world.edge)
        pos[:, 2] = self.world.block_z
        return pos


@lru_cache(maxsize=4)
def _modules(directory: str | None) -> NeuralModules:
    """Load (once per folder) the pre-trained modules."""
    from spg.neural.planner_modules import ensure_modules

    return ensure_modules(Path(directory) if directory else None, log=lambda _m: None, progress=False)


def _analytic(world: WorldConfig, _directory: Path | None) -> Grounding:
    return AnalyticGrounding(world)


def _neural(world: WorldConfig, directory: Path | None) -> Grounding:
    return NeuralGrounding(_modules(str(directory) if directory else None), world)


GroundingFactory = Callable[[WorldConfig, Path | None], Grounding]
GROUNDINGS: Registry[GroundingFactory] = Registry("grounding")
GROUNDINGS.register("analytic", _analytic)
GROUNDINGS.register("neural", _neural)


def make_grounding(name: str, world: WorldConfig, directory: Path | None = None) -> Grounding:
    """The grounding registered under `name` (checkpoints from `directory` for "neural")."""
    if name not in GROUNDINGS:
        raise ValueError(f"unknown grounding {name!r} (expected one of: {', '.join(GROUNDINGS)})")
    return GROUNDINGS.get(name)(world, directory)

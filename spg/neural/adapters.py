"""The pre-trained modules behind the planner's interfaces (HeadMover, PrimitivePolicy, ...).

World positions go through the camera into boxes, through the network, and back: every
adapter speaks the same types as its analytic counterpart so the two can be swapped and compared.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import Iterator, Sequence

import numpy as np
import torch

from spg.core.movers import POLICY_ACTIONS, AnalyticHeadMover, PolicyAction  # noqa: F401 (re-exported)
from spg.core.types import Box, Direction, Vec3
from spg.neural.boxes import analytic_on_table, boxes_of_blocks, overlaps_any, positions_of_boxes
from spg.neural.checkpoints import NeuralModules
from spg.neural.corpus import DIRECTIONS
from spg.neural.models import VAE, ActionSimulator, ReactivePolicy, TableClassifier
from spg.world.config import WorldConfig
from spg.world.geometry import Camera


@contextmanager
def _inference() -> Iterator[None]:
    """No autograd, one intra-op thread (tiny batches: threading only adds latency), restored after."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        with torch.no_grad():
            yield
    finally:
        torch.set_num_threads(threads)


def _boxes(boxes: Sequence[Box]) -> np.ndarray:
    """Boxes as an (n, 5) float array."""
    return np.array([b.as_tuple() for b in boxes], float).reshape(-1, 5)


def _box(row: np.ndarray) -> Box:
    """One (5,) row as a Box."""
    return Box(*(float(v) for v in row))


class NeuralHeadMover:
    """move_head by the action simulator: position -> box (camera) -> network -> box -> position."""

    name = "neural"

    def __init__(self, model: ActionSimulator, world: WorldConfig) -> None:
        self.model, self.world, self.camera = model.eval(), world, Camera(world.camera)

    @classmethod
    def from_modules(cls, modules: NeuralModules) -> NeuralHeadMover:
        """The mover of a loaded checkpoint set."""
        return cls(modules.action_simulator, modules.world)

    def move_boxes(self, boxes: np.ndarray, directions: Sequence[Direction]) -> np.ndarray:
        """Predicted next head boxes (n, 5) for head boxes (n, 5), batched."""
        idx = torch.tensor([DIRECTIONS.index(Direction(d)) for d in directions], dtype=torch.long)
        with _inference():
            out = self.model(torch.as_tensor(np.asarray(boxes, np.float32).reshape(-1, 5)), idx)
        return out.double().numpy()

    def move_box(self, box: Box, direction: Direction) -> Box:
        """The head box after one move_head(direction)."""
        return _box(self.move_boxes(_boxes([box]), [direction])[0])

    def move(self, head: Vec3, direction: Direction) -> Vec3:
        """Where one move_head(direction) takes the head (the block centre whose box was predicted)."""
        box = boxes_of_blocks(self.camera, np.asarray([head], float), self.world.edge)
        pos = positions_of_boxes(self.camera, self.move_boxes(box, [direction]), self.world.edge)[0]
        return (float(pos[0]), float(pos[1]), float(pos[2]))


class NeuralPolicy:
    """pi_neural: current head box and next expected box -> one of the 6 primitive actions."""

    name = "pi_neural"

    def __init__(self, model: ReactivePolicy) -> None:
        self.model = model.eval()

    @classmethod
    def from_modules(cls, modules: NeuralModules) -> NeuralPolicy:
        """The policy of a loaded checkpoint set."""
        return cls(modules.reactive_policy)

    def probabilities(self, head_box: Box, next_box: Box) -> tuple[float, ...]:
        """Softmax over POLICY_ACTIONS."""
        h = torch.tensor([head_box.as_tuple()], dtype=torch.float32)
        n = torch.tensor([next_box.as_tuple()], dtype=torch.float32)
        with _inference():
            probs = torch.softmax(self.model(h, n), -1)[0]
        return tuple(float(p) for p in probs)

    def propose(self, head_box: Box, next_box: Box) -> PolicyAction:
        """The primitive action to keep when pruning A_p (the most probable one)."""
        probs = self.probabilities(head_box, next_box)
        return POLICY_ACTIONS[int(np.argmax(probs))]


class NeuralOnTable:
    """The on-table classifier behind will-not-be-floating: does a box rest on the table surface?"""

    name = "neural"

    def __init__(self, model: TableClassifier, world: WorldConfig, threshold: float = 0.5) -> None:
        self.model, self.world, self.threshold = model.eval(), world, threshold
        self.camera = Camera(world.camera)

    @classmethod
    def from_modules(cls, modules: NeuralModules) -> NeuralOnTable:
        """The classifier of a loaded checkpoint set."""
        return cls(modules.table_classifier, modules.world)

    def probabilities(self, boxes: Sequence[Box]) -> np.ndarray:
        """P(on table) for each box, batched."""
        return self._probabilities(_boxes(boxes))

    def _probabilities(self, boxes: np.ndarray) -> np.ndarray:
        """P(on table) (n,) for an (n, 5) box array."""
        if len(boxes) == 0:
            return np.zeros(0)
        with _inference():
            return self.model.probability(torch.as_tensor(boxes, dtype=torch.float32)).double().numpy()

    def mask(self, boxes: np.ndarray) -> np.ndarray:
        """(n,) bool for an (n, 5) box array, batched."""
        return self._probabilities(np.asarray(boxes, float).reshape(-1, 5)) > self.threshold

    def is_on_table(self, box: Box) -> bool:
        """Whether a block with this box would rest on the table."""
        return bool(self.mask(_boxes([box]))[0])

    def position_on_table(self, position: Vec3) -> bool:
        """Whether a block centred at `position` (unrotated) would rest on the table."""
        return self.is_on_table(
            _box(boxes_of_blocks(self.camera, np.asarray([position]), self.world.edge)[0])
        )


class AnalyticOnTable:
    """The analytic counterpart: back-project the box and check the centre's height and extent."""

    name = "analytic"

    def __init__(self, world: WorldConfig) -> None:
        self.world, self.camera = world, Camera(world.camera)

    def mask(self, boxes: np.ndarray) -> np.ndarray:
        """(n,) bool for an (n, 5) box array, batched."""
        return analytic_on_table(
            positions_of_boxes(self.camera, np.asarray(boxes, float), self.world.edge), self.world
        )

    def is_on_table(self, box: Box) -> bool:
        """Whether a block with this box rests on the table."""
        return bool(self.mask(_boxes([box]))[0])

    def position_on_table(self, position: Vec3) -> bool:
        """Whether a block centred at `position` rests on the table."""
        return bool(analytic_on_table(np.asarray([position]), self.world)[0])


class NeuralFreeSpaceSampler:
    """place-random: draw boxes from the VAE until one overlaps no block (and, optionally, is on the table)."""

    name = "vae"

    def __init__(
        self,
        model: VAE,
        world: WorldConfig,
        on_table: NeuralOnTable | AnalyticOnTable | None = None,
        max_tries: int = 256,
    ) -> None:
        self.model, self.world, self.on_table, self.max_tries = model.eval(), world, on_table, max_tries
        self.camera = Camera(world.camera)

    @classmethod
    def from_modules(cls, modules: NeuralModules, check_table: bool = True) -> NeuralFreeSpaceSampler:
        """The sampler of a loaded checkpoint set, checking samples with its on-table classifier."""
        return cls(modules.vae, modules.world, NeuralOnTable.from_modules(modules) if check_table else None)

    def sample_box(self, occupied: Sequence[Box], rng: np.random.Generator) -> Box | None:
        """A free box (seeded by `rng`), or None when `max_tries` samples all collide."""
        gen = torch.Generator().manual_seed(int(rng.integers(0, 2**62)))
        with _inference():
            samples = self.model.sample(self.max_tries, generator=gen).double().numpy()
        ok = ~overlaps_any(samples, _boxes(occupied))
        if self.on_table is not None:
            ok &= self.on_table.mask(samples)
        hits = np.flatnonzero(ok)
        return _box(samples[hits[0]]) if len(hits) else None

    def sample_position(self, occupied: Sequence[Box], rng: np.random.Generator) -> Vec3 | None:
        """A free table position (centre height snapped to the table top), or None."""
        box = self.sample_box(occupied, rng)
        if box is None:
            return None
        pos = positions_of_boxes(self.camera, _boxes([box]), self.world.edge)[0]
        return (float(pos[0]), float(pos[1]), float(self.world.block_z))

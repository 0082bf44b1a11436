"""Where a hand-made demonstration happens: the head's start and the blocks lying about.

Either the blocks of a scene file, with a head start clear of them, or a seeded random scene that
holds one block of each kind the steps need (plus spares) and distractors of other colours.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from spg.core.errors import BadInputError
from spg.core.types import BlockSpec, Vec3
from spg.demos.cells_file import Cell
from spg.sketch.types import ANY, Sketch
from spg.world.config import COLORS, SHAPES, WorldConfig
from spg.world.scenes import SceneError, choose_start, distractor_kinds, scatter_blocks

Kind = tuple[str, str]


class RecordError(BadInputError):
    """A hand-made demonstration that cannot be recorded; the message names the step and the reason."""


@dataclass(frozen=True)
class HandScene:
    """Where a hand-made demonstration happens: the head's start (world m) and the blocks lying about."""

    start: Vec3
    blocks: tuple[BlockSpec, ...]


def concrete_kind(sketch: Sketch, rng: np.random.Generator) -> Kind:
    """A block kind the filter selects; 'any' colour or shape is drawn at random."""
    color = sketch.color if sketch.color != ANY else COLORS[int(rng.integers(len(COLORS)))]
    shape = sketch.shape if sketch.shape != ANY else SHAPES[int(rng.integers(len(SHAPES)))]
    return color, shape


def target_of(start: Vec3, cell: Cell, edge: float) -> Vec3:
    """World centre (m) of a lattice cell relative to the head's start."""
    return (start[0] + cell[0] * edge, start[1] + cell[1] * edge, start[2] + cell[2] * edge)


def random_scene(
    rng: np.random.Generator,
    config: WorldConfig,
    cells: Sequence[Cell],
    kinds: Sequence[Kind],
    at: tuple[float, float] | None = None,
    n_distractors: int = 6,
    spare: int = 2,
) -> HandScene:
    """A seeded scene for the cells: the head's start (`at`, or random keeping the cells on the table),
    one block of each of `kinds` (plus `spare` of the first kind) and distractors of other colours,
    scattered clear of the structure's cells, in random order."""
    start: Vec3 = (at[0], at[1], config.block_z) if at is not None else _start(rng, config, cells)
    keep_out = [target_of(start, c, config.edge) for c in cells]
    want = list(kinds) + [kinds[0]] * spare if kinds else []
    other = distractor_kinds(rng, n_distractors, want[0]) if want else []
    order = rng.permutation(len(want) + len(other))
    every = want + other
    try:
        return HandScene(start, scatter_blocks(rng, config, [every[i] for i in order], keep_out))
    except SceneError as err:
        raise RecordError(f"cannot lay out a scene for {len(cells)} placements: {err}") from None


def _start(rng: np.random.Generator, config: WorldConfig, cells: Sequence[Cell]) -> Vec3:
    """A random head start keeping every cell on the table."""
    try:
        return choose_start(rng, config, list(cells))
    except SceneError as err:
        raise RecordError(f"the cells do not fit on the table: {err}") from None


def start_clear_of(
    rng: np.random.Generator, config: WorldConfig, cells: Sequence[Cell], blocks: Sequence[BlockSpec]
) -> Vec3:
    """A random head start whose cells keep clear of the blocks of a given scene."""
    e = config.edge
    for _ in range(500):
        start = _start(rng, config, cells)
        targets = [target_of(start, c, e) for c in cells]
        if all(
            max(abs(t[0] - b.position[0]), abs(t[1] - b.position[1])) >= 1.2 * e
            for t in targets
            for b in blocks
        ):
            return start
    raise RecordError(
        "no free place on the scene's table for these cells; give the head's start with --at X,Y"
    )

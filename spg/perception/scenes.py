"""Random cluttered scenes for perception: towers (often of one colour), rows, loose blocks, occlusion.

Used to train the grounding network and to measure detection on held-out seeds. Every scene
stands by construction (straight stacks on the table, loose blocks apart) and is settled by
the physics before it is rendered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from spg.core.types import BlockSpec
from spg.world.config import COLORS, SHAPES, WorldConfig


@dataclass(frozen=True)
class SceneRecipe:
    """Size of the random scenes: blocks per scene, stack heights, the colours and shapes drawn.

    one_colour_towers: probability that a stack is all one colour and shape (a tower of
    identical blocks); loose: fraction of the blocks lying alone at a random yaw.
    """

    min_blocks: int = 3
    max_blocks: int = 30
    max_height: int = 5
    one_colour_towers: float = 0.5
    loose: float = 0.3
    colors: tuple[str, ...] = COLORS
    shapes: tuple[str, ...] = SHAPES


LOOSE_RECIPE = SceneRecipe(min_blocks=10, max_blocks=40, loose=1.0)


def random_scene(
    rng: np.random.Generator, config: WorldConfig = WorldConfig(), recipe: SceneRecipe = SceneRecipe()
) -> tuple[BlockSpec, ...]:
    """One scene: stacks on a few small lattice patches (neighbours hide parts of each other) + loose blocks."""
    e = config.edge
    n = int(rng.integers(recipe.min_blocks, recipe.max_blocks + 1))
    n_loose = int(round(n * recipe.loose))
    specs: list[BlockSpec] = []
    used: list[tuple[float, float, float]] = []  # (x, y, radius) of taken ground

    def kind() -> tuple[str, str]:
        return (
            recipe.colors[int(rng.integers(len(recipe.colors)))],
            recipe.shapes[int(rng.integers(len(recipe.shapes)))],
        )

    def free(x: float, y: float, r: float) -> bool:
        return all(math.hypot(x - a, y - b) >= r + c for a, b, c in used)

    stacked = n - n_loose
    tries = 0
    while stacked > 0 and tries < 200:
        tries += 1
        side = int(rng.integers(1, 4))
        half = side * e / 2.0 * math.sqrt(2.0)
        x0 = float(rng.uniform(-config.table_half_x + 2 * e + half, config.table_half_x - 2 * e - half))
        y0 = float(rng.uniform(-config.table_half_y + 2 * e + half, config.table_half_y - 2 * e - half))
        if not free(x0, y0, half + e):
            continue
        used.append((x0, y0, half))
        cells = [(i, j) for i in range(side) for j in range(side)]
        order = rng.permutation(len(cells))
        for ci in order:
            if stacked <= 0:
                break
            i, j = cells[int(ci)]
            height = min(int(rng.integers(1, recipe.max_height + 1)), stacked)
            same = rng.random() < recipe.one_colour_towers
            base = kind()
            for k in range(height):
                c, s = base if same else kind()
                pos = (x0 + (i - (side - 1) / 2.0) * e, y0 + (j - (side - 1) / 2.0) * e, (k + 0.5) * e)
                specs.append(BlockSpec(len(specs), c, s, pos))
            stacked -= height
    n_loose += max(stacked, 0)
    for _ in range(n_loose):
        for _try in range(500):
            x = float(rng.uniform(-config.table_half_x + 2 * e, config.table_half_x - 2 * e))
            y = float(rng.uniform(-config.table_half_y + 2 * e, config.table_half_y - 2 * e))
            if free(x, y, 0.8 * e):
                used.append((x, y, 0.8 * e))
                c, s = kind()
                yaw = float(rng.uniform(-math.pi / 4, math.pi / 4))
                specs.append(BlockSpec(len(specs), c, s, (x, y, e / 2.0), yaw))
                break
    return tuple(specs)


def visible_pixels(mask: np.ndarray, ids: Sequence[int]) -> dict[int, int]:
    """Pixels of each object id in an instance mask (0 for a block hidden entirely)."""
    counts = np.bincount(mask[mask >= 0].reshape(-1), minlength=max(ids, default=0) + 1)
    return {i: int(counts[i]) if i < len(counts) else 0 for i in ids}

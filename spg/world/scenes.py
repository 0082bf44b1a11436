"""Random tabletop scenes: where the structure will go, and where the loose blocks lie."""

from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np

from spg.core.types import BlockSpec, Vec3
from spg.world.config import COLORS, SHAPES, WorldConfig

Cell = tuple[int, int, int]


class SceneError(ValueError):
    """A scene cannot be laid out (structure too large, too many blocks for the table)."""


def choose_start(rng: np.random.Generator, config: WorldConfig, footprint: Sequence[Cell]) -> Vec3:
    """A random head start (on the table, on the lattice) keeping the whole footprint on the table."""
    e = config.edge
    cells = list(footprint) or [(0, 0, 0)]
    xs, ys = [c[0] for c in cells], [c[1] for c in cells]
    margin = 1.0 * e
    lo_x = -config.table_half_x + margin + e / 2 - min(xs) * e
    hi_x = config.table_half_x - margin - e / 2 - max(xs) * e
    lo_y = -config.table_half_y + margin + e / 2 - min(ys) * e
    hi_y = config.table_half_y - margin - e / 2 - max(ys) * e
    if lo_x > hi_x or lo_y > hi_y:
        span = (max(xs) - min(xs) + 1, max(ys) - min(ys) + 1)
        raise SceneError(f"a structure {span[0]}x{span[1]} blocks wide does not fit on the table")
    # Snap to a half-edge grid so renders stay crisp; any position would do.
    x = round(rng.uniform(lo_x, hi_x) / (e / 2)) * (e / 2)
    y = round(rng.uniform(lo_y, hi_y) / (e / 2)) * (e / 2)
    return (float(np.clip(x, lo_x, hi_x)), float(np.clip(y, lo_y, hi_y)), config.block_z)


def choose_start_within(
    rng: np.random.Generator,
    config: WorldConfig,
    footprint: Sequence[Cell],
    region: Callable[[float, float], bool] | None,
    tries: int = 2000,
) -> Vec3:
    """choose_start, redrawn until every cell of the footprint lies where `region(x, y)` holds (m)."""
    e = config.edge
    for _ in range(tries):
        start = choose_start(rng, config, footprint)
        if region is None or all(region(start[0] + c[0] * e, start[1] + c[1] * e) for c in footprint):
            return start
    raise SceneError("the structure does not fit in the region the robot reaches")


def scatter_blocks(
    rng: np.random.Generator,
    config: WorldConfig,
    kinds: Sequence[tuple[str, str]],
    keep_out: Sequence[Vec3],
    first_id: int = 0,
    where: Callable[[float, float], bool] | None = None,
) -> tuple[BlockSpec, ...]:
    """Lay blocks of the given (color, shape) kinds at random free table positions.

    `where(x, y)`, if given, says which positions (m) are allowed (e.g. those a robot arm reaches).
    """
    e = config.edge
    min_gap = 1.6 * e
    taken: list[tuple[float, float]] = [(p[0], p[1]) for p in keep_out]
    keep_gap = 1.8 * e
    out: list[BlockSpec] = []
    hx, hy = config.table_half_x - e, config.table_half_y - e
    for i, (color, shape) in enumerate(kinds):
        for _ in range(4000):
            x, y = float(rng.uniform(-hx, hx)), float(rng.uniform(-hy, hy))
            ok = all((x - a) ** 2 + (y - b) ** 2 >= keep_gap**2 for a, b in taken[: len(keep_out)])
            ok = ok and all((x - a) ** 2 + (y - b) ** 2 >= min_gap**2 for a, b in taken[len(keep_out) :])
            ok = ok and (where is None or where(x, y))
            if ok:
                break
        else:
            raise SceneError(f"no free table position left for block {i + 1} of {len(kinds)}")
        taken.append((x, y))
        yaw = float(rng.uniform(-math.pi / 4, math.pi / 4))
        out.append(BlockSpec(first_id + i, color, shape, (x, y, config.block_z), yaw))
    return tuple(out)


def distractor_kinds(
    rng: np.random.Generator, count: int, avoid: tuple[str, str], colors: Sequence[str] = COLORS
) -> list[tuple[str, str]]:
    """Random (color, shape) pairs that differ from the structure's in colour."""
    pool = [(c, s) for c in colors for s in SHAPES if c != avoid[0]]
    idx = rng.integers(0, len(pool), size=count)
    return [pool[i] for i in idx]

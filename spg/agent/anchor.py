"""Where the structure goes: the head start given by --at, or a free anchor on the table."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from spg.agent.find_size import SceneBlock
from spg.agent.slots import Slot
from spg.core.errors import CannotBeDoneError
from spg.core.types import Vec3
from spg.world.config import WorldConfig

CLEARANCE = 1.3  # edges: a block closer than this (x and y) to a target column blocks it


def _blocked(
    cells_xy: np.ndarray, start: tuple[float, float], blocks_xy: np.ndarray, edge: float
) -> np.ndarray:
    """Per block, whether it stands in (or too close to) a target column."""
    if not len(blocks_xy):
        return np.zeros(0, dtype=bool)
    want = cells_xy * edge + np.array(start)
    gap = np.abs(want[:, None, :] - blocks_xy[None, :, :]).max(axis=2)
    hit: np.ndarray = (gap < CLEARANCE * edge).any(axis=0)
    return hit


def _on_table(cells_xy: np.ndarray, start: tuple[float, float], world: WorldConfig) -> bool:
    """Every target inside the table, one edge from its border."""
    e = world.edge
    want = cells_xy * e + np.array(start)
    return bool(
        np.all(np.abs(want[:, 0]) <= world.table_half_x - 1.5 * e)
        and np.all(np.abs(want[:, 1]) <= world.table_half_y - 1.5 * e)
    )


def _cells_xy(slots: Sequence[Slot]) -> np.ndarray:
    return np.array([(s.cell[0], s.cell[1]) for s in slots], dtype=float).reshape(-1, 2)


def check_anchor(
    at: tuple[float, float], slots: Sequence[Slot], blocks: Sequence[SceneBlock], world: WorldConfig
) -> Vec3:
    """The head start at the table cell centred at (x, y) (m); CannotBeDoneError if it is not free."""
    cells = _cells_xy(slots)
    if not _on_table(cells, at, world):
        raise CannotBeDoneError(
            f"--at {at[0]:g},{at[1]:g}: the structure would reach over the edge of the table "
            f"(|x| <= {world.table_half_x:.2f}, |y| <= {world.table_half_y:.2f} m)"
        )
    xy = np.array([b.position[:2] for b in blocks]).reshape(-1, 2)
    hit = _blocked(cells, at, xy, world.edge)
    if hit.any():
        ids = ", ".join(str(b.id) for b, h in zip(blocks, hit) if h)
        raise CannotBeDoneError(
            f"--at {at[0]:g},{at[1]:g}: the structure's cells are taken by block(s) {ids} "
            "(clearing them is goal-conditioned planning, not done here)"
        )
    return (float(at[0]), float(at[1]), world.block_z)


def free_anchor(
    slots: Sequence[Slot],
    blocks: Sequence[SceneBlock],
    world: WorldConfig,
    near: tuple[float, float] = (0.0, 0.0),
) -> Vec3:
    """The free head start closest to `near` (m) on a grid of block edges; CannotBeDoneError if none."""
    e = world.edge
    cells = _cells_xy(slots)
    xy = np.array([b.position[:2] for b in blocks]).reshape(-1, 2)
    xs = np.arange(-world.table_half_x, world.table_half_x + 1e-9, e)
    ys = np.arange(-world.table_half_y, world.table_half_y + 1e-9, e)
    grid = sorted(
        ((x, y) for x in xs for y in ys), key=lambda p: (p[0] - near[0]) ** 2 + (p[1] - near[1]) ** 2
    )
    for x, y in grid:
        start = (float(round(x, 6)), float(round(y, 6)))
        if _on_table(cells, start, world) and not _blocked(cells, start, xy, e).any():
            return (start[0], start[1], world.block_z)
    raise CannotBeDoneError("no free place on the table is large enough for the structure")

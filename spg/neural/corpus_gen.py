"""Vectorised twin-tower generation on the block lattice (where the simulator settles blocks)."""

from __future__ import annotations

import numpy as np

from spg.core.types import Direction
from spg.neural.boxes import boxes_of_blocks
from spg.neural.corpus import DIRECTIONS, KEEP_ACTION, SIDES, CorpusConfig, TwinTowerCorpus, assemble
from spg.world.config import COLORS, SHAPES, WorldConfig
from spg.world.geometry import Camera

_UNITS = np.array([d.unit for d in DIRECTIONS], float)
_TOP = DIRECTIONS.index(Direction.TOP)
_CHUNK = 200_000


def _starts(rng: np.random.Generator, world: WorldConfig, side_unit: np.ndarray) -> np.ndarray:
    """Head starts (N, 3) like `choose_start`: both tower bases on the table, half-edge grid."""
    e, margin = world.edge, world.edge
    lo = (
        np.array([-world.table_half_x, -world.table_half_y])
        + margin
        + e / 2
        - np.minimum(side_unit[:, :2], 0) * e
    )
    hi = (
        np.array([world.table_half_x, world.table_half_y])
        - margin
        - e / 2
        - np.maximum(side_unit[:, :2], 0) * e
    )
    xy = np.clip(np.round(rng.uniform(lo, hi) / (e / 2)) * (e / 2), lo, hi)
    return np.c_[xy, np.full(len(xy), world.block_z)]


def _scatter(rng: np.random.Generator, world: WorldConfig, bases: np.ndarray, count: int) -> np.ndarray:
    """Initial table positions (N, count, 3): distinct jittered grid cells clear of the tower bases."""
    e = world.edge
    jitter, keep_gap = 0.2 * e, 1.8 * e + 0.3 * e

    def axis(half: float) -> np.ndarray:
        """Cell centres along one table axis, symmetric about 0."""
        g = np.arange(-(half - 1.2 * e), half - 1.2 * e + 1e-9, 2 * e)
        return g - (g[0] + g[-1]) / 2

    gx, gy = np.meshgrid(axis(world.table_half_x), axis(world.table_half_y), indexing="ij")
    grid = np.c_[gx.ravel(), gy.ravel()]  # (G, 2)
    dist = np.linalg.norm(grid[None, None] - bases[:, :, None, :2], axis=-1).min(axis=1)  # (N, G)
    keys = rng.random(dist.shape)
    keys[dist < keep_gap] = np.inf
    chosen = np.argsort(keys, axis=1)[:, :count]
    if not np.isfinite(np.take_along_axis(keys, chosen, axis=1)).all():
        raise ValueError(f"the table has no room for {count} scattered blocks")
    xy = grid[chosen] + rng.uniform(-jitter, jitter, (len(bases), count, 2))
    return np.concatenate([xy, np.full((len(bases), count, 1), world.block_z)], axis=-1)


def _boxes(camera: Camera, pos: np.ndarray, edge: float, yaw: np.ndarray | None = None) -> np.ndarray:
    """Boxes of positions (..., 3) with NaN rows kept NaN, computed in chunks."""
    flat = pos.reshape(-1, 3)
    out = np.full((len(flat), 5), np.nan)
    ok = np.flatnonzero(np.isfinite(flat[:, 0]))
    yaw_flat = None if yaw is None else yaw.reshape(-1)
    for lo in range(0, len(ok), _CHUNK):
        idx = ok[lo : lo + _CHUNK]
        out[idx] = boxes_of_blocks(camera, flat[idx], edge, None if yaw_flat is None else yaw_flat[idx])
    return out.reshape(*pos.shape[:-1], 5)


def generate_lattice(config: CorpusConfig) -> TwinTowerCorpus:
    """The corpus on the exact lattice: blocks rest at their target cells, boxes by projection."""
    rng = np.random.default_rng(config.seed)
    world, n, e = config.world, config.n_demos, config.world.edge
    camera = Camera(world.camera)
    s_max, n_b = 2 * config.max_height, 2 * config.max_height + config.n_distractors
    heights = rng.integers(config.min_height, config.max_height + 1, (n, 2))
    side = np.array([DIRECTIONS.index(d) for d in SIDES])[rng.integers(0, len(SIDES), n)]
    unit = _UNITS[side]
    start = _starts(rng, world, unit)
    n_steps = heights.sum(axis=1)
    n_blocks = n_steps + config.n_distractors

    k = np.arange(s_max)[None, :]
    h1 = heights[:, :1]
    second = k >= h1
    level = np.where(second, k - h1, k)
    cells = np.where(second[..., None], unit[:, None, :], 0.0) + level[..., None] * _UNITS[_TOP]
    targets = start[:, None, :] + cells * e  # (N, S, 3)
    step_ok = k < n_steps[:, None]

    keys = rng.random((n, n_b))
    keys[np.arange(n_b)[None, :] >= n_blocks[:, None]] = np.inf
    perm = np.argsort(keys, axis=1)  # placement k -> block id
    place_of = np.argsort(perm, axis=1)  # block id -> placement k
    block_ok = np.arange(n_b)[None, :] < n_blocks[:, None]
    placed_k = np.where(block_ok & (place_of < n_steps[:, None]), place_of, np.iinfo(np.int64).max)

    bases = np.stack([start, start + unit * e], axis=1)
    init = _scatter(rng, world, bases, n_b)
    yaw = rng.uniform(-np.pi / 4, np.pi / 4, (n, n_b))
    color = np.where(block_ok, rng.integers(0, len(COLORS), (n, n_b)), -1)
    shape = np.where(block_ok, rng.integers(0, len(SHAPES), (n, n_b)), -1)

    frame_k = np.arange(s_max + 1)[None, :, None]
    placed = placed_k[:, None, :] < frame_k  # (N, S+1, B)
    block_target = np.take_along_axis(targets, np.minimum(place_of, s_max - 1)[..., None], axis=1)
    pos = np.where(placed[..., None], block_target[:, None], init[:, None])
    pos[~np.broadcast_to(block_ok[:, None, :], placed.shape)] = np.nan
    frame_yaw = np.where(placed, 0.0, yaw[:, None, :])
    frame_ok = np.arange(s_max + 1)[None, :] <= n_steps[:, None]
    frame_pos = pos[frame_ok]
    frame_boxes = _boxes(camera, frame_pos, e, frame_yaw[frame_ok])

    sd, sk = np.nonzero(step_ok)
    first = sk == 0
    ref_k = np.where(sk == heights[sd, 0], 0, sk - 1)
    direction = np.where(first, -1, np.where(sk == heights[sd, 0], side[sd], _TOP))
    before_pos = np.where(first[:, None], start[sd], targets[sd, np.maximum(ref_k, 0)])
    after = _boxes(camera, targets[sd, sk], e)
    parts = dict(
        heights=heights.astype(np.int8),
        side=side.astype(np.int8),
        start=start.astype(np.float32),
        n_blocks=n_blocks.astype(np.int16),
        block_color=color.astype(np.int8),
        block_shape=shape.astype(np.int8),
        block_yaw=np.where(block_ok, yaw, 0.0).astype(np.float32),
        step_offsets=np.r_[0, np.cumsum(n_steps)].astype(np.int64),
        frame_offsets=np.r_[0, np.cumsum(n_steps + 1)].astype(np.int64),
        step_demo=sd.astype(np.int32),
        step_index=sk.astype(np.int16),
        step_object=perm[sd, sk].astype(np.int16),
        step_ref=np.where(first, -1, perm[sd, np.maximum(ref_k, 0)]).astype(np.int16),
        step_direction=direction.astype(np.int8),
        step_action=np.where(first, KEEP_ACTION, direction).astype(np.int8),
        head_before=_boxes(camera, before_pos, e).astype(np.float32),
        head_after=after.astype(np.float32),
        placed_box=after.astype(np.float32),
        target=targets[sd, sk].astype(np.float32),
        step_supported=np.ones(len(sd), bool),
        frame_boxes=frame_boxes.astype(np.float32),
        frame_positions=frame_pos.astype(np.float32),
    )
    return assemble(config, parts)

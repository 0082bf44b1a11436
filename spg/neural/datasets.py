"""Training / held-out samples for each neural module, derived from the twin-tower corpus.

Every label is analytic: lattice steps for move_head, the step's primitive for pi_neural,
the block centre's height for the on-table classifier, initial-scene boxes for the VAE.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spg.neural.boxes import analytic_on_table, boxes_of_blocks
from spg.neural.corpus import DIRECTIONS, KEEP_ACTION, TwinTowerCorpus
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

UNITS = np.array([d.unit for d in DIRECTIONS], float)


@dataclass(frozen=True, eq=False)
class Transitions:
    """move_head samples: head boxes (n, 5), direction indices (n,), next boxes (n, 5)."""

    boxes: np.ndarray
    directions: np.ndarray
    next_boxes: np.ndarray


@dataclass(frozen=True, eq=False)
class PolicySamples:
    """pi_neural samples: head boxes (n, 5), next expected boxes (n, 5), POLICY_ACTIONS index (n,)."""

    head: np.ndarray
    next_box: np.ndarray
    action: np.ndarray


@dataclass(frozen=True, eq=False)
class TableSamples:
    """On-table samples: boxes (n, 5), analytic labels (n,), and which came from corpus scenes."""

    boxes: np.ndarray
    labels: np.ndarray
    from_corpus: np.ndarray


def _cell_transitions(camera: Camera, cells: np.ndarray, edge: float) -> Transitions:
    """All five moves from every head position in `cells` (n, 3)."""
    n = len(cells)
    dirs = np.tile(np.arange(len(DIRECTIONS)), n)
    start = np.repeat(cells, len(DIRECTIONS), axis=0)
    return Transitions(
        boxes_of_blocks(camera, start, edge), dirs, boxes_of_blocks(camera, start + UNITS[dirs] * edge, edge)
    )


def transitions(corpus: TwinTowerCorpus, demos: np.ndarray, all_directions: bool) -> Transitions:
    """The demos' own move_head steps; with `all_directions`, every move from every visited cell."""
    m = corpus.step_mask(demos) & (corpus.step_direction >= 0)
    own = Transitions(
        corpus.head_before[m].astype(float),
        corpus.step_direction[m].astype(int),
        corpus.head_after[m].astype(float),
    )
    if not all_directions:
        return own
    world = corpus.config.world
    extra = _cell_transitions(
        Camera(world.camera), corpus.target[corpus.step_mask(demos)].astype(float), world.edge
    )
    return Transitions(
        *(
            np.concatenate([a, b])
            for a, b in (
                (own.boxes, extra.boxes),
                (own.directions, extra.directions),
                (own.next_boxes, extra.next_boxes),
            )
        )
    )


def tall_transitions(
    corpus: TwinTowerCorpus, demos: np.ndarray, levels: range, rng: np.random.Generator
) -> Transitions:
    """Out-of-distribution moves: from cells above the corpus' tallest towers (e.g. levels 5..9)."""
    world = corpus.config.world
    starts = corpus.start[demos].astype(float)
    z = world.block_z + world.edge * rng.choice(np.array(list(levels)), len(starts))
    return _cell_transitions(Camera(world.camera), np.c_[starts[:, :2], z], world.edge)


def _padded_targets(corpus: TwinTowerCorpus, demos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Structure cells (n, S, 3) of the demos, NaN-padded, and the matching placed boxes (n, S, 5)."""
    s_max = 2 * corpus.config.max_height
    where = {d: i for i, d in enumerate(np.asarray(demos).tolist())}
    m = corpus.step_mask(demos)
    rows = np.array([where[d] for d in corpus.step_demo[m].tolist()], int)
    cells = np.full((len(demos), s_max, 3), np.nan)
    boxes = np.full((len(demos), s_max, 5), np.nan)
    cells[rows, corpus.step_index[m]] = corpus.target[m]
    boxes[rows, corpus.step_index[m]] = corpus.placed_box[m]
    return cells, boxes


def lattice_policy_label(offsets: np.ndarray) -> np.ndarray:
    """The analytic primitive for integer cell offsets (..., 3) from the head to the next block.

    keep_at_head at offset 0, else the move leaving the smallest remaining gap (ties go to the
    first direction in `Direction` order): the planner's oracle rule, on exact lattice offsets.
    """
    gaps = ((offsets[..., None, :] - UNITS) ** 2).sum(-1)
    return np.where((offsets == 0).all(-1), KEEP_ACTION, gaps.argmin(-1))


def policy_samples(corpus: TwinTowerCorpus, demos: np.ndarray, pairs: bool) -> PolicySamples:
    """Each step's move (head before -> placed box) and keep (head after -> placed box).

    With `pairs`, also every ordered pair of distinct placed blocks of one demo (head at one,
    next expected the other, e.g. a tower's top and the other tower's base), labelled by
    `lattice_policy_label`: the next expected block may be several moves away.
    """
    m = corpus.step_mask(demos)
    mv = m & (corpus.step_direction >= 0)
    head = [corpus.head_before[mv], corpus.head_after[m]]
    nxt = [corpus.placed_box[mv], corpus.placed_box[m]]
    act = [corpus.step_action[mv].astype(int), np.full(int(m.sum()), KEEP_ACTION)]
    if pairs:
        world = corpus.config.world
        cells, boxes = _padded_targets(corpus, demos)
        off = np.rint((cells[:, None, :, :] - cells[:, :, None, :]) / world.edge)  # (n, i, j, 3): j - i
        s = cells.shape[1]
        ok = np.isfinite(off).all(-1) & ~np.eye(s, dtype=bool)[None]
        n_i, i_i, j_i = np.nonzero(ok)
        head.append(boxes_of_blocks(Camera(world.camera), cells[n_i, i_i], world.edge))
        nxt.append(boxes[n_i, j_i])
        act.append(lattice_policy_label(off[n_i, i_i, j_i]))
    return PolicySamples(
        np.concatenate(head).astype(float), np.concatenate(nxt).astype(float), np.concatenate(act)
    )


def table_samples(
    corpus: TwinTowerCorpus, demos: np.ndarray, rng: np.random.Generator, extra_per_demo: int = 12
) -> TableSamples:
    """Blocks of the demos' first and last scenes, plus floating, off-table and near-table positions."""
    world = corpus.config.world
    e, camera = world.edge, Camera(world.camera)
    frames = np.r_[corpus.frame_offsets[demos], corpus.frame_offsets[np.asarray(demos) + 1] - 1]
    fb = corpus.frame_boxes[frames].reshape(-1, 5)
    fl = corpus.frame_on_table[frames].reshape(-1)
    ok = np.isfinite(fb[:, 0])
    n = len(demos) * extra_per_demo
    xy = np.repeat(corpus.start[demos, :2].astype(float), extra_per_demo, axis=0)
    xy = np.clip(
        xy + rng.normal(0, 0.15, (n, 2)),
        [-world.table_half_x, -world.table_half_y],
        [world.table_half_x, world.table_half_y],
    )
    kind = rng.integers(
        0, 4, n
    )  # 0 lattice level above, 1 continuous float, 2 near the table top, 3 off table
    z = np.where(
        kind == 0, world.block_z + e * rng.integers(1, 7, n), world.block_z + e * rng.uniform(0.5, 6.0, n)
    )
    z = np.where(kind == 2, world.block_z + e * rng.uniform(-0.15, 0.15, n), z)
    edge_xy = np.sign(rng.uniform(-1, 1, (n, 2))) * (
        np.array([world.table_half_x, world.table_half_y]) + e * rng.uniform(0.0, 3.0, (n, 2))
    )
    pick_x = rng.random(n) < 0.5
    off_xy = np.where(pick_x[:, None], np.c_[edge_xy[:, 0], xy[:, 1]], np.c_[xy[:, 0], edge_xy[:, 1]])
    xy = np.where((kind == 3)[:, None], off_xy, xy)
    z = np.where(kind == 3, world.block_z, z)
    pos = np.c_[xy, z]
    yaw = rng.uniform(-np.pi / 4, np.pi / 4, n) * (rng.random(n) < 0.5)
    boxes = np.concatenate([fb[ok], boxes_of_blocks(camera, pos, e, yaw)])
    labels = np.concatenate([fl[ok], analytic_on_table(pos, world)])
    from_corpus = np.r_[np.ones(int(ok.sum()), bool), np.zeros(n, bool)]
    return TableSamples(boxes.astype(float), labels.astype(bool), from_corpus)


def vae_samples(corpus: TwinTowerCorpus, demos: np.ndarray) -> np.ndarray:
    """Boxes (n, 5) of every block in the demos' initial scenes (all resting on the table)."""
    fb = corpus.frame_boxes[corpus.initial_frames(demos)].reshape(-1, 5)
    return fb[np.isfinite(fb[:, 0])].astype(float)


def scene_boxes(corpus: TwinTowerCorpus, frame: int) -> np.ndarray:
    """Boxes (k, 5) of the blocks in one frame."""
    fb = corpus.frame_boxes[frame]
    return fb[np.isfinite(fb[:, 0])].astype(float)


def world_of(corpus: TwinTowerCorpus) -> WorldConfig:
    """The world the corpus was generated in."""
    return corpus.config.world


def random_policy_samples(
    world: WorldConfig, rng: np.random.Generator, n: int, adjacent: bool, reach: int = 3, levels: int = 5
) -> PolicySamples:
    """Head cells anywhere on the table (levels 0..levels-1); next block one move away (`adjacent`)
    or at a random offset up to `reach` cells per axis (never below the table)."""
    e = world.edge
    lim = np.array([world.table_half_x, world.table_half_y]) - e * (reach + 1)
    head = np.c_[rng.uniform(-lim, lim, (n, 2)), world.block_z + e * rng.integers(0, levels, n)]
    if adjacent:
        off = UNITS[rng.integers(0, len(UNITS), n)].astype(int)
    else:
        off = rng.integers(-reach, reach + 1, (n, 3))
        off[:, 2] = np.maximum(off[:, 2], -np.rint((head[:, 2] - world.block_z) / e).astype(int))
    off[rng.random(n) < 0.2] = 0
    camera = Camera(world.camera)
    return PolicySamples(
        boxes_of_blocks(camera, head, e),
        boxes_of_blocks(camera, head + off * e, e),
        lattice_policy_label(off.astype(float)),
    )

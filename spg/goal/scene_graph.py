"""The scene graph (paper App. "Scene-graph Extraction"): relations from camera boxes.

Relation (a, b, dir) holds when the head, put on block b and moved one step in `dir`, has a box
matching block a's box: IoU > 0.75. We use `spg.world.geometry.Camera` boxes of the 3-D blocks
(exact projections, as the learner sees them) and the depth-aware IoU of
`spg.core.types.box_similarity`, because from the fixed camera the cell on top of a block and
the cell behind it project to nearly the same 2-D box (README, "Where we read the paper").
The head is moved by the analytic move_head (one edge, `spg.core.types.step_head`).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from spg.core.types import Direction
from spg.goal.types import Relation
from spg.neural.boxes import boxes_of_blocks
from spg.world.geometry import Camera

CANONICAL: tuple[Direction, ...] = (Direction.RIGHT, Direction.BACK, Direction.TOP)
_STEPS = np.array([d.unit for d in CANONICAL], float)


def block_boxes(camera: Camera, positions: np.ndarray, yaws: np.ndarray, edge: float) -> np.ndarray:
    """Boxes (n, 5) of blocks centred at `positions` (n, 3, m) turned by `yaws` (n,, rad)."""
    return boxes_of_blocks(camera, np.asarray(positions, float).reshape(-1, 3), edge, np.asarray(yaws, float))


def head_boxes(camera: Camera, positions: np.ndarray, edge: float) -> np.ndarray:
    """Boxes (n, 3, 5) of the head moved one edge from each position in each canonical direction."""
    p = np.asarray(positions, float).reshape(-1, 1, 3) + _STEPS[None] * edge
    return boxes_of_blocks(camera, p.reshape(-1, 3), edge).reshape(-1, len(CANONICAL), 5)


def similarity(a: np.ndarray, b: np.ndarray, edge: float) -> np.ndarray:
    """Depth-aware 2-D IoU of broadcastable box arrays (..., 5): IoU scaled by depth agreement."""
    ix = np.clip(np.minimum(a[..., 2], b[..., 2]) - np.maximum(a[..., 0], b[..., 0]), 0.0, None)
    iy = np.clip(np.minimum(a[..., 3], b[..., 3]) - np.maximum(a[..., 1], b[..., 1]), 0.0, None)
    inter = ix * iy
    union = (a[..., 2] - a[..., 0]) * (a[..., 3] - a[..., 1]) + (b[..., 2] - b[..., 0]) * (
        b[..., 3] - b[..., 1]
    )
    iou = np.where(union - inter > 0, inter / np.maximum(union - inter, 1e-12), 0.0)
    return iou * np.clip(1.0 - np.abs(a[..., 4] - b[..., 4]) / edge, 0.0, None)


def relations_from_boxes(
    ids: Sequence[int], boxes: np.ndarray, heads: np.ndarray, edge: float, threshold: float = 0.75
) -> set[Relation]:
    """All relations among blocks with these boxes (n, 5) and head boxes (n, 3, 5)."""
    sim = similarity(heads[:, :, None, :], boxes[None, None, :, :], edge)  # [b, dir, a]
    out: set[Relation] = set()
    for b, k, a in zip(*np.nonzero(sim > threshold)):
        if a != b:
            out.add(Relation(CANONICAL[k], ids[a], ids[b]))
    return out


def scene_graph(
    ids: Sequence[int],
    positions: np.ndarray,
    yaws: np.ndarray,
    camera: Camera,
    edge: float,
    threshold: float = 0.75,
) -> set[Relation]:
    """The scene graph of blocks `ids` at `positions` (n, 3, m) with `yaws` (n,, rad)."""
    if len(ids) == 0:
        return set()
    boxes = block_boxes(camera, positions, yaws, edge)
    return relations_from_boxes(ids, boxes, head_boxes(camera, positions, edge), edge, threshold)


def related_closure(seeds: set[int], relations: set[Relation]) -> set[int]:
    """The transitive closure of `seeds` under Related(a, b) = a relation either way (paper's O')."""
    neighbours: dict[int, set[int]] = {}
    for r in relations:
        neighbours.setdefault(r.a, set()).add(r.b)
        neighbours.setdefault(r.b, set()).add(r.a)
    out, stack = set(seeds), list(seeds)
    while stack:
        for n in neighbours.get(stack.pop(), ()):
            if n not in out:
                out.add(n)
                stack.append(n)
    return out

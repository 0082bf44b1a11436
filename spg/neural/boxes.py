"""Vectorised box geometry: many blocks -> boxes, boxes -> world positions, analytic labels.

The same pinhole maths as `spg.world.geometry.Camera`, batched with numpy so a corpus of
hundreds of thousands of boxes is computed in one pass; used as the ground truth every neural
module is measured against.
"""

from __future__ import annotations

import numpy as np

from spg.world.config import WorldConfig
from spg.world.geometry import Camera

_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float) * 0.5
ON_TABLE_TOLERANCE = 0.25  # |z - edge/2| within this share of an edge counts as resting on the table


def project_points(camera: Camera, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World points (..., 3) -> normalised image coords (..., 2) and depths (...)."""
    flat = np.asarray(points, float).reshape(-1, 3)
    cam = flat @ camera.view_matrix[:3, :3].T + camera.view_matrix[:3, 3]
    depth = -cam[:, 2]
    p = camera.projection_matrix
    ndc_x = p[0, 0] * cam[:, 0] / depth
    ndc_y = p[1, 1] * cam[:, 1] / depth
    uv = np.stack([(ndc_x + 1.0) / 2.0, (1.0 - ndc_y) / 2.0], axis=-1)
    shape = np.shape(points)[:-1]
    return uv.reshape(*shape, 2), depth.reshape(shape)


def boxes_of_blocks(
    camera: Camera, centers: np.ndarray, edge: float, yaws: np.ndarray | None = None
) -> np.ndarray:
    """Boxes (N, 5) of cubes at `centers` (N, 3), optionally rotated by `yaws` (N,) about z."""
    centers = np.asarray(centers, float).reshape(-1, 3)
    corners = np.broadcast_to(_CORNERS * edge, (len(centers), 8, 3))
    if yaws is not None:
        c, s = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
        x, y = corners[..., 0], corners[..., 1]
        corners = np.stack([c * x - s * y, s * x + c * y, corners[..., 2]], axis=-1)
    uv, _ = project_points(camera, corners + centers[:, None, :])
    _, depth = project_points(camera, centers)
    return np.concatenate([uv.min(axis=1), uv.max(axis=1), depth[:, None]], axis=1)


def backproject_boxes(camera: Camera, boxes: np.ndarray) -> np.ndarray:
    """World points (N, 3) at each box centre's pixel and the box's depth."""
    b = np.asarray(boxes, float).reshape(-1, 5)
    u, v, d = (b[:, 0] + b[:, 2]) / 2.0, (b[:, 1] + b[:, 3]) / 2.0, b[:, 4]
    p = camera.projection_matrix
    cam = np.stack([(2.0 * u - 1.0) * d / p[0, 0], (1.0 - 2.0 * v) * d / p[1, 1], -d], axis=1)
    rot, trans = camera.view_matrix[:3, :3], camera.view_matrix[:3, 3]
    return (cam - trans) @ rot


def positions_of_boxes(camera: Camera, boxes: np.ndarray, edge: float, iterations: int = 3) -> np.ndarray:
    """Block centres (N, 3) whose (unrotated) box matches each box: backprojection, refined.

    A projected cube's 2-D box centre is not exactly its centre's pixel (perspective); a few
    fixed-point steps make this the exact inverse of `boxes_of_blocks`.
    """
    target = backproject_boxes(camera, boxes)
    pos = target.copy()
    for _ in range(iterations):
        pos = pos + (target - backproject_boxes(camera, boxes_of_blocks(camera, pos, edge)))
    return pos


def analytic_on_table(positions: np.ndarray, world: WorldConfig) -> np.ndarray:
    """Ground truth (N,) bool: the block centre rests on the table top and within its extent."""
    p = np.asarray(positions, float).reshape(-1, 3)
    e = world.edge
    level = np.abs(p[:, 2] - world.block_z) <= ON_TABLE_TOLERANCE * e
    inside = (np.abs(p[:, 0]) <= world.table_half_x - e / 2) & (np.abs(p[:, 1]) <= world.table_half_y - e / 2)
    return level & inside


def paired_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise 2-D IoU (N,) of two box arrays (N, >=4)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ix = np.clip(np.minimum(a[:, 2], b[:, 2]) - np.maximum(a[:, 0], b[:, 0]), 0.0, None)
    iy = np.clip(np.minimum(a[:, 3], b[:, 3]) - np.maximum(a[:, 1], b[:, 1]), 0.0, None)
    inter = ix * iy
    area_a = np.clip(a[:, 2] - a[:, 0], 0, None) * np.clip(a[:, 3] - a[:, 1], 0, None)
    area_b = np.clip(b[:, 2] - b[:, 0], 0, None) * np.clip(b[:, 3] - b[:, 1], 0, None)
    union = area_a + area_b - inter
    return np.where(union > 0, inter / np.where(union > 0, union, 1.0), 0.0)


def overlaps_any(boxes: np.ndarray, others: np.ndarray) -> np.ndarray:
    """(N,) bool: each 2-D box overlaps (positive intersection) any of `others` (M, >=4)."""
    a, b = np.asarray(boxes, float)[:, None, :], np.asarray(others, float)[None, :, :]
    if b.shape[1] == 0:
        return np.zeros(len(a), bool)
    ix = np.minimum(a[..., 2], b[..., 2]) - np.maximum(a[..., 0], b[..., 0])
    iy = np.minimum(a[..., 3], b[..., 3]) - np.maximum(a[..., 1], b[..., 1])
    valid = np.isfinite(b[..., 0])
    return ((ix > 0) & (iy > 0) & valid).any(axis=1)

"""Blocks that must be there: the support beneath every detected block that stands above the table.

Blocks rest on the lattice (straight stacks), so a block detected at level k stands on a column
of k blocks, however little of them the camera sees (a tower behind a taller one shows only its
top). Each missing block of such a column is added unless the depth image contradicts it:
points spread through the hypothesised block are projected into the image, and where the
camera sees farther than such a point (the table, or a surface behind it), the space is empty
and there is no block (an arch's opening, a bridge's span). Its pixels are the foreground
pixels whose world point lies inside it; often there are none (it is hidden), and then it has
no crop worth grounding.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Sequence

import numpy as np

from spg.core.types import Vec3
from spg.perception.pointcloud import PIXEL_U, PIXEL_V, PointCloud
from spg.world.config import CameraConfig
from spg.world.geometry import Camera


@lru_cache(maxsize=4)
def _probe_offsets(steps: int) -> np.ndarray:
    """(steps**3, 3) points through a unit cube centred at 0, inset from its faces (in edges)."""
    g = (np.arange(steps) + 0.5) / steps - 0.5
    g = g * 0.8
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)


@lru_cache(maxsize=8)
def _matrices(camera: CameraConfig) -> tuple[np.ndarray, np.ndarray]:
    """The camera's world->camera and projection matrices (4x4), computed once per camera."""
    cam = Camera(camera)
    return cam.view_matrix, cam.projection_matrix


def is_covered(centre: Vec3, others: Sequence[Vec3], edge: float) -> bool:
    """Whether a block centred at `centre` has one of `others` (centres, m) resting on it: one
    level up (within a third of an edge) and within half an edge sideways."""
    return any(
        abs(o[2] - centre[2] - edge) < edge / 3.0
        and math.hypot(o[0] - centre[0], o[1] - centre[1]) < edge / 2.0
        for o in others
    )


def seen_through_many(
    centers: np.ndarray,
    yaws: np.ndarray,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    tolerance: float,
    steps: int = 4,
) -> np.ndarray:
    """(K,) how many probe points inside each block (centres (K, 3) m, yaws (K,) rad) the camera sees past.

    A probe is seen past (empty space) where the observed depth exceeds its own depth by more
    than `tolerance` (m); probes outside the image count as not seen.
    """
    k = len(centers)
    if k == 0:
        return np.zeros(0, np.int64)
    c, s = np.cos(yaws), np.sin(yaws)
    rot = np.zeros((k, 3, 3))
    rot[:, 0, 0], rot[:, 0, 1], rot[:, 1, 0], rot[:, 1, 1], rot[:, 2, 2] = c, -s, s, c, 1.0
    probes = _probe_offsets(steps) * edge
    pts = np.einsum("kij,pj->kpi", rot, probes) + np.asarray(centers, float)[:, None, :]
    view, proj = _matrices(camera)
    flat = pts.reshape(-1, 3)
    cam = flat @ view[:3, :3].T + view[:3, 3]
    d = -cam[:, 2]
    clip = cam @ proj[:3, :3].T + proj[:3, 3]
    w_clip = cam @ proj[3, :3] + proj[3, 3]
    u = (clip[:, 0] / w_clip + 1.0) / 2.0
    v = (1.0 - clip[:, 1] / w_clip) / 2.0
    h, w = depth.shape
    col = np.floor(u * w - PIXEL_U + 0.5).astype(np.int64)
    row = np.floor(v * h - PIXEL_V + 0.5).astype(np.int64)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    seen = np.zeros(len(flat), bool)
    seen[inside] = depth[row[inside], col[inside]] > d[inside] + tolerance
    return seen.reshape(k, -1).sum(axis=1)


def seen_through(
    center: Vec3,
    yaw: float,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    tolerance: float,
) -> int:
    """How many probe points inside the block at `center` (m, yaw rad) the camera sees past."""
    return int(
        seen_through_many(np.asarray([center], float), np.asarray([yaw]), depth, camera, edge, tolerance)[0]
    )


def pixels_inside(pc: PointCloud, center: Vec3, yaw: float, edge: float, margin: float) -> np.ndarray:
    """Flat indices of the foreground pixels whose world point lies in the block (grown by `margin` m)."""
    c, s = math.cos(yaw), math.sin(yaw)
    rel = pc.points - np.asarray(center, float)
    lx = rel[:, 0] * c + rel[:, 1] * s
    ly = -rel[:, 0] * s + rel[:, 1] * c
    half = edge / 2.0 + margin
    inside = (np.abs(lx) <= half) & (np.abs(ly) <= half) & (np.abs(rel[:, 2]) <= half)
    return pc.pixels[inside]


def missing_supports(
    blocks: list[tuple[Vec3, float, np.ndarray]],
    pc: PointCloud,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    merge_distance: float,
    tolerance: float,
    max_seen_through: int,
    occupied: Sequence[Vec3] = (),
) -> list[tuple[Vec3, float, np.ndarray]]:
    """The blocks under detected ones that no detection covers and the depth image allows.

    `blocks`: (centre, yaw, pixels) of the detections; `merge_distance` (m): a detection this
    close to a support's centre is that support. `max_seen_through`: probe points the camera may
    see past before the support is refused. `occupied`: centres of other known blocks.
    """
    have = [b[0] for b in blocks] + list(occupied)
    out: list[tuple[Vec3, float, np.ndarray]] = []
    for pos, yaw, _pix in sorted(blocks, key=lambda b: -b[0][2]):
        level = int(round(pos[2] / edge - 0.5))
        for j in range(level - 1, -1, -1):
            cand = (pos[0], pos[1], (j + 0.5) * edge)
            if any(math.dist(cand, p) < merge_distance for p in have):
                continue
            if seen_through(cand, yaw, depth, camera, edge, tolerance) > max_seen_through:
                break  # empty space here: nothing below it can hold the block above either
            have.append(cand)
            out.append((cand, yaw, pixels_inside(pc, cand, yaw, edge, 0.05 * edge)))
    return out

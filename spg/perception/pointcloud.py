"""The depth image as world points with surface normals, computed only where there are blocks.

A pixel's world point is linear in its depth: p = d * ray(pixel) + eye, with `ray` fixed by the
camera's intrinsics and extrinsics (cached per camera). So the foreground (points above the
table top) costs one multiply-add per pixel, and points, normals and depth jumps are computed
for the foreground pixels only.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from spg.world.config import CameraConfig
from spg.world.geometry import Camera

# Pixel (row, col) sits at (col / W, (row + 1) / H) in the normalised image coordinates of
# `Camera.project`: PyBullet's TinyRenderer convention, measured on renders of known blocks
# (the table top backprojects to z = 0.0 mm, a block's sides are symmetric about its centre).
PIXEL_U = 0.0
PIXEL_V = 1.0


@dataclass(frozen=True)
class PointCloud:
    """The foreground of one depth image.

    shape: the image's (H, W). foreground: (H, W) bool, points higher than the table tolerance.
    pixels: flat indices (row * W + col) of the foreground pixels; points (N, 3, metres, world
    frame) and normals (N, 3, unit, facing the camera) of those pixels; valid (N,): a normal
    could be estimated (all four neighbours on the same surface). joined (H, W) bool: foreground
    pixels with no depth jump to any foreground 4-neighbour (interiors of surfaces).
    """

    shape: tuple[int, int]
    foreground: np.ndarray
    pixels: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    valid: np.ndarray
    joined: np.ndarray


@lru_cache(maxsize=8)
def _rays(camera: CameraConfig) -> tuple[np.ndarray, np.ndarray]:
    """Per pixel (H*W, 3) the world displacement per metre of depth, and the origin (3,)."""
    cam = Camera(camera)
    h, w = camera.height, camera.width
    u = (np.arange(w, dtype=np.float64) + PIXEL_U) / w
    v = (np.arange(h, dtype=np.float64) + PIXEL_V) / h
    p = cam.projection_matrix
    x = np.broadcast_to(((2.0 * u - 1.0) / p[0, 0])[None, :], (h, w))
    y = np.broadcast_to(((1.0 - 2.0 * v) / p[1, 1])[:, None], (h, w))
    local = np.stack([x, y, -np.ones((h, w))], axis=-1).reshape(-1, 3)
    inv = np.linalg.inv(cam.view_matrix)
    return np.ascontiguousarray(local @ inv[:3, :3].T), inv[:3, 3].copy()


def backproject(depth: np.ndarray, camera: CameraConfig) -> np.ndarray:
    """World points (H, W, 3) of a depth image (metres along the view axis) seen by `camera`."""
    rays, origin = _rays(camera)
    h, w = depth.shape
    return (depth.reshape(-1, 1).astype(np.float64) * rays + origin).reshape(h, w, 3)


def point_cloud(depth: np.ndarray, camera: CameraConfig, max_jump: float, table_tol: float) -> PointCloud:
    """Foreground points, normals and surface interiors of a depth image.

    `max_jump` (m): neighbouring pixels farther apart than this lie on different surfaces.
    `table_tol` (m): points higher than this above the table top (z = 0) are foreground.
    """
    h, w = depth.shape
    if (w, h) != (camera.width, camera.height):
        raise ValueError(f"depth image is {w}x{h} but the camera is {camera.width}x{camera.height}")
    rays, origin = _rays(camera)
    d = depth.reshape(-1).astype(np.float64)
    fg = d * rays[:, 2] + origin[2] > table_tol
    fg2 = fg.reshape(h, w)
    fg2[0, :] = fg2[-1, :] = False
    fg2[:, 0] = fg2[:, -1] = False
    idx = np.flatnonzero(fg)

    def at(i: np.ndarray) -> np.ndarray:
        return d[i, None] * rays[i] + origin

    p = at(idx)
    right, left, down, up = at(idx + 1), at(idx - 1), at(idx + w), at(idx - w)
    lim2 = max_jump * max_jump

    def near(a: np.ndarray, b: np.ndarray, j: np.ndarray) -> np.ndarray:
        return (((a - b) ** 2).sum(axis=1) < lim2) & fg[j]

    jr, jl, jd, ju = (
        near(right, p, idx + 1),
        near(left, p, idx - 1),
        near(down, p, idx + w),
        near(up, p, idx - w),
    )
    n = np.cross(right - left, down - up)
    norm = np.sqrt((n**2).sum(axis=1))
    valid = jr & jl & jd & ju & (norm > 1e-12)
    n[valid] /= norm[valid][:, None]
    facing = ((np.asarray(camera.eye, float) - p) * n).sum(axis=1)
    n[facing < 0] *= -1.0
    # interior: every foreground neighbour is on the same surface
    inner = (jr | ~fg[idx + 1]) & (jl | ~fg[idx - 1]) & (jd | ~fg[idx + w]) & (ju | ~fg[idx - w])
    joined = np.zeros(h * w, bool)
    joined[idx[inner]] = True
    return PointCloud((h, w), fg2, idx, p, n, valid, joined.reshape(h, w))

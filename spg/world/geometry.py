"""Camera geometry shared by the simulator and the abstract model: projection and boxes."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from spg.core.types import Box, Quat, Vec3
from spg.world.config import CameraConfig

_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float) * 0.5


def _quat_matrix(q: Quat) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True)
class Camera:
    """Pinhole camera matching pybullet.computeViewMatrix / computeProjectionMatrixFOV."""

    config: CameraConfig

    @cached_property
    def view_matrix(self) -> np.ndarray:
        """4x4 world->camera matrix (OpenGL convention, camera looks down -z)."""
        eye = np.array(self.config.eye, float)
        f = np.array(self.config.target, float) - eye
        f /= np.linalg.norm(f)
        s = np.cross(f, np.array(self.config.up, float))
        s /= np.linalg.norm(s)
        u = np.cross(s, f)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = s, u, -f
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    @cached_property
    def projection_matrix(self) -> np.ndarray:
        """4x4 OpenGL projection matrix for the configured vertical field of view."""
        c = self.config
        aspect = c.width / c.height
        t = 1.0 / np.tan(np.radians(c.fov_deg) / 2.0)
        p = np.zeros((4, 4))
        p[0, 0] = t / aspect
        p[1, 1] = t
        p[2, 2] = (c.far + c.near) / (c.near - c.far)
        p[2, 3] = 2 * c.far * c.near / (c.near - c.far)
        p[3, 2] = -1.0
        return p

    def pybullet_matrices(
        self, window: tuple[int, int, int, int] | None = None
    ) -> tuple[list[float], list[float]]:
        """View and projection matrices flattened column-major, as pybullet expects.

        `window` = (column0, row0, column1, row1), pixels of the full image (ends excluded): the
        projection of that window alone (off-axis), so that an image of (column1 - column0) x
        (row1 - row0) pixels holds the full image's pixels there.
        """
        proj = self.projection_matrix
        if window is not None:
            c0, r0, c1, r1 = window
            w, h = self.config.width, self.config.height
            x0, x1 = -1.0 + 2.0 * c0 / w, -1.0 + 2.0 * c1 / w
            y0, y1 = 1.0 - 2.0 * r1 / h, 1.0 - 2.0 * r0 / h
            crop = np.eye(4)
            crop[0, 0], crop[0, 3] = 2.0 / (x1 - x0), -(x1 + x0) / (x1 - x0)
            crop[1, 1], crop[1, 3] = 2.0 / (y1 - y0), -(y1 + y0) / (y1 - y0)
            proj = crop @ proj
        return (list(self.view_matrix.T.reshape(-1)), list(proj.T.reshape(-1)))

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World points (N,3) -> normalised image coords (N,2) with (0,0) top-left, and depths (N,)."""
        homog = np.c_[points, np.ones(len(points))]
        cam = homog @ self.view_matrix.T
        depth = -cam[:, 2]
        clip = cam @ self.projection_matrix.T
        ndc = clip[:, :2] / clip[:, 3:4]
        uv = np.c_[(ndc[:, 0] + 1.0) / 2.0, (1.0 - ndc[:, 1]) / 2.0]
        return uv, depth

    def box_of_block(self, center: Vec3, edge: float, orientation: Quat | None = None) -> Box:
        """The box of a cube: its 8 projected corners' extent and the depth of its centre."""
        corners = _CORNERS * edge
        if orientation is not None:
            corners = corners @ _quat_matrix(orientation).T
        pts = np.vstack([corners + np.asarray(center, float), np.asarray(center, float)])
        uv, depth = self.project(pts)
        lo, hi = uv[:8].min(axis=0), uv[:8].max(axis=0)
        return Box(float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]), float(depth[8]))

    def backproject(self, box: Box) -> Vec3:
        """World point at the box centre's pixel and the box's depth (inverse of the projection)."""
        u, v = (box.x1 + box.x2) / 2.0, (box.y1 + box.y2) / 2.0
        ndc = np.array([2.0 * u - 1.0, 1.0 - 2.0 * v])
        p = self.projection_matrix
        x_cam = ndc[0] * box.d / p[0, 0]
        y_cam = ndc[1] * box.d / p[1, 1]
        cam = np.array([x_cam, y_cam, -box.d, 1.0])
        world = np.linalg.inv(self.view_matrix) @ cam
        return (float(world[0]), float(world[1]), float(world[2]))

"""Analytic block geometry: which cells are occupied (is-clear), with rotated footprints.

Blocks are cubes of one edge; a block the planner moves lands unrotated, a block of the given
scene may be turned about z. Two blocks overlap when their z ranges overlap and their square
footprints intersect (separating-axis test on the four edge normals).
"""

from __future__ import annotations

import numpy as np

MARGIN = 0.002  # m: footprints closer than this still count as free (resting contact, settle drift)


def footprints_overlap(
    center: np.ndarray, yaw: float, others: np.ndarray, other_yaws: np.ndarray, edge: float
) -> np.ndarray:
    """(n,) bool: the cube at `center` (3,) turned by `yaw` overlaps each of `others` (n, 3).

    yaw, other_yaws: rotations about z (rad). edge: block edge (m).
    """
    others = np.asarray(others, float).reshape(-1, 3)
    if len(others) == 0:
        return np.zeros(0, bool)
    d = others - np.asarray(center, float)
    z_ok = np.abs(d[:, 2]) < edge - MARGIN
    near = z_ok & (np.hypot(d[:, 0], d[:, 1]) < edge * np.sqrt(2.0) - MARGIN)
    out = np.zeros(len(others), bool)
    for k in np.flatnonzero(near):
        axes = (yaw, yaw + np.pi / 2, float(other_yaws[k]), float(other_yaws[k]) + np.pi / 2)
        separated = False
        for ang in axes:
            u = np.array([np.cos(ang), np.sin(ang)])
            h1 = edge / 2 * (abs(np.cos(ang - yaw)) + abs(np.sin(ang - yaw)))
            h2 = edge / 2 * (abs(np.cos(ang - other_yaws[k])) + abs(np.sin(ang - other_yaws[k])))
            if abs(float(u @ d[k, :2])) >= h1 + h2 - MARGIN:
                separated = True
                break
        out[k] = not separated
    return out


def cell_is_free(
    target: np.ndarray, positions: np.ndarray, yaws: np.ndarray, edge: float, exclude: int | None = None
) -> bool:
    """is-clear, analytically: an unrotated cube at `target` overlaps no block (row `exclude` ignored)."""
    hits = footprints_overlap(np.asarray(target, float), 0.0, positions, yaws, edge)
    if exclude is not None and 0 <= exclude < len(hits):
        hits[exclude] = False
    return not bool(hits.any())

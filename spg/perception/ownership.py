"""Which detected block each pixel shows: the one on whose surface its 3-D point lies.

The voting detector (spg.perception.detect) gives every detection the pixels that voted for it.
Near a block's edges a pixel's normal can point the wrong way, and its vote lands in the
neighbouring cell: a block hidden under or behind its neighbours then "owns" a few of their
pixels, and the grounding network reads the neighbour's colour for it. A pixel's point lies on
a face of the block it shows that no other block covers (up to a die's pips and a lego brick's
studs), so each pixel goes to the detection whose open faces are nearest its point; a detection left with no pixel
shows nothing (it is known only from geometry, e.g. under a block standing on it).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from spg.core.types import Vec3
from spg.perception.pointcloud import PointCloud

Block = tuple[Vec3, float, np.ndarray]


FACES = ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0), (2, 1.0), (2, -1.0))
"""A block's faces as (local axis, side): +x, -x, +y, -y, +z (top), -z (bottom)."""


def surface_distance(
    points: np.ndarray,
    center: Vec3,
    yaw: float,
    edge: float,
    faces: Sequence[bool] = (True,) * 6,
    normals: np.ndarray | None = None,
    facing: float = 0.7,
) -> np.ndarray:
    """(N,) distance (m) of points (N, 3, world, m) from the open faces of a block (centre m, yaw rad).

    `faces`: which of FACES can be seen (a face another block rests against cannot); inf when none.
    `normals` (N, 3, unit, world; a zero row: unknown): a point counts only for the faces whose
    outward normal is within acos(`facing`) of its own (a top-face point is on no side face).
    """
    c, s = math.cos(yaw), math.sin(yaw)
    rel = points - np.asarray(center, float)
    local = np.stack([rel[:, 0] * c + rel[:, 1] * s, -rel[:, 0] * s + rel[:, 1] * c, rel[:, 2]], axis=1)
    axes = np.array([[c, s, 0.0], [-s, c, 0.0]])  # the block's local x and y in the world
    half = edge / 2.0
    beyond = np.maximum(np.abs(local) - half, 0.0)  # how far outside the block along each axis
    total = (beyond**2).sum(axis=1)
    out = np.full(len(points), np.inf)
    for (axis, side), open_face in zip(FACES, faces):
        if not open_face:
            continue
        # on this face's plane, within its square: distance to the plane and to the square's edges
        sq = total - beyond[:, axis] ** 2 + (local[:, axis] - side * half) ** 2
        d = np.sqrt(np.maximum(sq, 0.0))
        if normals is not None:
            outward = side * (axes[axis] if axis < 2 else np.array([0.0, 0.0, 1.0]))
            dot = normals @ outward
            d[(np.abs(normals).sum(axis=1) > 0) & (dot < facing)] = np.inf
        out = np.minimum(out, d)
    return out


def open_faces(blocks: Sequence[Block], edge: float, tolerance: float = 0.3) -> list[tuple[bool, ...]]:
    """Per block, which of FACES no other block rests against (its neighbour's centre within
    `tolerance` edges of the cell beyond that face)."""
    if not blocks:
        return []
    centres = np.asarray([b[0] for b in blocks], float).reshape(-1, 3)
    yaws = np.asarray([b[1] for b in blocks], float)
    c, s = np.cos(yaws), np.sin(yaws)
    zero, one = np.zeros_like(c), np.ones_like(c)
    # (B, 6, 3): each face's outward unit normal in the world
    normals = np.stack(
        [np.stack([c, s, zero], 1), -np.stack([c, s, zero], 1)]
        + [np.stack([-s, c, zero], 1), -np.stack([-s, c, zero], 1)]
        + [np.stack([zero, zero, one], 1), -np.stack([zero, zero, one], 1)],
        axis=1,
    )
    beyond = centres[:, None, :] + edge * normals  # (B, 6, 3): the cell beyond each face
    gap = np.linalg.norm(beyond[:, :, None, :] - centres[None, None, :, :], axis=3)  # (B, 6, B)
    gap[np.arange(len(blocks)), :, np.arange(len(blocks))] = np.inf  # a block does not cover itself
    covered = (gap < tolerance * edge).any(axis=2)
    return [tuple(bool(v) for v in ~row) for row in covered]


def assign_pixels(
    blocks: Sequence[Block], pc: PointCloud, edge: float, slack: float, reach: float = -1.0
) -> list[np.ndarray]:
    """Each block's pixels: its own ones given to the block whose open face is nearest, plus
    (`reach` >= 0) the foreground pixels no block holds that lie within `reach` (m) of its open faces.

    A face another block rests against is not open (`open_faces`): a block with one on top shows
    no top face, so a top-face pixel at the edge it shares with its neighbour is the neighbour's.
    A pixel with a trustworthy normal counts only for faces facing its way. An owned pixel moves
    only when another block's face is nearer than its owner's by more than `slack` (m), so a
    pixel on the edge two blocks share stays where it voted; one near no open face of any block
    stays with its owner. The voters are only the pixels with a trustworthy normal; a block's
    other pixels (its outline, a die's pips where the normal is mixed) are seen too: `reach`.

    `blocks`: (centre m, yaw rad, flat pixel indices) per detection; `pc`: the keyframe's point
    cloud (a pixel not in it keeps its owner).
    """
    if not blocks:
        return []
    lookup = np.full(pc.shape[0] * pc.shape[1], -1, np.int64)
    lookup[pc.pixels] = np.arange(len(pc.pixels))
    owner = np.full(len(pc.pixels), -1, np.int64)
    stray = []
    for i, b in enumerate(blocks):
        idx = lookup[np.asarray(b[2], np.int64)]
        owner[idx[idx >= 0]] = i
        stray.append(np.asarray(b[2], np.int64)[idx < 0])
    every = np.flatnonzero(owner >= 0) if reach < 0 else np.arange(len(pc.pixels))
    own = owner[every]
    pts = pc.points[every]
    normals = np.where(pc.valid[every, None], pc.normals[every], 0.0)
    faces = open_faces(blocks, edge)
    # only points near a block (or its own) can be nearest its faces: others stay at inf
    dist = np.full((len(every), len(blocks)), np.inf)
    for i, (b, f) in enumerate(zip(blocks, faces)):
        near = np.flatnonzero((np.abs(pts - np.asarray(b[0], float)).max(axis=1) < edge) | (own == i))
        if len(near):
            dist[near, i] = surface_distance(pts[near], b[0], b[1], edge, f, normals[near])
    rows = np.arange(len(every))
    best = dist.argmin(axis=1) if len(blocks) else np.zeros(0, np.int64)
    best_d = dist[rows, best]
    held = own >= 0
    own_d = np.where(held, dist[rows, np.maximum(own, 0)], np.inf)
    final = np.where(held, np.where(best_d < own_d - slack, best, own), np.where(best_d <= reach, best, -1))
    flat = pc.pixels[every]
    return [np.union1d(flat[final == i], stray[i]) for i in range(len(blocks))]


def reassign_pixels(blocks: Sequence[Block], pc: PointCloud, edge: float, slack: float) -> list[np.ndarray]:
    """Each block's own pixels given to the block whose open face is nearest (`assign_pixels`, no claiming)."""
    return assign_pixels(blocks, pc, edge, slack)

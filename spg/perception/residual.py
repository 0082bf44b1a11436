"""Blocks seen only as slivers: foreground left unexplained by the detected blocks becomes a block.

After the voting detector (spg.perception.detect) a block hidden but for a few pixels (the top
of a tower behind a taller one, a strip of side face between two neighbours) may have too few
pixels with a trustworthy normal to win a cell. Every foreground point that lies in no detected
block is unexplained; each connected group of such pixels is a block that holds its points: its
level from the points' heights, its yaw and lattice from the nearest detected block (blocks of
a patch share a lattice), its centre along each axis the lattice position nearest the middle
of the interval where a block still contains every point. The block is kept when it is clear
of the detected ones and the depth image does not see through it. What it leaves over (a
group spanning several blocks: the tops of a row going away from the camera) is explained
again, part by connected part.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from spg.core.types import Vec3
from spg.perception.pointcloud import PointCloud
from spg.perception.support import seen_through_many
from spg.world.config import CameraConfig

Block = tuple[Vec3, float, np.ndarray]


def _inside_any(points: np.ndarray, blocks: list[Block], edge: float, margin: float) -> np.ndarray:
    """(N,) bool: the point lies in some block grown by `margin` (m)."""
    out = np.zeros(len(points), bool)
    half = edge / 2.0 + margin
    for (cx, cy, cz), yaw, _pix in blocks:
        c, s = math.cos(yaw), math.sin(yaw)
        rx, ry, rz = points[:, 0] - cx, points[:, 1] - cy, points[:, 2] - cz
        lx, ly = rx * c + ry * s, -rx * s + ry * c
        out |= (np.abs(lx) <= half) & (np.abs(ly) <= half) & (np.abs(rz) <= half)
    return out


def _axis_centre(values: np.ndarray, edge: float, anchor: float | None, tol: float) -> float | None:
    """Centre (m) along one lattice axis of a block holding every value, on the anchor's lattice if it can be.

    The feasible centres are [max - edge/2, min + edge/2] (grown by `tol`); None when empty.
    """
    lo, hi = float(values.max()) - edge / 2.0 - tol, float(values.min()) + edge / 2.0 + tol
    if lo > hi:
        return None
    mid = (lo + hi) / 2.0
    if anchor is None:
        return mid
    snapped = anchor + round((mid - anchor) / edge) * edge
    return snapped if lo <= snapped <= hi else mid


_YAWS = tuple(np.radians(np.arange(-45.0, 45.0, 3.0)))


def _rotation(yaw: float) -> np.ndarray:
    """World xy -> lattice xy of a block at `yaw` (rad)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s], [-s, c]])


def _span(xy: np.ndarray, yaw: float) -> float:
    """The larger extent (m) of the points along the axes of a block at `yaw`."""
    local = xy @ _rotation(yaw).T
    return float((local.max(axis=0) - local.min(axis=0)).max())


def _place(xy: np.ndarray, yaw: float, anchor: np.ndarray | None, edge: float) -> tuple[float, float] | None:
    """World xy (m) of a block at `yaw` holding every point, on the lattice of `anchor` if it can be."""
    rot = _rotation(yaw)
    local = xy @ rot.T
    a = None if anchor is None else rot @ anchor
    centre = [
        _axis_centre(local[:, i], edge, None if a is None else float(a[i]), 0.05 * edge) for i in range(2)
    ]
    if centre[0] is None or centre[1] is None:
        return None
    wx, wy = rot.T @ np.array([centre[0], centre[1]])
    return float(wx), float(wy)


def _lattice_cells(mean: np.ndarray, anchor: Vec3, yaw: float, edge: float) -> list[tuple[float, float]]:
    """World xy of the cells of the anchor block's lattice within 0.75 edge of `mean`, nearest first."""
    rot = _rotation(yaw)
    a, m = rot @ np.asarray(anchor[:2]), rot @ mean
    base = a + np.round((m - a) / edge) * edge
    cells = [base + edge * np.array([i, j]) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    cells = [c for c in cells if np.abs(c - m).max() <= 0.75 * edge]
    cells.sort(key=lambda c: float(np.abs(c - m).sum()))
    return [(float(w[0]), float(w[1])) for w in (rot.T @ c for c in cells)]


def residual_blocks(
    blocks: list[Block],
    pc: PointCloud,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    min_pixels: int,
    clearance: float,
    tolerance: float,
    max_seen_through: int,
    stud_band: float = 0.2,
) -> list[Block]:
    """New blocks explaining the foreground pixels that no block in `blocks` contains.

    min_pixels: smallest group of unexplained pixels that makes a block; clearance (m): a new
    block's centre keeps at least this far from every other block; tolerance (m) and
    max_seen_through: the free-space test of spg.perception.support.seen_through. stud_band
    (edges): points this little above a layer boundary count for the block below (a lego
    brick's studs stand 0.16 edge above its top; a sliver of a block's top is often all studs).
    """
    h, w = pc.shape
    # only points well clear of the table: a block's lowest rows are hard to tell from the table
    loose = ~_inside_any(pc.points, blocks, edge, 0.1 * edge) & (pc.points[:, 2] > 0.1 * edge)
    if loose.sum() < min_pixels:
        return []
    img = np.zeros(h * w, bool)
    img[pc.pixels[loose]] = True
    labels, n = ndimage.label(img.reshape(h, w), structure=np.ones((3, 3), bool))
    lab = labels.reshape(-1)[pc.pixels]
    out: list[Block] = []
    have = [b[0] for b in blocks]
    for k in range(1, n + 1):
        group = np.flatnonzero(lab == k)
        # a group may span several blocks (a row going away from the camera shows only its tops):
        # explain it block by block; what a block found leaves over splits into its connected
        # parts, each explained again
        made: list[Block] = []
        todo = [group]
        while todo:
            part = todo.pop()
            if len(part) < min_pixels:
                continue
            found = _explain_group(
                pc.points[part],
                blocks,
                have,
                depth,
                camera,
                edge,
                clearance,
                tolerance,
                max_seen_through,
                min_pixels,
                stud_band,
            )
            if found is None:
                continue
            yaw, cand = found
            have.append(cand)
            inside = _inside_any(pc.points[part], [(cand, yaw, part)], edge, 0.1 * edge)
            made.append((cand, yaw, pc.pixels[part[inside]]))
            todo += _connected_parts(part[~inside], pc, h, w)
        if len(made) == 1:  # one block: every pixel of the group is its
            made = [(made[0][0], made[0][1], pc.pixels[group])]
        out += made
    return out


def _connected_parts(idx: np.ndarray, pc: PointCloud, h: int, w: int) -> list[np.ndarray]:
    """The point indices `idx` split into the groups whose pixels touch (8-neighbours)."""
    if len(idx) == 0:
        return []
    img = np.zeros(h * w, np.int64)
    img[pc.pixels[idx]] = 1
    labels, n = ndimage.label(img.reshape(h, w), structure=np.ones((3, 3), bool))
    lab = labels.reshape(-1)[pc.pixels[idx]]
    return [idx[lab == k] for k in range(1, n + 1)]


def _explain_group(
    pts: np.ndarray,
    blocks: list[Block],
    have: list[Vec3],
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    clearance: float,
    tolerance: float,
    max_seen_through: int,
    min_pixels: int,
    stud_band: float,
) -> tuple[float, Vec3] | None:
    """(yaw, centre) of a block holding a group of unexplained points, or None when none fits.

    Its level is the one most points' heights give; its cell one of the nearest block's lattice
    around the points, else a loose block at the yaw the points fit tightest; it keeps
    `clearance` from the centres in `have`, and the depth image must not see through it.
    """
    # a point up to a stud's height above a layer boundary is the top (or a stud) of the block below
    level = int(
        np.bincount(np.maximum(np.floor((pts[:, 2] - stud_band * edge) / edge), 0).astype(int)).argmax()
    )
    pts = pts[np.abs(pts[:, 2] - (level + 0.5) * edge) <= 0.55 * edge]
    if len(pts) < min_pixels:
        return None
    mean = pts[:, :2].mean(axis=0)
    near = min(blocks, key=lambda b: math.hypot(b[0][0] - mean[0], b[0][1] - mean[1]), default=None)
    close = near is not None and math.hypot(near[0][0] - mean[0], near[0][1] - mean[1]) < 2.5 * edge
    tries: list[tuple[float, tuple[float, float] | None]] = []
    if close and near is not None:  # the cells of the neighbour's lattice around the points
        tries += [(near[1], xy) for xy in _lattice_cells(mean, near[0], near[1], edge)]
    # a loose block at its own yaw: the tighter the points fit, the likelier the yaw
    tries += [
        (a, _place(pts[:, :2], a, None, edge)) for a in sorted(_YAWS, key=lambda a: _span(pts[:, :2], a))
    ]
    z = (level + 0.5) * edge
    ok = [
        (yaw, (xy[0], xy[1], z))
        for yaw, xy in tries
        if xy is not None and all(math.dist((xy[0], xy[1], z), p) >= clearance for p in have)
    ]
    if not ok:
        return None
    seen = seen_through_many(
        np.asarray([c for _y, c in ok]), np.asarray([y for y, _c in ok]), depth, camera, edge, tolerance
    )
    good = np.flatnonzero(seen <= max_seen_through)
    if len(good) == 0:
        return None
    return ok[int(good[0])]

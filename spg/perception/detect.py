"""Blocks found in one RGB-D keyframe by geometry on the depth point cloud against the known edge.

Every visible surface pixel with a trustworthy normal votes for the centre of the block it lies
on: half an edge inwards along its normal (a top-face pixel votes straight down, a front-face
pixel straight back). Votes of one connected surface (a tower, a row, a lone block) share one
lattice of block-sized cells: its yaw comes from the side faces' normals, its offset is the one
whose cell walls no vote comes near. Cells with enough votes are blocks, so a tower of identical
red cubes splits into its cubes by height, a row into its blocks, and a partly hidden block is
found from whatever of it is seen. A block's centre along each axis is the median of the votes
of the faces facing that axis (exact for those faces), else its cell's centre; its height
comes from the lower quartile of its top-face votes (a lego brick's stud tops stand higher),
put on the nearest block level. Finally every pixel goes to the block on whose open face it
lies (spg.perception.ownership): a block hidden under its neighbours shows no pixel of theirs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy import ndimage

from spg.core.types import Box, Quat, Vec3
from spg.perception.ownership import assign_pixels
from spg.perception.pointcloud import PointCloud, point_cloud
from spg.perception.residual import residual_blocks
from spg.perception.support import missing_supports, pixels_inside, seen_through_many
from spg.world.config import CameraConfig
from spg.world.geometry import Camera


@dataclass(frozen=True)
class DetectorConfig:
    """Tuning of the detector; lengths are fractions of the block edge.

    top_nz / side_nz: a pixel is on a top face when its normal's z exceeds `top_nz`, on a side
    face when |z| is below `side_nz`. min_votes: pixels a cell needs to be a block. wall_margin:
    how close (in edges) a vote may come to a cell wall before the offset is penalised.
    jump: neighbouring pixels farther apart than this (in edges) belong to different surfaces.
    offset_steps: candidate lattice offsets per axis. stud_band: side pixels this close above a
    layer boundary are ignored (lego studs stand 0.16 edge above a brick's top).
    residual: make blocks of groups of at least `residual_pixels` foreground pixels that no
    detected block holds (spg.perception.residual), centred at least `residual_clearance` edges
    from the others. support: add the blocks a detected block must stand on (spg.perception.support) unless the
    depth image sees through them by more than `support_tolerance` at more than
    `support_seen_through` probe points; the same test drops detections with fewer than
    `weak_votes` votes that lie in empty space (0: keep every detection). own_margin > 0: a
    detection's pixels are its voters and the foreground points inside its block grown by this
    much (edges); 0: its voters only (the grounding network trained on either reads Dataset III
    better with voters only: measured). reown_slack >= 0: every pixel then goes to the detection
    on whose block surface its point lies (spg.perception.ownership), unless its own is within
    this much (edges) as near; a detection left with no pixel shows nothing (votes 0); < 0: off.
    claim_reach >= 0 (with reown on): the foreground pixels no detection owns then go to the one
    whose open face is nearest, within this many edges (its outline, a die's pips); < 0: off.
    level_snap > 0: a centre height within this many edges of a level ((k + 0.5) edges: blocks
    rest on the table or on blocks) is put on it; the top-face estimate of a lego brick whose
    studs fill most of its top is otherwise up to 0.16 edge high (its studs then look too low).
    """

    top_nz: float = 0.9
    side_nz: float = 0.3
    min_votes: int = 4
    wall_margin: float = 0.08
    jump: float = 0.4
    table_tol: float = 0.06
    offset_steps: int = 40
    stud_band: float = 0.2
    merge_distance: float = 0.5
    residual: bool = True
    residual_pixels: int = 2
    residual_clearance: float = 0.75
    support: bool = True
    weak_votes: int = 12
    own_margin: float = 0.0
    support_tolerance: float = 0.15
    support_seen_through: int = 2
    reown_slack: float = 0.0
    claim_reach: float = 0.1
    level_snap: float = 0.2


@dataclass(frozen=True)
class Detection:
    """One detected block: centre (m, world frame), yaw (rad), its projected box, its pixels.

    `pixels` are the flat indices (row * W + col) of its pixels (those that voted for it, or
    for a block found otherwise those that made it: see DetectorConfig); `votes` is their
    number (0: a block inferred under another, not seen).
    """

    position: Vec3
    yaw: float
    box: Box
    votes: int
    pixels: np.ndarray

    @property
    def orientation(self) -> Quat:
        """The yaw as a quaternion (x, y, z, w)."""
        return (0.0, 0.0, math.sin(self.yaw / 2.0), math.cos(self.yaw / 2.0))


def _offset(values: np.ndarray, edge: float, cfg: DetectorConfig, prior: float) -> float:
    """The lattice offset (m) along one axis: walls clear of the votes, nearest to `prior`.

    Dense top-face votes leave many wall positions clear (between pixel columns); among the
    clear ones (cost within 10 % of the votes of the best) the one nearest the offset that the surface's
    extent suggests wins.
    """
    cands = np.arange(cfg.offset_steps) / cfg.offset_steps * edge
    frac = ((values[None, :] - cands[:, None]) / edge) % 1.0
    near = (frac < cfg.wall_margin) | (frac > 1.0 - cfg.wall_margin)
    cost = near.sum(axis=1)
    ok = cost <= cost.min() + max(1, 0.1 * len(values))
    gap = np.abs(((cands - prior) / edge + 0.5) % 1.0 - 0.5) * edge
    gap[~ok] = np.inf
    best = int(np.argmin(gap))
    return float(prior) if gap[best] <= edge / cfg.offset_steps else float(cands[best])


def _extent_offset(values: np.ndarray, edge: float) -> float:
    """The offset (m, in [0, edge)) that makes a surface's extent along one axis whole cells."""
    lo, hi = float(values.min()), float(values.max())
    cells = max(1, round((hi - lo) / edge))
    return ((lo + hi) / 2.0 - cells * edge / 2.0) % edge


def _yaw(normals: np.ndarray) -> float:
    """Yaw (rad, in [-pi/4, pi/4)) of a surface from the horizontal normals of its side faces."""
    if len(normals) < 3:
        return 0.0
    theta = np.arctan2(normals[:, 1], normals[:, 0])
    z = np.exp(4j * theta).mean()
    if abs(z) < 0.5:
        return 0.0
    return float(np.angle(z) / 4.0)


def detect_blocks(
    depth: np.ndarray, camera: CameraConfig, edge: float, config: DetectorConfig = DetectorConfig()
) -> tuple[Detection, ...]:
    """Every block seen in a depth image (metres along the view axis) by `camera`; block edge in m."""
    cfg = config
    pc = point_cloud(depth, camera, cfg.jump * edge, cfg.table_tol * edge)
    labels, _ = ndimage.label(pc.joined)
    n = pc.normals
    top = pc.valid & (n[:, 2] > cfg.top_nz)
    # side pixels just above a layer boundary may be lego studs (0.16 edge tall): not a block's wall
    low = (pc.points[:, 2] / edge) % 1.0 < cfg.stud_band
    side = pc.valid & (np.abs(n[:, 2]) < cfg.side_nz) & ~low
    lab_all = labels.reshape(-1)[pc.pixels]
    use = (top | side) & (lab_all > 0)
    flat = pc.pixels[use]
    pts = pc.points[use]
    nrm = n[use]
    is_top = top[use]
    horiz = nrm.copy()
    horiz[:, 2] = 0.0
    hn = np.linalg.norm(horiz, axis=1)
    horiz[hn > 0] /= hn[hn > 0][:, None]
    inward = np.where(is_top[:, None], np.array([0.0, 0.0, 1.0]), horiz)
    votes = pts - inward * (edge / 2.0)
    lab = lab_all[use]
    found: list[tuple[Vec3, float, np.ndarray]] = []
    order = np.argsort(lab, kind="stable")
    bounds = np.flatnonzero(np.diff(lab[order])) + 1
    joined = pc.joined.reshape(-1)[pc.pixels]
    for group in np.split(order, bounds):
        if len(group) < cfg.min_votes:
            continue
        extent = pc.points[joined & (lab_all == lab[group[0]]), :2]
        found += _blocks_of_surface(votes[group], horiz[group], is_top[group], flat[group], extent, edge, cfg)
    kept = _merge(found, edge, cfg)
    if cfg.weak_votes > 0:
        kept = _drop_empty(kept, depth, camera, edge, cfg)
    kept += _supports(kept, pc, depth, camera, edge, cfg)
    if cfg.residual:
        extra = residual_blocks(
            kept,
            pc,
            depth,
            camera,
            edge,
            cfg.residual_pixels,
            cfg.residual_clearance * edge,
            cfg.support_tolerance * edge,
            cfg.support_seen_through,
            cfg.stud_band,
        )
        kept += extra + _supports(extra, pc, depth, camera, edge, cfg, kept)
    if cfg.level_snap > 0:
        kept = [((p[0], p[1], _snap(p[2], edge, cfg.level_snap)), yaw, pix) for p, yaw, pix in kept]
    if cfg.reown_slack >= 0:
        reach = cfg.claim_reach * edge if cfg.claim_reach >= 0 else -1.0
        owned = assign_pixels(kept, pc, edge, cfg.reown_slack * edge, reach)
        kept = [(pos, yaw, pix) for (pos, yaw, _old), pix in zip(kept, owned)]
    return _finish(kept, pc, camera, edge, cfg.own_margin * edge)


def _snap(z: float, edge: float, within: float) -> float:
    """z (m) put on the nearest block level ((k + 0.5) * edge) when within `within` edges of it."""
    level = (math.floor(z / edge) + 0.5) * edge
    return level if abs(z - level) <= within * edge else z


def _blocks_of_surface(
    votes: np.ndarray,
    horiz: np.ndarray,
    is_top: np.ndarray,
    pixels: np.ndarray,
    extent: np.ndarray,
    edge: float,
    cfg: DetectorConfig,
) -> list[tuple[Vec3, float, np.ndarray]]:
    """Blocks of one connected surface: (centre, yaw, pixels) per occupied cell of its lattice.

    `extent`: xy (m) of all the surface's points, whose span suggests the lattice offset.
    """
    yaw = _yaw(horiz[~is_top])
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, s], [-s, c]])  # world xy -> lattice xy
    local = votes[:, :2] @ rot.T
    nloc = horiz[:, :2] @ rot.T
    span = extent @ rot.T
    ox = _offset(local[:, 0], edge, cfg, _extent_offset(span[:, 0], edge))
    oy = _offset(local[:, 1], edge, cfg, _extent_offset(span[:, 1], edge))
    ix = np.floor((local[:, 0] - ox) / edge).astype(np.int64)
    iy = np.floor((local[:, 1] - oy) / edge).astype(np.int64)
    iz = np.maximum(np.floor(votes[:, 2] / edge).astype(np.int64), 0)
    exact_x = ~is_top & (np.abs(nloc[:, 0]) > 0.8)
    exact_y = ~is_top & (np.abs(nloc[:, 1]) > 0.8)
    ox += _refine(local[:, 0], ix, ox, exact_x, edge)
    oy += _refine(local[:, 1], iy, oy, exact_y, edge)
    keys = np.stack([ix, iy, iz], axis=1)
    cells, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    out = []
    for ci, (cell, count) in enumerate(zip(cells, counts)):
        if count < cfg.min_votes:
            continue
        members = inverse == ci
        cx = _own_centre(local[members, 0], exact_x[members], ox + (cell[0] + 0.5) * edge, edge)
        cy = _own_centre(local[members, 1], exact_y[members], oy + (cell[1] + 0.5) * edge, edge)
        tops = votes[members][is_top[members], 2]
        # a lego brick's studs stand above its top face: its lower top pixels are the face
        cz = float(np.percentile(tops, 25)) if len(tops) else (cell[2] + 0.5) * edge
        wx, wy = rot.T @ np.array([cx, cy])
        out.append(((float(wx), float(wy), cz), yaw, pixels[members]))
    return out


def _own_centre(values: np.ndarray, exact: np.ndarray, lattice: float, edge: float) -> float:
    """A block's centre (m) along one lattice axis: the median of its own votes from faces facing
    that axis (they lie on its centre plane) when it has two or more within a quarter edge of its
    cell's centre, else the cell's centre on the surface's lattice."""
    own = values[exact]
    own = own[np.abs(own - lattice) < 0.25 * edge]
    return float(np.median(own)) if len(own) >= 2 else lattice


def _refine(values: np.ndarray, cells: np.ndarray, offset: float, exact: np.ndarray, edge: float) -> float:
    """Correction (m) of a lattice offset: the median miss of the votes that are exact along this axis.

    Votes of faces facing the axis lie on their block's centre plane, so their distance from
    their cell's centre is the lattice's error; none of them: no correction.
    """
    if exact.sum() < 2:
        return 0.0
    miss = values[exact] - (offset + (cells[exact] + 0.5) * edge)
    return float(np.median(miss))


def _drop_empty(
    blocks: list[tuple[Vec3, float, np.ndarray]],
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    cfg: DetectorConfig,
) -> list[tuple[Vec3, float, np.ndarray]]:
    """The detections, less the weak ones (fewer than `cfg.weak_votes` votes) that the camera sees through.

    A stray cell of a surface's lattice (a few votes near where two blocks touch) lies in empty
    space, and the camera sees the table or a farther surface where its inside would be.
    """
    weak = [i for i, b in enumerate(blocks) if len(b[2]) < cfg.weak_votes]
    if not weak:
        return blocks
    seen = seen_through_many(
        np.asarray([blocks[i][0] for i in weak]),
        np.asarray([blocks[i][1] for i in weak]),
        depth,
        camera,
        edge,
        cfg.support_tolerance * edge,
    )
    empty = {i for i, n in zip(weak, seen) if n > cfg.support_seen_through}
    return [b for i, b in enumerate(blocks) if i not in empty]


def _supports(
    blocks: list[tuple[Vec3, float, np.ndarray]],
    pc: PointCloud,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    cfg: DetectorConfig,
    others: Sequence[tuple[Vec3, float, np.ndarray]] = (),
) -> list[tuple[Vec3, float, np.ndarray]]:
    """The blocks `blocks` stand on that are not detected yet (none when `cfg.support` is off)."""
    if not cfg.support:
        return []
    return missing_supports(
        blocks,
        pc,
        depth,
        camera,
        edge,
        cfg.merge_distance * edge,
        cfg.support_tolerance * edge,
        cfg.support_seen_through,
        [b[0] for b in others],
    )


def _merge(
    found: list[tuple[Vec3, float, np.ndarray]], edge: float, cfg: DetectorConfig
) -> list[tuple[Vec3, float, np.ndarray]]:
    """Merge duplicates (one block seen as two surfaces), strongest first."""
    found.sort(key=lambda f: -len(f[2]))
    kept: list[tuple[Vec3, float, np.ndarray]] = []
    for pos, yaw, pix in found:
        for i, (kp, ky, kpix) in enumerate(kept):
            if math.dist(pos, kp) < cfg.merge_distance * edge:
                kept[i] = (kp, ky, np.concatenate([kpix, pix]))
                break
        else:
            kept.append((pos, yaw, pix))
    return kept


def _finish(
    kept: list[tuple[Vec3, float, np.ndarray]],
    pc: PointCloud,
    camera: CameraConfig,
    edge: float,
    margin: float,
) -> tuple[Detection, ...]:
    """Detections with boxes from the camera, ordered by position.

    A detection's pixels are its voters and, with `margin` (m) > 0, every foreground pixel whose
    point lies inside the block grown by `margin`.
    """
    cam = Camera(camera)
    out = []
    for pos, yaw, pix in kept:
        q = (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))
        own = (
            np.union1d(pix, pixels_inside(pc, pos, yaw, edge, margin))
            if len(pix) and margin > 0
            else np.sort(pix)
        )
        out.append(Detection(pos, yaw, cam.box_of_block(pos, edge, q), len(pix), own))
    out.sort(key=lambda d: (d.position[0], d.position[1], d.position[2]))
    return tuple(out)

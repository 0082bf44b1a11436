"""Lattice snapping of observed boxes: every placed block's box becomes the box of its nearest cell.

Blocks are placed on the lattice of the head's start (one cell = one block edge). A detected
box (jittered by perception noise) is back-projected through the camera to a world point and
replaced by the exact box of a block in the nearest lattice cell. A block stays where it was
placed, so every keyframe from its placement until it is moved again observes the same cell:
the median of those back-projected points is snapped (independent jitter in each keyframe
averages out). Blocks are snapped in the order they were placed, each to the nearest cell it
can physically occupy (free, on the table or on a block already standing), so a depth error
that would put a block behind its column, floating, is read as the cell on top. Jitter below
half an edge (in position and depth) therefore disappears before planning and verification.
A block is snapped only in the keyframes where it has left its initial place (the others are
scattered on the table, off the lattice).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.core.types import Box, Scene, Vec3
from spg.ground.alignment import moved_objects
from spg.ground.demonstration import Demonstration
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

Cell = tuple[int, int, int]


def snap_point(p: Vec3, start: Vec3, edge: float) -> Vec3:
    """The centre of the lattice cell (origin `start`, spacing `edge` metres) nearest the point `p`."""
    return (
        start[0] + round((p[0] - start[0]) / edge) * edge,
        start[1] + round((p[1] - start[1]) / edge) * edge,
        start[2] + round((p[2] - start[2]) / edge) * edge,
    )


def snap_box(box: Box, camera: Camera, start: Vec3, edge: float) -> Box:
    """The exact box of a block in the lattice cell nearest the observed `box` (back-projected)."""
    return camera.box_of_block(snap_point(camera.backproject(box), start, edge), edge)


def _cell(p: Vec3, start: Vec3, edge: float) -> Cell:
    """The index of the lattice cell (origin `start`, spacing `edge` metres) nearest the point `p`."""
    return (
        round((p[0] - start[0]) / edge),
        round((p[1] - start[1]) / edge),
        round((p[2] - start[2]) / edge),
    )


def _choose_cell(p: Vec3, start: Vec3, edge: float, standing: set[Cell], ground: int) -> Cell:
    """The cell nearest `p` that a block can occupy: free, and on the table or on a standing block.

    Falls back to the plain nearest cell when no neighbouring cell qualifies.
    """
    rel = [(p[i] - start[i]) / edge for i in range(3)]
    base = _cell(p, start, edge)
    options = sorted(
        (
            (base[0] + dx, base[1] + dy, base[2] + dz)
            for dx in (-1, 0, 1)
            for dy in (-1, 0, 1)
            for dz in (-1, 0, 1)
        ),
        key=lambda c: sum((c[i] - rel[i]) ** 2 for i in range(3)),
    )
    for c in options:
        if c in standing or c[2] < ground:
            continue
        if c[2] == ground or (c[0], c[1], c[2] - 1) in standing:
            return c
    return base


def _episodes(demo: Demonstration) -> dict[tuple[int, int], int]:
    """(keyframe, object id) -> index of the keyframe where that placement of the object began."""
    out: dict[tuple[int, int], int] = {}
    frames = demo.keyframes
    began: dict[int, int] = {}
    for t in range(1, len(frames)):
        away = set(moved_objects(demo.initial, frames[t], demo.edge))
        for oid in moved_objects(frames[t - 1], frames[t], demo.edge):
            began[oid] = t
        for oid in away:
            out[(t, oid)] = began.setdefault(oid, t)
    return out


def snap_to_lattice(demo: Demonstration, world: WorldConfig = WorldConfig()) -> Demonstration:
    """The demonstration with the boxes of its placed blocks snapped to the head-start lattice.

    `world`: the camera the boxes were observed with. The initial keyframe is unchanged.
    """
    if len(demo.keyframes) < 2:
        return demo
    camera = Camera(world.camera)
    episodes = _episodes(demo)
    points: dict[tuple[int, int], list[Vec3]] = {}
    for t, frame in enumerate(demo.keyframes):
        for o in frame.objects:
            key = (episodes.get((t, o.id), -1), o.id)
            if key[0] >= 0:
                points.setdefault(key, []).append(camera.backproject(o.box))
    start, edge = demo.start_head, demo.edge
    ground = round((edge / 2.0 - start[2]) / edge)
    boxes: dict[tuple[int, int], Box] = {}
    standing: dict[int, Cell] = {}  # object id -> cell, in placement order
    for key in sorted(points, key=lambda k: (k[0], demo.keyframes[k[0]].ids.index(k[1]))):
        med = np.median(np.asarray(points[key], float), axis=0)
        p = (float(med[0]), float(med[1]), float(med[2]))
        standing.pop(key[1], None)  # the block was picked up again: its old cell is free
        cell = _choose_cell(p, start, edge, set(standing.values()), ground)
        standing[key[1]] = cell
        centre = (start[0] + cell[0] * edge, start[1] + cell[1] * edge, start[2] + cell[2] * edge)
        boxes[key] = camera.box_of_block(centre, edge)
    frames = [demo.keyframes[0]]
    for t, frame in enumerate(demo.keyframes[1:], start=1):
        objs = tuple(
            dataclasses.replace(o, box=boxes[(episodes[(t, o.id)], o.id)]) if (t, o.id) in episodes else o
            for o in frame.objects
        )
        frames.append(Scene(objs))
    return dataclasses.replace(demo, keyframes=tuple(frames))

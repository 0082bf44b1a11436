"""Lattice snapping of observed boxes: every placed block's box becomes the box of its nearest cell.

Blocks are placed on the lattice of the head's start (one cell = one block edge). A detected
box (jittered by perception noise) is back-projected through the camera to a world point and
replaced by the exact box of a block in the nearest lattice cell. A block stays where it was
placed, so every keyframe from its placement until it is moved again observes the same cell:
the median of those back-projected points is snapped (independent jitter in each keyframe
averages out). Jitter below half an edge (in position and depth) therefore disappears before
planning and verification. A block is snapped only in the keyframes where it has left its
initial place (the others are scattered on the table, off the lattice).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.core.types import Box, Scene, Vec3
from spg.demos.alignment import moved_objects
from spg.demos.types import Demonstration
from spg.world.config import WorldConfig
from spg.world.geometry import Camera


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
    boxes: dict[tuple[int, int], Box] = {}
    for key, pts in points.items():
        med = np.median(np.asarray(pts, float), axis=0)
        centre = snap_point((float(med[0]), float(med[1]), float(med[2])), demo.start_head, demo.edge)
        boxes[key] = camera.box_of_block(centre, demo.edge)
    frames = [demo.keyframes[0]]
    for t, frame in enumerate(demo.keyframes[1:], start=1):
        objs = tuple(
            dataclasses.replace(o, box=boxes[(episodes[(t, o.id)], o.id)]) if (t, o.id) in episodes else o
            for o in frame.objects
        )
        frames.append(Scene(objs))
    return dataclasses.replace(demo, keyframes=tuple(frames))

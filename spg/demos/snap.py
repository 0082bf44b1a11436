"""Lattice snapping of observed boxes: every placed block's box becomes the box of its nearest cell.

Blocks are placed on the lattice of the head's start (one cell = one block edge). A detected
box (jittered by perception noise) is back-projected through the camera to a world point,
rounded to the nearest lattice cell, and replaced by the exact box of a block in that cell.
Jitter below half an edge (in position and depth) therefore disappears before planning and
verification; a block is snapped in the keyframes where it has left its initial place (the
others are scattered on the table, off the lattice).
"""

from __future__ import annotations

import dataclasses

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


def snap_to_lattice(demo: Demonstration, world: WorldConfig = WorldConfig()) -> Demonstration:
    """The demonstration with the boxes of its placed blocks snapped to the head-start lattice.

    `world`: the camera the boxes were observed with. The initial keyframe is unchanged.
    """
    if len(demo.keyframes) < 2:
        return demo
    camera = Camera(world.camera)
    cache: dict[Box, Box] = {}

    def snap(box: Box) -> Box:
        """Snap one box (cached: a block's box repeats across keyframes)."""
        out = cache.get(box)
        if out is None:
            out = cache[box] = snap_box(box, camera, demo.start_head, demo.edge)
        return out

    frames = [demo.keyframes[0]]
    for frame in demo.keyframes[1:]:
        moved = set(moved_objects(demo.initial, frame, demo.edge))  # placed by this keyframe
        objs = tuple(dataclasses.replace(o, box=snap(o.box)) if o.id in moved else o for o in frame.objects)
        frames.append(Scene(objs))
    return dataclasses.replace(demo, keyframes=tuple(frames))

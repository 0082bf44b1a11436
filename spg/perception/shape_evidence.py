"""Whether a block's shape shows in an image at all: render the scene with the block's shape swapped.

A block's shape *shows* against another shape when the scene rendered with the block drawn as
that other shape (same colour, same pose; `TabletopEnv.shape_swapped`) differs from the real
render in at least one pixel, RGB or depth. Its *evidence* is the fewest such pixels over the
other shapes: 0 means some other shape renders the same image pixel for pixel (a lego brick
under a block hides its studs inside that block and looks like a cube; a die whose only
visible sliver carries no pip looks like a cube), so no reader of that one image can tell;
a few pixels mean the shape shows, but barely. The benchmark scores shape over the blocks with
evidence >= 1 and by evidence (spg.perception.grounding_train.accuracy_table).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from spg.world.assets import stud_height
from spg.world.config import SHAPES
from spg.world.tabletop import LIGHT_DIRECTION, TabletopEnv

DEPTH_TOLERANCE = 1e-4
"""Depth differences (m) below this are rounding, not geometry: a stud is 1.7 mm high at least."""


def differing_pixels(
    rgb: np.ndarray, depth: np.ndarray, other_rgb: np.ndarray, other_depth: np.ndarray
) -> int:
    """Pixels where two renders differ: any RGB channel, or depth by more than DEPTH_TOLERANCE."""
    rgb_diff = (rgb != other_rgb).any(axis=-1)
    depth_diff = np.abs(depth.astype(np.float64) - other_depth) > DEPTH_TOLERANCE
    return int((rgb_diff | depth_diff).sum())


def block_window(env: TabletopEnv, obj_id: int, margin: int = 1) -> tuple[int, int, int, int] | None:
    """The pixel window (column0, row0, column1, row1) in which block `obj_id` drawn as any shape
    can appear: its pose's cube grown by a stud's height on every side, projected, plus `margin`
    pixels; None when it lies outside the image."""
    cam = env.config.camera
    pose = env.pose(obj_id)
    grown = env.config.edge + 2.0 * stud_height(env.config.edge)
    box = env.camera.box_of_block(pose.position, grown, pose.orientation)
    c0 = max(int(np.floor(box.x1 * cam.width)) - margin, 0)
    r0 = max(int(np.floor(box.y1 * cam.height)) - margin, 0)
    c1 = min(int(np.ceil(box.x2 * cam.width)) + margin, cam.width)
    r1 = min(int(np.ceil(box.y2 * cam.height)) + margin, cam.height)
    return (c0, r0, c1, r1) if c1 > c0 and r1 > r0 else None


def shape_evidence(
    env: TabletopEnv,
    ids: Sequence[int],
    shapes: Sequence[str] = SHAPES,
    light_direction: tuple[float, float, float] = LIGHT_DIRECTION,
) -> dict[int, dict[str, int]]:
    """For each block id: the pixels that change when it is drawn as each other shape of `shapes`.

    Only the window where the block can appear is rendered (`block_window`; about 1 ms per
    render), once as it is and once per other shape; the scene is left exactly as it was.
    """
    shape_of = {s.id: s.shape for s in env.specs}
    out: dict[int, dict[str, int]] = {}
    for obj_id in ids:
        window = block_window(env, obj_id)
        others = [s for s in shapes if s != shape_of[obj_id]]
        if window is None:
            out[obj_id] = {s: 0 for s in others}
            continue
        rgb, depth, _mask = env.render(light_direction=light_direction, window=window)
        changed: dict[str, int] = {}
        for other in others:
            with env.shape_swapped(obj_id, other):
                rgb2, depth2, _ = env.render(light_direction=light_direction, window=window)
            changed[other] = differing_pixels(rgb, depth, rgb2, depth2)
        out[obj_id] = changed
    return out

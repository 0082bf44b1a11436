"""What each demonstration step placed, read off consecutive keyframes (no generator peeking)."""

from __future__ import annotations

import math

from spg.core.types import Box, Scene
from spg.demos.types import Demonstration


def moved_objects(before: Scene, after: Scene, edge: float) -> list[int]:
    """Ids of objects whose position changed by more than a quarter edge."""
    prev = {o.id: o.pose.position for o in before.objects}
    out = []
    for o in after.objects:
        p = prev.get(o.id)
        if p is None or math.dist(p, o.pose.position) > edge / 4:
            out.append(o.id)
    return out


def placement_steps(demo: Demonstration) -> list[list[Box]]:
    """Per keyframe transition, the boxes (in the later frame) of the blocks that moved.

    A step normally holds one box; a dropped keyframe makes one step hold two.
    """
    steps: list[list[Box]] = []
    for before, after in zip(demo.keyframes, demo.keyframes[1:]):
        ids = moved_objects(before, after, demo.edge)
        steps.append([after.by_id(i).box for i in ids])
    return steps


def placed_boxes(demo: Demonstration) -> list[Box]:
    """All placed boxes in demonstration order (flattened steps)."""
    return [b for step in placement_steps(demo) for b in step]

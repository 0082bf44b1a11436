"""What each demonstration step placed, read off consecutive keyframes (no generator peeking)."""

from __future__ import annotations

import math

from spg.core.types import Box, Scene
from spg.ground.demonstration import Demonstration


def moved_objects(before: Scene, after: Scene, edge: float) -> list[int]:
    """Ids of objects whose position changed by more than a quarter edge."""
    prev = {o.id: o.pose.position for o in before.objects}
    out = []
    for o in after.objects:
        p = prev.get(o.id)
        if p is None or math.dist(p, o.pose.position) > edge / 4:
            out.append(o.id)
    return out


def filled_keyframes(demo: Demonstration) -> tuple[Scene, ...]:
    """The keyframes with occluded blocks filled in: a block missing from a keyframe takes its
    state from the next keyframe that shows it (blocks stay where they were placed), else from
    the previous one."""
    frames = list(demo.keyframes)
    ids = {o.id for f in frames for o in f.objects}
    if all(len(f.objects) == len(ids) for f in frames):
        return demo.keyframes
    out = []
    for t, frame in enumerate(frames):
        have = {o.id for o in frame.objects}
        extra = []
        for oid in sorted(ids - have):
            later = [f for f in frames[t + 1 :] if oid in f.ids] or [
                f for f in frames[:t][::-1] if oid in f.ids
            ]
            extra.append(later[0].by_id(oid))
        out.append(Scene(frame.objects + tuple(extra)))
    return tuple(out)


def placement_steps(demo: Demonstration) -> list[list[Box]]:
    """Per keyframe transition, the boxes (in the later frame) of the blocks that moved.

    A step normally holds one box; a dropped keyframe makes one step hold two. A block missing
    from one keyframe (occluded) is filled in from the keyframes around it (`filled_keyframes`).
    """
    steps: list[list[Box]] = []
    frames = filled_keyframes(demo)
    for before, after in zip(frames, frames[1:]):
        ids = moved_objects(before, after, demo.edge)
        steps.append([after.by_id(i).box for i in ids])
    return steps


def placed_boxes(demo: Demonstration) -> list[Box]:
    """All placed boxes in demonstration order (flattened steps)."""
    return [b for step in placement_steps(demo) for b in step]

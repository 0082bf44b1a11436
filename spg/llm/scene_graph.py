"""Symbolic spatial relations of a demonstration's keyframes, for the LLM scene-graph baseline.

Only the blocks the demonstration moves take part (the paper's baseline assumes no distractors),
numbered 0, 1, ... in the order they were placed. ``top_right(1, 0)``: block 1 sits one edge
above and one edge to the right of block 0 (world directions: right +x, back +y, top +z).
"""

from __future__ import annotations

import numpy as np

from spg.ground.demonstration import Demonstration

_AXES = ((("right", "left"), 0), (("back", "front"), 1), (("top", "bottom"), 2))


def relation_name(offset: tuple[int, int, int]) -> str:
    """top_right for (1, 0, 1): the z word first, then y, then x."""
    words = [names[0] if offset[axis] > 0 else names[1] for names, axis in reversed(_AXES) if offset[axis]]
    return "_".join(words)


def demo_relations(demo: Demonstration, tolerance: float = 0.3) -> list[list[str]]:
    """Per keyframe, the relations between the blocks placed so far (one-edge neighbours only)."""
    e = demo.edge
    first = {o.id: np.array(o.pose.position) for o in demo.keyframes[0].objects}
    order: list[int] = []
    out: list[list[str]] = []
    for frame in demo.keyframes:
        pos = {o.id: np.array(o.pose.position) for o in frame.objects}
        for i in sorted(pos):
            if i not in order and np.linalg.norm(pos[i] - first[i]) > e / 4:
                order.append(i)
        rel = []
        for a in range(len(order)):
            for b in range(a):
                d = (pos[order[a]] - pos[order[b]]) / e
                r = np.round(d)
                if np.all(np.abs(d - r) < tolerance) and np.all(np.abs(r) <= 1) and np.any(r != 0):
                    rel.append(f"{relation_name((int(r[0]), int(r[1]), int(r[2])))}({a}, {b})")
        out.append(rel)
    return out

"""The plan in words: "take the red cube 2 off the tower, put the red cube 4 on top of the red cube 0"."""

from __future__ import annotations

from typing import Mapping

from spg.core.types import Direction, Vec3
from spg.goal.search import Step

_WHERE = {
    Direction.TOP: "on top of",
    Direction.RIGHT: "to the right of",
    Direction.LEFT: "to the left of",
    Direction.BACK: "behind",
    Direction.FRONT: "in front of",
}


def block_name(oid: int, attributes: Mapping[int, tuple[str, str]]) -> str:
    """'the red cube 3' (colour, shape, id)."""
    color, shape = attributes[oid]
    return f"the {color} {shape} {oid}"


def step_words(step: Step, attributes: Mapping[int, tuple[str, str]], edge: float) -> str:
    """One step in words. attributes: id -> (color, shape). edge: block edge (m)."""
    name = block_name(step.object_id, attributes)
    stacked = step.source[2] > edge  # it stood on another block
    if step.kind == "place-random":
        return f"take {name} off the tower" if stacked else f"move {name} out of the way"
    if step.kind == "place-at":
        where = f"at ({step.target[0]:.3f}, {step.target[1]:.3f})"
    else:
        assert step.direction is not None and step.reference is not None
        where = f"{_WHERE[step.direction]} {block_name(step.reference, attributes)}"
    return f"take {name} off the tower and put it {where}" if stacked else f"put {name} {where}"


def point(p: Vec3) -> str:
    """A position for messages, in metres."""
    return f"({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f})"

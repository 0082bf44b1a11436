"""The interface the interpreter builds through: a simulator, or the abstract model of the planner."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, Sequence

from spg.core.types import Direction, Vec3


@dataclass(frozen=True)
class ObjectInfo:
    """What `filter` sees of an object: its id and attributes."""

    id: int
    color: str
    shape: str


@dataclass(frozen=True)
class PlaceOutcome:
    """Result of placing one block: where it came to rest and whether it stands as asked."""

    final: Vec3
    supported: bool
    reason: str = ""


class Builder(Protocol):
    """Everything the interpreter needs from a world."""

    @property
    def edge(self) -> float:
        """The block edge length (m); one move_head step."""
        ...

    def start_head(self) -> Vec3:
        """The head's initial position (centre of a block-sized cell)."""
        ...

    def objects(self) -> Sequence[ObjectInfo]:
        """Objects `filter` may select, in scene order (placed ones excluded)."""
        ...

    def move_head(self, head: Vec3, direction: Direction) -> Vec3:
        """Where one move_head(direction) takes the head."""
        ...

    def object_position(self, obj_id: int) -> Vec3:
        """Current centre of an object (for assign_head)."""
        ...

    def place(self, obj_id: int, at: Vec3) -> PlaceOutcome:
        """Move the object so its centre is at `at` and let it come to rest."""
        ...

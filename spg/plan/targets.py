"""What a demonstration asks the planner to explain: per placement index the expected box(es),
the head's start, and the blocks that stay on the table throughout (obstacles)."""

from __future__ import annotations

from dataclasses import dataclass

from spg.core.types import Box, Vec3
from spg.ground.alignment import moved_objects, placement_steps
from spg.ground.demonstration import Demonstration


@dataclass(frozen=True)
class DemoTargets:
    """Expected boxes per placement index (a step of several boxes repeats them), start, obstacles."""

    start: Vec3
    edge: float
    groups: tuple[tuple[Box, ...], ...]
    obstacles: tuple[Vec3, ...]

    @property
    def n_expected(self) -> int:
        """How many blocks the demonstration placed."""
        return len(self.groups)

    @classmethod
    def from_demo(cls, demo: Demonstration) -> DemoTargets:
        """Read the targets off the keyframes (never off the generator's diagnostics)."""
        groups: list[tuple[Box, ...]] = []
        for step in placement_steps(demo):
            if step:
                groups.extend([tuple(step)] * len(step))
        moved: set[int] = set()
        for frame in demo.keyframes[1:]:
            moved.update(moved_objects(demo.initial, frame, demo.edge))
        obstacles = tuple(o.pose.position for o in demo.initial.objects if o.id not in moved)
        return cls(demo.start_head, demo.edge, tuple(groups), obstacles)

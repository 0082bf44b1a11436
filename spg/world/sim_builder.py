"""The Builder protocol over the PyBullet tabletop: what the interpreter builds through."""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable, Sequence

from spg.core.types import Direction, Vec3, step_head
from spg.lang.builder import ObjectInfo, PlaceOutcome
from spg.world.tabletop import TabletopEnv

if TYPE_CHECKING:
    from spg.core.movers import HeadMover

PlaceCallback = Callable[[int, PlaceOutcome], None]


class SimBuilder:
    """Executes placements physically in a TabletopEnv; move_head is one world-aligned edge step by default."""

    def __init__(
        self,
        env: TabletopEnv,
        start: Vec3,
        on_place: PlaceCallback | None = None,
        mover: HeadMover | None = None,
    ) -> None:
        self.env = env
        self._start = start
        self._on_place = on_place
        self._mover = mover

    @property
    def edge(self) -> float:
        """Block edge length (m)."""
        return self.env.config.edge

    def start_head(self) -> Vec3:
        """The head's initial position."""
        return self._start

    def objects(self) -> Sequence[ObjectInfo]:
        """Blocks not yet placed, in scene order."""
        placed = set(self.env.placed)
        return [ObjectInfo(s.id, s.color, s.shape) for s in self.env.specs if s.id not in placed]

    def move_head(self, head: Vec3, direction: Direction) -> Vec3:
        """One block edge in the given world direction (or what a plugged-in mover, e.g. the neural one, says)."""
        if self._mover is not None:
            return self._mover.move(head, direction)
        return step_head(head, direction, self.edge)

    def object_position(self, obj_id: int) -> Vec3:
        """Where the block is now."""
        return self.env.position(obj_id)

    def place(self, obj_id: int, at: Vec3) -> PlaceOutcome:
        """Place the block physically, then tell the callback (e.g. to record a keyframe)."""
        outcome = self.env.place(obj_id, at)
        if self._on_place is not None:
            self._on_place(obj_id, outcome)
        return outcome

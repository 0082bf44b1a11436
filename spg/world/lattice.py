"""The analytic world: blocks on an integer lattice of block-sized cells, no physics engine.

Used to execute programs fast (footprints, plan macros, verification); support and overlap are
checked geometrically, so an impossible placement is reported, never silently accepted.
"""

from __future__ import annotations

from typing import Mapping, Sequence

from spg.core.types import Direction, Vec3, step_head
from spg.lang.builder import ObjectInfo, PlaceOutcome

Cell = tuple[int, int, int]


class LatticeBuilder:
    """A Builder over lattice cells anchored at the head's start position."""

    def __init__(
        self,
        objects: Sequence[ObjectInfo],
        positions: Mapping[int, Vec3],
        start: Vec3,
        edge: float,
        table_half: tuple[float, float] | None = None,
    ) -> None:
        self._objects = list(objects)
        self._positions = dict(positions)
        self._start = start
        self._edge = edge
        self._table_half = table_half
        self._placed: set[int] = set()
        self.occupied: dict[Cell, int] = {}
        self.order: list[Cell] = []

    @classmethod
    def unlimited(cls, edge: float, count: int = 2000) -> LatticeBuilder:
        """A builder with `count` anonymous blocks off-world: for footprints and macro offsets."""
        objs = [ObjectInfo(i, "any", "any") for i in range(count)]
        return cls(objs, {}, (0.0, 0.0, edge / 2.0), edge)

    @property
    def edge(self) -> float:
        """Block edge length."""
        return self._edge

    def start_head(self) -> Vec3:
        """The head's initial position."""
        return self._start

    def objects(self) -> Sequence[ObjectInfo]:
        """Unplaced objects in scene order."""
        return [o for o in self._objects if o.id not in self._placed]

    def cell_of(self, p: Vec3) -> Cell:
        """Lattice cell of a world position."""
        e, s = self._edge, self._start
        return (round((p[0] - s[0]) / e), round((p[1] - s[1]) / e), round((p[2] - s[2]) / e))

    def position_of(self, c: Cell) -> Vec3:
        """World position of a lattice cell's centre."""
        e, s = self._edge, self._start
        return (s[0] + c[0] * e, s[1] + c[1] * e, s[2] + c[2] * e)

    def move_head(self, head: Vec3, direction: Direction) -> Vec3:
        """One block edge in the given direction."""
        return step_head(head, direction, self._edge)

    def object_position(self, obj_id: int) -> Vec3:
        """Where an object is now."""
        for c, oid in self.occupied.items():
            if oid == obj_id:
                return self.position_of(c)
        return self._positions[obj_id]

    def place(self, obj_id: int, at: Vec3) -> PlaceOutcome:
        """Put the block in the cell at `at`, reporting overlaps and missing support."""
        c = self.cell_of(at)
        target = self.position_of(c)
        self._placed.add(obj_id)
        self._positions.pop(obj_id, None)
        reason = self._violation(c, target)
        if not reason:
            self.occupied[c] = obj_id
        self.order.append(c)
        return PlaceOutcome(target, not reason, reason)

    def _violation(self, c: Cell, target: Vec3) -> str:
        e = self._edge
        if c in self.occupied:
            return "overlaps a placed block"
        if target[2] < e / 2.0 - 1e-6:
            return "below the table"
        if self._table_half is not None and (
            abs(target[0]) > self._table_half[0] - e / 2 or abs(target[1]) > self._table_half[1] - e / 2
        ):
            return "off the table"
        if c[2] > 0 and (c[0], c[1], c[2] - 1) not in self.occupied:
            return "floating: nothing below"
        if c[2] == 0:
            for p in self._positions.values():
                if abs(p[0] - target[0]) < e * 1.2 and abs(p[1] - target[1]) < e * 1.2 and p[2] < e:
                    return "overlaps a block on the table"
        return ""

"""The goal of a concept call: execute its program on an empty lattice and read off the slots.

The paper executes the concept's program "on the desired objects" to get the expected final
scene. We execute it with spg.lang.Interpreter over spg.world.lattice.LatticeBuilder; `filter`
hands out fresh placeholder objects that remember the attributes asked for, so every placed
block becomes a slot asking for those attributes (blocks of the same kind are interchangeable).
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

from spg.core.errors import BadInputError
from spg.core.types import Vec3
from spg.goal.types import Goal, Slot
from spg.lang import ConceptDef, ExecutionError, Interpreter, parse_call
from spg.lang.builder import ObjectInfo
from spg.lang.interpreter import ANY_WORDS
from spg.world.lattice import LatticeBuilder

_SUPPLY = 400  # placeholders per filter call (more than any structure on the table needs)


class _Placeholders:
    """A `filter` that hands out new placeholder ids and remembers what each one asked for."""

    def __init__(self) -> None:
        self.wanted: dict[int, tuple[str, str]] = {}

    def __call__(self, _objects: Sequence[ObjectInfo], color: Any, shape: Any) -> list[int]:
        start = len(self.wanted)
        c = "any" if color in ANY_WORDS else str(color)
        s = "any" if shape in ANY_WORDS else str(shape)
        for i in range(start, start + _SUPPLY):
            self.wanted[i] = (c, s)
        return list(range(start, start + _SUPPLY))


def goal_from_call(
    concepts: Mapping[str, ConceptDef], call_text: str, edge: float, anchor: Vec3 | None = None
) -> Goal:
    """The goal of a call such as "staircase(3, filter('magenta', 'dice'))".

    concepts: the library's concepts by name. edge: block edge (m). anchor: world position (m)
    of the head's start cell when the structure is pinned (`--at`), None for a relational goal.
    Raises BadInputError when the call does not parse or its program fails on the lattice.
    """
    try:
        call = parse_call(call_text, concepts)
    except Exception as err:  # ProgramError and friends: one message for the user
        raise BadInputError(f"cannot read the call {call_text!r}: {err}") from None
    supply = _Placeholders()
    builder = LatticeBuilder([], {}, (0.0, 0.0, edge / 2.0), edge)
    interp = Interpreter(concepts, builder, selector=supply)
    try:
        trace = interp.run(call)
    except ExecutionError as err:
        raise BadInputError(f"{call_text}: the program fails on an empty table: {err}") from None
    bad = [p for p in trace.placements if not p.supported]
    if bad:
        raise BadInputError(f"{call_text}: the structure does not stand ({bad[0].reason})")
    slots = []
    for i, p in enumerate(trace.placements):
        color, shape = supply.wanted[p.object_id]
        slots.append(Slot(i, builder.cell_of(p.final), color, shape))
    return Goal(tuple(slots), anchor, description=call_text)

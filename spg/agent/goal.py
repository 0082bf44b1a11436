"""The goal the agent hands to an executor: the structure's slots with their blocks and target cells.

This is the seam to goal-conditioned planning: an executor takes a Goal and the scene and makes
the final scene hold every slot's block at its target (spg.agent.executors).
"""

from __future__ import annotations

from dataclasses import dataclass

from spg.agent.slots import Cell
from spg.core.types import Vec3


@dataclass(frozen=True)
class GoalSlot:
    """One slot: build-order index, lattice cell (relative to the start), target centre (m), its block."""

    index: int
    cell: Cell
    target: Vec3
    object_id: int
    color: str
    shape: str


@dataclass(frozen=True)
class Goal:
    """A grounded structure: concept call, head start (m), block edge (m), slots in build order.

    actions: the primitive trace of the grounded program (executed on the lattice), for RESULT.json;
    context: centres (m) of blocks the instruction refers to (an existing structure), for pictures.
    """

    concept: str
    sizes: tuple[int, ...]
    call: str
    start: Vec3
    edge: float
    slots: tuple[GoalSlot, ...]
    actions: tuple[str, ...] = ()
    context: tuple[Vec3, ...] = ()

    def target_of(self, cell: Cell) -> Vec3:
        """World centre of a lattice cell relative to the start."""
        e, s = self.edge, self.start
        return (s[0] + cell[0] * e, s[1] + cell[1] * e, s[2] + cell[2] * e)

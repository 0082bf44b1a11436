"""Pluggable parts of the planner: how the head moves, and which primitive to keep when pruning."""

from __future__ import annotations

from typing import Protocol

from spg.core.types import Box, Direction, KeepAtHead, MoveHead, Vec3, step_head

PolicyAction = MoveHead | KeepAtHead
POLICY_ACTIONS: tuple[PolicyAction, ...] = tuple(MoveHead(d) for d in Direction) + (KeepAtHead(),)


class HeadMover(Protocol):
    """move_head as a function: analytic (one lattice step) or a neural action simulator."""

    def move(self, head: Vec3, direction: Direction) -> Vec3:
        """Where one move_head(direction) takes the head."""
        ...


class PrimitivePolicy(Protocol):
    """pi_neural: current head box and next expected box -> one of the 6 primitive actions."""

    name: str

    def propose(self, head_box: Box, next_box: Box) -> PolicyAction:
        """The primitive action to keep when pruning A_p."""
        ...


class AnalyticHeadMover:
    """move_head as one exact block edge along the direction (the analytic counterpart)."""

    name = "analytic"

    def __init__(self, edge: float) -> None:
        self.edge = edge

    def move(self, head: Vec3, direction: Direction) -> Vec3:
        """One block edge along `direction`."""
        return step_head(head, direction, self.edge)

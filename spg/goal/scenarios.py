"""Scenes of the paper's two goal-conditioned scenarios (Fig. "Integrating a neuro-symbolic planner").

Used by the tests, the benchmark and the report: a tower of red cubes with a wrong green cube in
it, to be repaired where it stands; a row of magenta dice to be finished into a staircase.
"""

from __future__ import annotations

from dataclasses import dataclass

from spg.core.types import BlockSpec, Vec3
from spg.world.config import WorldConfig


@dataclass(frozen=True)
class Scenario:
    """A scene, the call to build, the anchor (None: relational) and a caption."""

    name: str
    blocks: tuple[BlockSpec, ...]
    call: str
    anchor: Vec3 | None
    caption: str


def faulty_tower(world: WorldConfig = WorldConfig()) -> Scenario:
    """Red, green, red stacked at (0, 0); a spare red cube and two distractors lie around."""
    e = world.edge
    blocks = (
        BlockSpec(0, "red", "cube", (0.0, 0.0, e / 2)),
        BlockSpec(1, "green", "cube", (0.0, 0.0, 1.5 * e)),
        BlockSpec(2, "red", "cube", (0.0, 0.0, 2.5 * e)),
        BlockSpec(3, "red", "cube", (0.18, 0.06, e / 2), 0.4),
        BlockSpec(4, "blue", "dice", (-0.16, 0.1, e / 2), 0.2),
        BlockSpec(5, "yellow", "lego", (0.12, -0.12, e / 2), -0.3),
    )
    return Scenario(
        "repair a tower",
        blocks,
        "tower(3, filter('red', 'cube'))",
        (0.0, 0.0, e / 2),
        "a tower of 3 red cubes, here: the green cube in it is wrong",
    )


def row_to_staircase(world: WorldConfig = WorldConfig()) -> Scenario:
    """Three magenta dice in a row from (-0.05, 0); three more magenta dice and distractors around."""
    e = world.edge
    blocks = (
        BlockSpec(0, "magenta", "dice", (-e, 0.0, e / 2)),
        BlockSpec(1, "magenta", "dice", (0.0, 0.0, e / 2)),
        BlockSpec(2, "magenta", "dice", (e, 0.0, e / 2)),
        BlockSpec(3, "magenta", "dice", (-0.15, 0.14, e / 2), 0.5),
        BlockSpec(4, "magenta", "dice", (0.05, 0.17, e / 2), -0.2),
        BlockSpec(5, "magenta", "dice", (0.2, 0.1, e / 2), 0.1),
        BlockSpec(6, "cyan", "cube", (-0.2, -0.1, e / 2), 0.3),
        BlockSpec(7, "orange", "lego", (0.16, -0.12, e / 2), -0.6),
    )
    return Scenario(
        "a staircase from a row",
        blocks,
        "staircase(3, filter('magenta', 'dice'))",
        None,
        "a staircase of magenta dice having 3 steps, from a row of 3 already standing",
    )

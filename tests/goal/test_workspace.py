"""With a robot's workspace, the planner parks blocks and begins structures only where the arm reaches."""

from __future__ import annotations

from spg.core.types import BlockSpec
from spg.goal import GoalConfig, plan_to_goal
from spg.robot.config import RobotConfig
from spg.robot.workspace import reach_ring
from tests.goal.conftest import E, goal_of

RING = reach_ring(RobotConfig())
Y0 = -0.45  # the faulty tower stands in front of the arm's base


def _faulty_tower() -> list[BlockSpec]:
    """Red, green, red stacked at (0, Y0): repairing it parks the top red and the green somewhere."""
    return [
        BlockSpec(0, "red", "cube", (0.0, Y0, E / 2)),
        BlockSpec(1, "green", "cube", (0.0, Y0, 1.5 * E)),
        BlockSpec(2, "red", "cube", (0.0, Y0, 2.5 * E)),
        BlockSpec(3, "red", "cube", (0.2, Y0 - 0.1, E / 2), 0.4),
        BlockSpec(4, "blue", "dice", (-0.2, Y0 + 0.05, E / 2), 0.2),
    ]


def test_parked_blocks_stay_in_the_arms_reach(concepts) -> None:
    blocks = _faulty_tower()
    goal = goal_of(concepts, "tower(3, filter('red', 'cube'))", anchor=(0.0, Y0, E / 2))
    free = plan_to_goal(blocks, goal, GoalConfig(seed=1))
    parked = [m.target for m in free.moves if m.target[2] < E]
    assert len(parked) == 2 and not all(RING(t[0], t[1]) for t in parked)  # the whole table: out of reach
    within = plan_to_goal(blocks, goal, GoalConfig(seed=1, workspace=RING))
    assert [m.object_id for m in within.moves] == [m.object_id for m in free.moves]
    assert all(RING(m.target[0], m.target[1]) for m in within.moves)


def test_a_structure_begun_anew_lies_in_the_workspace(concepts) -> None:
    blocks = [BlockSpec(i, "blue", "cube", (0.1 * i, 0.3, E / 2)) for i in range(3)]
    goal = goal_of(concepts, "row(3, filter('blue', 'cube'))")
    left = plan_to_goal(blocks, goal, GoalConfig(workspace=lambda x, y: x < -0.4 and y < 0.0))
    assert left.placement is not None
    assert all(m.target[0] < -0.4 and m.target[1] < 0.0 for m in left.moves) and len(left.moves) == 3

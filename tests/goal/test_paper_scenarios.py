"""The paper's two scenarios (Fig. "Integrating a neuro-symbolic planner"), executed in PyBullet."""

from spg.goal.scenarios import faulty_tower, row_to_staircase
from tests.goal.conftest import assert_structure, goal_of, run, unmoved


def test_repair_a_tower_by_unstacking_and_restacking(concepts, env):
    sc = faulty_tower()
    goal = goal_of(concepts, sc.call, sc.anchor)
    plan, report = run(env, sc.blocks, goal)
    found = assert_structure(report, goal, sc.blocks, at=sc.anchor)
    assert 1 not in found.values()  # the green cube is out
    assert found[0] == 0 and plan.reused == (0,)  # the red base stays where it is
    assert [m.object_id for m in plan.moves[:2]] == [2, 1]  # unstack: the top red first, then the green
    assert len(plan.moves) == 4
    assert "take the green cube 1 off the tower" in plan.words()
    unmoved(report, sc.blocks, [0, 4, 5])


def test_finish_a_staircase_from_a_row_by_layering_rows(concepts, env):
    sc = row_to_staircase()
    goal = goal_of(concepts, sc.call)
    plan, report = run(env, sc.blocks, goal)
    found = assert_structure(report, goal, sc.blocks)
    assert {found[0], found[1], found[3]} == {0, 1, 2}  # the row is the bottom layer
    assert len(plan.moves) == 3 and set(plan.reused) == {0, 1, 2}
    # rows upon rows: the second layer is laid on the row, then the third on the second
    levels = [round(m.target[2] / 0.05 - 0.5) for m in plan.moves]
    assert levels == [1, 1, 2] and all(m.kind == "move" for m in plan.moves)
    unmoved(report, sc.blocks, [0, 1, 2, 6, 7])

"""More scenes, each planned through plan_to_goal, executed in PyBullet and checked on the final scene."""

import math

import pytest

from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec
from spg.goal import Goal, GoalConfig, plan_to_goal
from spg.goal.scenarios import faulty_tower
from spg.goal.types import Slot
from tests.goal.conftest import E, assert_structure, goal_of, run, scattered, unmoved


def test_pyramid_with_a_wrong_block_in_its_middle_layer(concepts, env):
    goal = goal_of(concepts, "pyramid(3, filter('red', 'cube'))")
    blocks = [BlockSpec(i, "red", "cube", ((i - 2) * E, 0.0, E / 2)) for i in range(5)]
    blocks += [
        BlockSpec(5, "red", "cube", (-E, 0.0, 1.5 * E)),
        BlockSpec(6, "green", "cube", (0.0, 0.0, 1.5 * E)),
    ]
    blocks += [
        BlockSpec(7, "red", "cube", (E, 0.0, 1.5 * E)),
        BlockSpec(8, "red", "cube", (0.0, 0.0, 2.5 * E)),
    ]
    blocks += [
        BlockSpec(9, "red", "cube", (0.25, 0.2, E / 2), 0.3),
        BlockSpec(10, "blue", "cube", (-0.25, 0.2, E / 2)),
    ]
    plan, report = run(env, blocks, goal)
    found = assert_structure(report, goal, blocks, at=(-2 * E, 0.0, E / 2))
    assert 6 not in found.values()
    assert len(plan.moves) == 4  # the apex off, the green out, a red in, the apex back
    assert plan.moves[0].object_id == 8 and plan.moves[1].object_id == 6
    unmoved(report, blocks, [0, 1, 2, 3, 4, 5, 7, 10])


def test_target_cells_blocked_when_anchored(concepts, env):
    at = (0.2, 0.1, E / 2)
    goal = goal_of(concepts, "staircase(2, filter('blue', 'cube'))", anchor=at)
    blocks = [
        BlockSpec(0, "yellow", "lego", (0.2, 0.1, E / 2)),  # in the anchor cell
        BlockSpec(1, "white", "dice", (0.2 + E, 0.1, E / 2), 0.4),  # in the second cell, turned
        BlockSpec(2, "green", "cube", (0.2 + E, 0.1, 1.5 * E)),  # on top of it
        *scattered([("blue", "cube")] * 3, seed=1, first_id=3, keep_out=[(0.2, 0.1, 0.0), (0.25, 0.1, 0.0)]),
    ]
    plan, report = run(env, blocks, goal)
    found = assert_structure(report, goal, blocks, at=at)
    assert set(found.values()) == {3, 4, 5}
    assert [m.object_id for m in plan.moves].index(2) < [m.object_id for m in plan.moves].index(
        1
    )  # top first
    assert "take the green cube 2 off the tower" in plan.words()


def _blue_tower_and_loose(n_loose: int):
    tower = [
        BlockSpec(0, "blue", "cube", (-0.4, -0.2, E / 2)),
        BlockSpec(1, "blue", "cube", (-0.4, -0.2, 1.5 * E)),
    ]
    loose = scattered(
        [("blue", "cube")] * n_loose + [("red", "lego")] * 2, seed=4, first_id=2, keep_out=[(-0.4, -0.2, 0)]
    )
    return tower + list(loose)


def test_other_structures_are_left_alone_when_free_blocks_suffice(concepts, env):
    goal = goal_of(concepts, "row(3, filter('blue', 'cube'))")
    blocks = _blue_tower_and_loose(3)
    plan, report = run(env, blocks, goal)
    found = assert_structure(report, goal, blocks)
    assert not {0, 1} & set(found.values()) and not plan.notes
    unmoved(report, blocks, [0, 1, 5, 6])


def test_blocks_borrowed_from_another_structure_only_when_no_free_one_exists(concepts, env):
    goal = goal_of(concepts, "row(3, filter('blue', 'cube'))")
    blocks = _blue_tower_and_loose(1)
    plan, report = run(env, blocks, goal)
    found = assert_structure(report, goal, blocks)
    assert {0, 1} <= set(found.values())  # both tower blocks are taken (the top one first)
    unmoved(report, blocks, [3, 4])


def test_a_goal_needing_twenty_moves(concepts, env):
    goal = goal_of(concepts, "staircase(6, filter('red', 'cube'))")  # 21 blocks
    blocks = scattered([("red", "cube")] * 21 + [("blue", "dice")] * 4, seed=7)
    plan, report = run(env, blocks, goal)
    assert len(plan.moves) >= 20
    assert_structure(report, goal, blocks)
    unmoved(report, blocks, [b.id for b in blocks if b.color == "blue"])


def test_distractors_touching_the_structure_do_not_move(concepts, env):
    goal = goal_of(concepts, "staircase(3, filter('magenta', 'dice'))")
    row = [BlockSpec(i, "magenta", "dice", ((i - 1) * E, 0.0, E / 2)) for i in range(3)]
    touching = [
        BlockSpec(3, "cyan", "cube", (0.0, E, E / 2)),
        BlockSpec(4, "white", "lego", (-2 * E, 0.0, E / 2)),
    ]
    loose = scattered(
        [("magenta", "dice")] * 3 + [("orange", "cube")] * 6, seed=2, first_id=5, keep_out=[(0, 0, 0)]
    )
    blocks = row + touching + list(loose)
    plan, report = run(env, blocks, goal)
    assert_structure(report, goal, blocks, at=(-E, 0.0, E / 2))
    assert {3, 4} <= set(plan.relevant)  # related to the row, hence in O' ...
    unmoved(
        report, blocks, [0, 1, 2, 3, 4] + [b.id for b in loose if b.color == "orange"]
    )  # ... and still unmoved


def test_every_move_takes_a_clear_block(concepts, env):
    goal = goal_of(concepts, "tower(3, filter('red', 'cube'))", anchor=(0.0, 0.0, E / 2))
    stack = [
        BlockSpec(i, c, "cube", (0.0, 0.0, (i + 0.5) * E))
        for i, c in enumerate(["red", "green", "blue", "red"])
    ]
    blocks = stack + [BlockSpec(4, "red", "cube", (0.2, 0.2, E / 2))]
    plan, report = run(env, blocks, goal)
    assert_structure(report, goal, blocks, at=(0.0, 0.0, E / 2))
    where = {b.id: b.position for b in blocks}
    for m in plan.moves:
        below_nothing = all(
            not (
                math.dist(p[:2], where[m.object_id][:2]) < 0.5 * E and p[2] > where[m.object_id][2] + 0.5 * E
            )
            for oid, p in where.items()
            if oid != m.object_id
        )
        assert below_nothing, f"block {m.object_id} was taken from under another"
        where[m.object_id] = m.target
    assert [m.object_id for m in plan.moves[:3]] == [3, 2, 1]


def test_goal_already_standing_needs_no_move(concepts):
    goal = goal_of(concepts, "row(2, filter('red', 'any'))")
    blocks = [
        BlockSpec(0, "red", "lego", (0.1, 0.1, E / 2)),
        BlockSpec(1, "red", "dice", (0.1 + E, 0.1, E / 2)),
    ]
    plan = plan_to_goal(blocks, goal)
    assert plan.moves == () and plan.words().startswith("nothing to do") and set(plan.reused) == {0, 1}


def test_not_enough_blocks_says_needed_and_available(concepts):
    goal = goal_of(concepts, "tower(4, filter('red', 'cube'))")
    blocks = scattered([("red", "cube")] * 3 + [("red", "dice")], seed=3)
    with pytest.raises(CannotBeDoneError, match="not enough blocks: 4 red cubes needed, 3 available"):
        plan_to_goal(blocks, goal)


def test_a_callers_assignment_is_honoured(concepts, env):
    goal = goal_of(concepts, "tower(2, filter('any', 'any'))")
    blocks = scattered([("red", "cube"), ("blue", "dice"), ("green", "lego")], seed=5)
    fixed = Goal(goal.slots, assignment=((0, 2), (1, 0)), description="a green lego under a red cube")
    plan, report = run(env, blocks, fixed)
    found = assert_structure(report, fixed, blocks)
    assert found == {0: 2, 1: 0}
    unmoved(report, blocks, [1])  # the blue dice is not asked for (the green lego, turned, is laid anew)


def test_neural_grounding_plans_and_executes(concepts, env, small_run):
    """The pre-trained on-table classifier and VAE ground will-not-be-floating and place-random."""
    sc = faulty_tower()
    goal = goal_of(concepts, sc.call)  # relational this time
    plan, report = run(env, sc.blocks, goal, GoalConfig(grounding="neural", neural_dir=small_run[0]))
    assert any(m.kind == "place-random" for m in plan.moves)  # a VAE sample
    found = assert_structure(report, goal, sc.blocks)
    assert 1 not in found.values() and len(plan.moves) <= 4


def test_blocks_kept_still_never_move(concepts):
    at = (0.1, 0.1, E / 2)
    goal = goal_of(concepts, "row(2, filter('red', 'cube'))", anchor=at)
    blocks = [
        BlockSpec(0, "white", "dice", at),
        *scattered([("red", "cube")] * 2, seed=6, first_id=1, keep_out=[at]),
    ]
    plan = plan_to_goal(blocks, goal)
    assert plan.moves[0].object_id == 0  # the white dice is cleared off the anchor cell ...
    still = Goal(goal.slots, goal.anchor, keep_still=(0,))
    with pytest.raises(CannotBeDoneError, match="no plan"):  # ... unless it must stay
        plan_to_goal(blocks, still)


def test_a_count_of_wanted_blocks_in_words():
    # the old message said "4 red cube needed"
    def words(color: str, shape: str, n: int) -> str:
        return Slot(0, (0, 0, 0), color, shape).wanted_count(n)

    assert [words("red", "cube", n) for n in (1, 4)] == ["1 red cube", "4 red cubes"]
    assert [words("any", "dice", n) for n in (1, 2)] == ["1 die", "2 dice"]
    assert [words("red", "any", n) for n in (1, 3)] == ["1 red block", "3 red blocks"]
    assert words("blue", "lego", 2) == "2 blue lego"

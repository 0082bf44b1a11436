"""The expansion's moves (spg.goal.expansion), each shown a case where getting one wrong changes the plan.

- every step of a plan says which block moves, from where it stood, to where, and for a
  move(rel, a, b) a goal relation (or its mirror) whose reference stands one step away, for a
  place-at the block's pin;
- a goal block standing in the pinned cell goes straight to its own cell: the pinned block's
  place-at does not hold back the other blocks' moves;
- every distinct proposal whose preconditions hold is a successor, once (none lost after a
  duplicate or after a move that would float);
- a block rests on the block below first: its move names that block;
- a node's cost is its number of moves, its key that of its positions; the start has the scene
  graph a move computes (the problem's threshold).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.core.types import BlockSpec, Direction
from spg.goal.expansion import Expander
from spg.goal.problem import Problem, Step
from spg.goal.search import breadth_first, search
from spg.goal.types import Relation
from tests.goal.conftest import E, goal_of
from tests.goal.test_optimality import _cases
from tests.goal.test_search_decisions import problems

RIGHT, LEFT, TOP = Direction.RIGHT, Direction.LEFT, Direction.TOP
_MIRROR = {Direction.LEFT: Direction.RIGHT, Direction.FRONT: Direction.BACK}


def replay(problem: Problem, steps: tuple[Step, ...]) -> None:
    """Each step names the block that moves, where it stood and where it goes; a move(rel, a, b)
    names a goal relation (a, b, rel) or its mirror, and b stands one step from the target; a
    place-at puts a pinned block at its pin."""
    pos = {oid: np.asarray(p, float) for oid, p in zip(problem.ids, problem.positions)}
    for st in steps:
        assert st.object_id in problem.movable, st
        assert np.allclose(st.source, pos[st.object_id]), st
        t = np.asarray(st.target, float)
        assert t.shape == (3,), st
        if st.kind == "move":
            assert st.direction is not None and st.reference is not None, st
            rel = (
                Relation(_MIRROR[st.direction], st.reference, st.object_id)
                if st.direction in _MIRROR
                else Relation(st.direction, st.object_id, st.reference)
            )
            assert rel in problem.goal, st
            expected = pos[st.reference] + np.array(st.direction.unit, float) * problem.edge
            assert np.max(np.abs(expected - t)) < 0.3 * problem.edge, st
        elif st.kind == "place-at":
            assert (st.object_id, st.target) in problem.pins, st
        else:
            assert st.kind == "place-random", st
        pos[st.object_id] = t


def test_every_step_names_its_block_source_and_relation(concepts):
    kinds: set[tuple[str, bool]] = set()
    mirrored = 0
    # the faulty tower, the pyramid and the row through a stack (known cells, then fully relational)
    some = [case for k, case in enumerate(_cases(concepts)) if k in (0, 2, 3)]
    cases = [problems(concepts, blocks, goal)[0] for _name, blocks, goal in some]
    pinned = _pinned_cell_taken(concepts)
    for known in [*cases, pinned, _pinned_row_scattered(concepts)]:
        # fully relational with the pin (a place-at) and, for the pinned row, without it (a mirrored move)
        unpinned = [dataclasses.replace(known, targets={}, pins=())] if known is pinned else []
        for problem in (known, dataclasses.replace(known, targets={}), *unpinned):
            steps = search(problem, "admissible", greedy_pruning=False).steps
            replay(problem, steps)
            kinds |= {(st.kind, bool(problem.targets)) for st in steps}
            mirrored += sum(st.direction in _MIRROR for st in steps)
    # moves both with known cells and fully relational, mirrored ones among them
    assert {
        ("move", True),
        ("move", False),
        ("place-random", True),
        ("place-at", True),
        ("place-at", False),
    } <= kinds, kinds
    assert mirrored > 0


def test_the_replay_check_sees_a_wrong_step(concepts):
    problem = dataclasses.replace(_pinned_cell_taken(concepts), targets={}, pins=())
    steps = search(problem, "admissible", greedy_pruning=False).steps
    replay(problem, steps)
    move = next(i for i, st in enumerate(steps) if st.kind == "move")
    wrong = [
        dataclasses.replace(steps[move], object_id=None),
        dataclasses.replace(steps[move], source=(0.0, 0.0, 0.0)),
        dataclasses.replace(steps[move], direction=None),
        dataclasses.replace(steps[move], reference=None),
        dataclasses.replace(steps[move], direction=Direction.BACK),
    ]
    for bad in wrong:
        try:
            replay(problem, (*steps[:move], bad, *steps[move + 1 :]))
        except AssertionError:
            continue
        raise AssertionError(f"replay accepted {bad}")


Y = 0.1
CELLS = {0: (0.0, Y, E / 2), 1: (E, Y, E / 2), 3: (2 * E, Y, E / 2)}


def _pinned_row(concepts, start: dict[int, tuple[float, float, float]]) -> Problem:
    """A row of red cubes 0, 1, 3 in cells x = 0, e, 2e with block 0 pinned to the first, the
    cubes starting at `start`. The blue die 2 is not movable."""
    blocks = [BlockSpec(i, "red", "cube", start[i]) for i in (0, 1, 3)]
    blocks.insert(2, BlockSpec(2, "blue", "dice", (0.25, -0.2, E / 2)))
    known = problems(concepts, blocks, goal_of(concepts, "row(3, filter('red', 'cube'))"))[0]
    return dataclasses.replace(
        known,
        targets=dict(CELLS),
        pins=((0, CELLS[0]),),
        goal=frozenset({Relation(RIGHT, 1, 0), Relation(RIGHT, 3, 1)}),
        goal_objects=frozenset({0, 1, 3}),
        movable=frozenset({0, 1, 3}),
        reserved=np.array(list(CELLS.values())),
        clear_cells=np.zeros((0, 3)),
    )


def _pinned_cell_taken(concepts) -> Problem:
    """The pinned row: 3 stands in its cell, 1 stands in the pinned one, 0 lies away."""
    return _pinned_row(concepts, {0: (-0.2, 0.25, E / 2), 1: CELLS[0], 3: CELLS[3]})


def _pinned_row_scattered(concepts) -> Problem:
    """The pinned row, its three cubes lying apart: 0 goes to its pin before anything is next to it."""
    return _pinned_row(concepts, {0: (-0.2, 0.25, E / 2), 1: (-0.1, -0.2, E / 2), 3: (0.2, 0.25, E / 2)})


def test_a_block_in_the_pinned_cell_goes_straight_to_its_own_cell(concepts):
    # block 0 (pinned, first among the goal blocks) cannot go to its cell while 1 stands there;
    # 1 can go to its own cell, left of 3, at once: two moves, not park 1, place 0, move 1
    problem = _pinned_cell_taken(concepts)
    assert list(problem.targets)[0] == 0
    best = breadth_first(problem, max_depth=4)
    assert best is not None and len(best.steps) == 2, best
    first, second = best.steps
    assert (first.object_id, first.kind, first.direction, first.reference) == (1, "move", LEFT, 3)
    assert (second.object_id, second.kind, second.target) == (0, "place-at", CELLS[0])
    for heuristic, prune in (("admissible", False), ("missing-relations", True)):
        assert search(problem, heuristic, greedy_pruning=prune).steps == best.steps


def _row_with_a_gap(concepts) -> Problem:
    """Fully relational: red cubes 0 and 2 two edges apart, 1 and 3 lying away; the goal: 1 between
    them (1 right of 0, 2 right of 1) and 3 on top of 1. Moving 1 between them is proposed twice
    (next to 0, and next to 2), before 3's move."""
    blocks = [
        BlockSpec(0, "red", "cube", (0.0, 0.1, E / 2)),
        BlockSpec(1, "red", "cube", (-0.2, -0.2, E / 2)),
        BlockSpec(2, "red", "cube", (2 * E, 0.1, E / 2)),
        BlockSpec(3, "red", "cube", (0.2, 0.25, E / 2)),
    ]
    known = problems(concepts, blocks, goal_of(concepts, "row(3, filter('red', 'cube'))"))[0]
    return dataclasses.replace(
        known,
        goal=frozenset({Relation(RIGHT, 1, 0), Relation(RIGHT, 2, 1), Relation(TOP, 3, 1)}),
        targets={},
        pins=(),
        goal_objects=frozenset({0, 1, 2, 3}),
        movable=frozenset({0, 1, 2, 3}),
        clear_cells=np.zeros((0, 3)),
    )


def _rkey(t) -> tuple[int, ...]:
    return tuple(int(round(float(v) * 1e4)) for v in t)


def test_every_distinct_proposal_that_may_be_done_is_a_successor_once(concepts):
    # the proposals a node makes, deduplicated by (block, target), minus those whose block is not
    # clear, whose target is taken or would float: each is a successor, once
    checked = 0
    problems_ = [_row_with_a_gap(concepts), dataclasses.replace(_pinned_row_scattered(concepts), targets={})]
    blocks = [
        BlockSpec(0, "blue", "dice", (0.0, 0.0, E / 2)),
        BlockSpec(1, "red", "cube", (0.0, 0.0, 1.5 * E)),
        BlockSpec(2, "red", "cube", (0.2, 0.1, E / 2)),
    ]
    floating = problems(concepts, blocks, goal_of(concepts, "row(2, filter('red', 'cube'))"))[0]
    # 1 lies on the die: putting 2 next to it would float 2, putting 1 next to 2 would not
    for goal in ({Relation(RIGHT, 2, 1)}, {Relation(RIGHT, 1, 2)}):
        problems_.append(dataclasses.replace(floating, targets={}, goal=frozenset(goal)))
    for problem in problems_:
        s = Expander(problem, "admissible", greedy_pruning=False)
        root = s.root()
        for node in [root, *s.successors(root)[:4]]:
            expected: dict[tuple[int, tuple[int, ...]], Step] = {}
            for a, target, step in s.relational_proposals(node):
                k = (a, _rkey(target))
                if k in expected:
                    continue
                expected[k] = step
            doable = set()
            for (a, _t), step in expected.items():
                t = np.asarray(step.target, float)
                if not s.clear_on_top(node, a) or not s.can_place(node, a, t):
                    continue
                if s.supported(s.child(node, a, t, step), a, t):
                    doable.add(step)
            kids = [k.step for k in s.successors(node) if k.step.kind != "place-random"]
            assert len(kids) == len(set(kids)), kids
            assert set(kids) == doable, set(kids) ^ doable
            checked += len(doable)
    assert checked > 10


def _wall(concepts, ids: tuple[int, int, int, int]) -> Problem:
    """A 2 x 2 wall with known cells: bottom p, q (q right of p), top r on p, s on q (s right of r).
    p, q, r stand in their cells, s lies away; ids: the object ids of p, q, r, s."""
    p, q, r, s = ids
    cells = {p: (0.0, 0.1, E / 2), q: (E, 0.1, E / 2), r: (0.0, 0.1, 1.5 * E), s: (E, 0.1, 1.5 * E)}
    start = {**cells, s: (-0.2, -0.2, E / 2)}
    blocks = [BlockSpec(i, "red", "cube", start[i]) for i in sorted(ids)]
    known = problems(concepts, blocks, goal_of(concepts, "tower(2, filter('red', 'cube'))"))[0]
    goal = {Relation(RIGHT, q, p), Relation(TOP, r, p), Relation(TOP, s, q), Relation(RIGHT, s, r)}
    return dataclasses.replace(
        known,
        targets=cells,
        pins=(),
        goal=frozenset(goal),
        goal_objects=frozenset(ids),
        movable=frozenset(ids),
        reserved=np.array(list(cells.values())),
        clear_cells=np.zeros((0, 3)),
    )


def test_a_block_rests_on_the_block_below_first(concepts):
    # the wall's last block s goes right of r and on top of q, both in place: its move names the
    # block below (for every numbering of the blocks, whatever order the goal's set iterates in)
    for ids in ((0, 1, 2, 3), (3, 2, 1, 0), (1, 3, 0, 2), (2, 0, 3, 1), (0, 2, 1, 3), (3, 1, 2, 0)):
        problem = _wall(concepts, ids)
        (step,) = search(problem, "admissible", greedy_pruning=False).steps
        assert (step.object_id, step.kind, step.direction, step.reference) == (ids[3], "move", TOP, ids[1])


def test_a_nodes_cost_is_its_number_of_moves_and_its_key_its_positions(concepts):
    problem = _pinned_row_scattered(concepts)
    s = Expander(problem, "admissible", greedy_pruning=False)
    node = s.root()
    assert node.g == 0 and node.parent is None and node.step is None
    # the start is a state like the others: its key is that of its positions
    assert node.key == s.key_of(node.pos) == s.key_of(np.asarray(problem.positions, float))
    for depth in range(1, 4):
        kids = s.successors(node)
        assert kids and all(k.g == depth and k.parent is node for k in kids)
        assert all(k.key == s.key_of(k.pos) != node.key for k in kids)
        node = kids[0]


def test_the_start_has_the_scene_graph_a_move_computes(concepts):
    # each block moved away and back: the relations are the start's again; with a low threshold
    # too, where a cube 0.3 edges off the head cell right of another still counts as right of it
    blocks = [
        BlockSpec(0, "red", "cube", (0.0, 0.1, E / 2)),
        BlockSpec(1, "red", "cube", (1.3 * E, 0.1, E / 2)),
        BlockSpec(2, "red", "cube", (-0.2, -0.2, E / 2)),
    ]
    skewed = problems(concepts, blocks, goal_of(concepts, "row(2, filter('red', 'cube'))"))[0]
    low = dataclasses.replace(skewed, threshold=0.3)
    cases = [_wall(concepts, (0, 1, 2, 3)), _row_with_a_gap(concepts), skewed, low]
    for problem in cases:
        s = Expander(problem, "admissible", greedy_pruning=False)
        root = s.root()
        for a, oid in enumerate(problem.ids):
            if oid not in problem.movable or not s.clear_on_top(root, a):
                continue
            away = s.child(
                root, a, np.array([0.25, 0.25, E / 2]), Step(oid, (0, 0, 0), (0, 0, 0), "place-random")
            )
            back = s.child(away, a, root.pos[a].copy(), Step(oid, (0, 0, 0), (0, 0, 0), "place-random"))
            assert back.rels == root.rels, (oid, back.rels ^ root.rels)
    assert Relation(RIGHT, 1, 0) in Expander(low, "admissible", False).root().rels
    assert Relation(RIGHT, 1, 0) not in Expander(skewed, "admissible", False).root().rels

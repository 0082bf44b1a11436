"""The expansion's decisions (spg.goal.expansion), each shown a case where getting it wrong changes the answer.

- in place: a block within a quarter edge of its cell on every axis, standing on blocks in place;
- a block already in place is never moved into its cell again;
- the admissible heuristic counts a maximal matching: disjoint missing relations count one each,
  relations sharing a block once;
- a pinned block's step is a place-at naming that block, where it stood and its pin;
- greedy pruning can cost a move: here every shortest plan starts with a move that makes one
  goal relation and breaks another, which pruning drops; breadth-first search and admissible A*
  without pruning find the two-move plan, the pruned search needs three.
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
from tests.goal.test_search_decisions import faulty, problems

RIGHT, TOP = Direction.RIGHT, Direction.TOP
# red cubes 0, 1 in a row, a blue die right of 1, red cube 3 further away
ROW_BLOCKS = [
    BlockSpec(0, "red", "cube", (0.0, 0.0, E / 2)),
    BlockSpec(1, "red", "cube", (E, 0.0, E / 2)),
    BlockSpec(2, "blue", "dice", (2 * E, 0.0, E / 2)),
    BlockSpec(3, "red", "cube", (0.0, 0.2, E / 2)),
]


def _park(oid: int) -> Step:
    return Step(oid, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), "place-random")


def test_in_place_is_within_a_quarter_edge_on_every_axis(concepts):
    # faulty tower, anchored: block 0 stands in its cell (0, 0, e/2), the target's x, y are 0
    problem = faulty(concepts)
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    a = s.index[0]
    assert s.in_place(root, 0, {})
    t = np.asarray(problem.targets[0])
    for axis in range(3):
        # a quarter edge exactly is in (x and y, where the target's coordinate is 0 and the
        # difference is exact)
        quarter = ((0.25, True),) if axis < 2 else ()
        for off, inside in ((0.2, True), *quarter, (0.3, False), (1.0, False), (-0.3, False)):
            shifted = t.copy()
            shifted[axis] += off * E
            node = s.child(root, a, shifted, _park(0))
            assert bool(s.in_place(node, 0, {})) == inside, (axis, off)


def test_in_place_needs_the_blocks_below_in_place(concepts):
    # block 3's cell is the top one: put it there on top of the green cube (block 2, whose cell
    # is the middle one, taken away): it stands in its cell but not on blocks in theirs
    problem = faulty(concepts)
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    away = s.child(root, s.index[2], np.array([0.3, -0.2, E / 2]), _park(2))
    top = s.child(away, s.index[3], np.asarray(problem.targets[3]), _park(3))
    assert not s.in_place(top, 2, {}) and not s.in_place(top, 3, {})
    assert s.in_place(top, 0, {})
    # the same cell with block 2 in its own cell below is in place
    fixed = s.child(root, s.index[1], np.array([0.3, -0.2, E / 2]), _park(1))  # green cube away
    fixed = s.child(fixed, s.index[2], np.asarray(problem.targets[2]), _park(2))
    fixed = s.child(fixed, s.index[3], np.asarray(problem.targets[3]), _park(3))
    assert all(s.in_place(fixed, oid, {}) for oid in (0, 2, 3))


def test_a_block_in_place_is_not_moved_into_its_cell_again(concepts):
    # the row's kept blocks 0 and 1 stand in their cells, and nothing stands on them
    known = problems(concepts, ROW_BLOCKS, goal_of(concepts, "row(3, filter('red', 'cube'))"))[0]
    assert set(known.targets) == {0, 1, 3}
    s = Expander(known, "admissible", greedy_pruning=False)
    root = s.root()
    for oid in (0, 1):
        # a tenth of an edge off its cell: still in place, so no move puts it into its cell
        a = s.index[oid]
        nudged = s.child(root, a, np.asarray(known.targets[oid]) + np.array([0.1 * E, 0.0, 0.0]), _park(oid))
        assert s.in_place(nudged, oid, {})
        for node in (root, nudged):
            kinds = {(k.step.object_id, k.step.kind) for k in s.successors(node)}
            assert (3, "move") in kinds
            assert not {(oid, "move"), (oid, "place-at")} & kinds, kinds


def _scattered_problem(concepts, goal: frozenset[Relation]) -> Problem:
    """Four red cubes lying apart on the table, fully relational, with the given goal relations."""
    blocks = [BlockSpec(i, "red", "cube", (-0.2 + 0.13 * i, 0.1 * (i % 2), E / 2)) for i in range(4)]
    known = problems(concepts, blocks, goal_of(concepts, "row(4, filter('red', 'cube'))"))[0]
    return dataclasses.replace(
        known, goal=goal, targets={}, pins=(), clear_cells=known.clear_cells[:0], goal_objects=frozenset()
    )


def test_the_admissible_heuristic_counts_a_maximal_matching(concepts):
    disjoint = _scattered_problem(concepts, frozenset({Relation(RIGHT, 1, 0), Relation(TOP, 3, 2)}))
    s = Expander(disjoint, "admissible", greedy_pruning=False)
    root = s.root()
    assert s.h_missing(root.rels, root.pos) == 2 == s.h_matching(root.rels, root.pos)
    assert len(search(disjoint, "admissible", greedy_pruning=False).steps) == 2
    chain = _scattered_problem(
        concepts, frozenset({Relation(RIGHT, 1, 0), Relation(RIGHT, 2, 1), Relation(RIGHT, 3, 2)})
    )
    s = Expander(chain, "admissible", greedy_pruning=False)
    root = s.root()
    # 0-1, 1-2, 2-3 in sorted order: 0-1 is taken, 1-2 shares block 1, 2-3 is taken
    assert s.h_missing(root.rels, root.pos) == 3 and s.h_matching(root.rels, root.pos) == 2


def test_a_pinned_block_is_placed_at_its_pin(concepts):
    # the free-site placement of a row pins its first block: the plan's place-at names it
    blocks = ROW_BLOCKS
    pinned = [
        p for p in problems(concepts, blocks, goal_of(concepts, "row(3, filter('red', 'cube'))")) if p.pins
    ]
    assert pinned
    start = {b.id: b.position for b in blocks}
    checked = 0
    for problem in pinned:
        ((oid, at),) = problem.pins
        if max(abs(a - b) for a, b in zip(start[oid], at)) < 0.25 * E:
            continue  # the pin already met
        steps = search(problem, "admissible", greedy_pruning=False).steps
        placed = [st for st in steps if st.kind == "place-at"]
        assert len(placed) == 1, steps
        assert placed[0].object_id == oid and placed[0].target == at
        assert np.allclose(placed[0].source, start[oid])
        checked += 1
    assert checked


def _blocked_row(concepts) -> Problem:
    """Red cubes 0, 1 in a row, a blue die (not movable) right of 1, red cube 3 further away;
    the goal: 0, 1, 3 in a row in that order (1 right of 0, 3 right of 1), fully relational."""
    known = problems(concepts, ROW_BLOCKS, goal_of(concepts, "row(3, filter('red', 'cube'))"))[0]
    goal = frozenset({Relation(RIGHT, 1, 0), Relation(RIGHT, 3, 1)})
    return dataclasses.replace(
        known,
        goal=goal,
        targets={},
        pins=(),
        clear_cells=known.clear_cells[:0],
        movable=frozenset({0, 1, 3}),
        goal_objects=frozenset({0, 1, 3}),
    )


def test_greedy_pruning_can_cost_a_move(concepts):
    problem = _blocked_row(concepts)
    best = breadth_first(problem, max_depth=4)
    assert best is not None and len(best.steps) == 2
    # the shortest plan: 1 to the left of 3 (makes "3 right of 1", breaks "1 right of 0"), then 0
    first = best.steps[0]
    assert (first.object_id, first.kind, first.direction, first.reference) == (1, "move", Direction.LEFT, 3)
    assert len(search(problem, "admissible", greedy_pruning=False).steps) == 2
    assert len(search(problem, "missing-relations", greedy_pruning=False).steps) == 2
    for heuristic in ("admissible", "missing-relations"):
        pruned = search(problem, heuristic, greedy_pruning=True).steps
        assert len(pruned) == 3, pruned
        assert pruned[0].kind == "place-random"

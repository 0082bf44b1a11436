"""The expansion's preconditions and its parking rules (spg.goal.expansion), each at its boundary.

- is-clear for the target: a block does not stand in its own way, and putting it where it
  stands is no move; a block half an edge from its place slides there in one move;
- will-not-be-floating: a target within a quarter edge of table height rests on the table;
- may park (known cells): a block raised above the table or within 1.21 edges of a goal cell or
  a cell to clear, not one out of everybody's way;
- settled (fully relational): a goal block whose goal relations and pin hold, on settled blocks,
  is not parked; the memo gives the same answer when asked again.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.core.types import BlockSpec, Direction
from spg.goal.expansion import Expander, Node
from spg.goal.problem import Problem, Step
from spg.goal.search import breadth_first, search
from spg.goal.types import Relation
from tests.goal.conftest import E, goal_of
from tests.goal.test_expansion_moves import CELLS, _pinned_row
from tests.goal.test_search_decisions import problems

RIGHT, TOP = Direction.RIGHT, Direction.TOP
Z = E / 2


def _step(oid: int) -> Step:
    return Step(oid, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), "place-random")


def _moved(s: Expander, node: Node, oid: int, at) -> Node:
    return s.child(node, s.index[oid], np.asarray(at, float), _step(oid))


def _loose_row(concepts) -> Problem:
    """The pinned row with its cubes lying apart."""
    return _pinned_row(concepts, {0: (-0.2, 0.25, Z), 1: (-0.1, -0.2, Z), 3: (0.2, 0.25, Z)})


def test_a_block_is_not_in_its_own_way_and_staying_put_is_no_move(concepts):
    s = Expander(_loose_row(concepts), "admissible", greedy_pruning=False)
    root = s.root()
    a = s.index[1]
    here = root.pos[a].copy()
    assert not s.can_place(root, a, here)
    # half an edge along x: the cell overlaps where block 1 stands now, which it leaves
    assert s.can_place(root, a, here + np.array([0.5 * E, 0.0, 0.0]))
    # a micrometre is a move (the bound is exact: 0 - 1e-6)
    at_origin = _moved(s, root, 1, (0.0, -0.2, Z))
    assert s.can_place(at_origin, a, np.array([1e-6, -0.2, Z]))
    # but another block's footprint is in the way
    other = root.pos[s.index[3]]
    assert not s.can_place(root, a, other + np.array([0.5 * E, 0.0, 0.0]))


def test_a_block_half_an_edge_from_its_place_slides_there_in_one_move(concepts):
    # fully relational row(2): red cube 1 lies 1.5 edges right of red cube 0; one move puts it
    # (or 0) one edge away, through the cell it overlaps now
    blocks = [
        BlockSpec(0, "red", "cube", (0.0, 0.1, Z)),
        BlockSpec(1, "red", "cube", (1.5 * E, 0.1, Z)),
        BlockSpec(2, "blue", "dice", (0.25, -0.2, Z)),
    ]
    known = problems(concepts, blocks, goal_of(concepts, "row(2, filter('red', 'cube'))"))[0]
    problem = dataclasses.replace(
        known, goal=frozenset({Relation(RIGHT, 1, 0)}), targets={}, pins=(), clear_cells=np.zeros((0, 3))
    )
    best = breadth_first(problem, max_depth=3)
    assert best is not None and len(best.steps) == 1, best
    assert best.steps[0].kind == "move"
    assert len(search(problem, "admissible", greedy_pruning=False).steps) == 1


def test_within_a_quarter_edge_of_table_height_rests_on_the_table(concepts):
    s = Expander(_loose_row(concepts), "admissible", greedy_pruning=False)
    root = s.root()
    a = s.index[1]
    for dz, rests in ((0.0, True), (0.2 * E, True), (-0.2 * E, True), (0.3 * E, False)):
        t = np.array([-0.1, -0.1, Z + dz])
        assert s.supported(s.child(root, a, t, _step(1)), a, t) == rests, dz


def test_only_a_block_in_the_way_or_raised_may_be_parked(concepts):
    problem = _loose_row(concepts)
    cell = np.asarray(CELLS[0])
    problem = dataclasses.replace(problem, clear_cells=np.array([(0.0, -0.2, Z)]))
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    a = s.index[1]
    # blocks on the table away from every goal cell and every cell to clear stay where they are
    assert not any(s.may_park(root, s.index[oid]) for oid in (0, 1, 3))
    cases = {
        "in a goal cell": (cell, True),
        "1.2 edges from a goal cell": (cell + [0.0, 1.2 * E, 0.0], True),
        "exactly 1.21 edges from it": (np.array([-1.21 * E, cell[1], Z]), False),
        "1.5 edges from it": (cell + [0.0, 1.5 * E, 0.0], False),
        "in the cell to clear": (np.array([0.0, -0.2, Z]), True),
        "far away, a little high": (np.array([-0.2, -0.3, 0.8 * E]), True),
        "far away, raised": (np.array([-0.2, -0.3, 1.5 * E]), True),
        "far away, exactly 0.75 edges up": (np.array([-0.2, -0.3, 0.75 * E]), False),
    }
    for name, (at, expected) in cases.items():
        assert s.may_park(_moved(s, root, 1, at), a) == expected, name
    # fully relational, any block may be parked
    free = Expander(dataclasses.replace(problem, targets={}), "admissible", greedy_pruning=False)
    assert all(free.may_park(root, free.index[oid]) for oid in (0, 1, 3))


def _settling(concepts, pins=()) -> Problem:
    """Fully relational: goal 1 on 0 (met: 1 stands on 0) and 3 right of 2 (not met: 2 stands on
    the green cube 5, 3 on the table apart); 0-3 are the goal's blocks, every block may move."""
    blocks = [
        BlockSpec(0, "red", "cube", (0.0, 0.1, Z)),
        BlockSpec(1, "red", "cube", (0.0, 0.1, 3 * Z)),
        BlockSpec(2, "red", "cube", (0.15, -0.1, 3 * Z)),
        BlockSpec(3, "red", "cube", (-0.2, -0.2, Z)),
        BlockSpec(4, "blue", "dice", (0.25, 0.25, Z)),
        BlockSpec(5, "green", "cube", (0.15, -0.1, Z)),
    ]
    known = problems(concepts, blocks, goal_of(concepts, "tower(2, filter('red', 'cube'))"))[0]
    return dataclasses.replace(
        known,
        goal=frozenset({Relation(TOP, 1, 0), Relation(RIGHT, 3, 2)}),
        targets={},
        pins=pins,
        goal_objects=frozenset({0, 1, 2, 3}),
        movable=frozenset({0, 1, 2, 3, 5}),
        clear_cells=np.zeros((0, 3)),
    )


def _parked(s: Expander, node: Node) -> set[int]:
    return {k.step.object_id for k in s.successors(node) if k.step.kind == "place-random"}


def test_a_settled_block_is_not_parked(concepts):
    s = Expander(_settling(concepts), "admissible", greedy_pruning=False)
    root = s.root()
    assert Relation(TOP, 1, 0) in root.rels and Relation(TOP, 2, 5) in root.rels
    memo: dict[int, bool] = {}
    # 1's relation holds and it stands on 0, whose relation holds: both settled; 2 and 3 miss
    # theirs, 5 is no goal block
    answers = {oid: s.settled(root, oid, memo) for oid in (1, 0, 2, 3, 5)}
    assert answers == {1: True, 0: True, 2: False, 3: False, 5: False}
    assert all(type(v) is bool for v in answers.values())
    # asked again with the same memo, in another order: the same answers
    assert {oid: s.settled(root, oid, memo) for oid in (5, 3, 2, 0, 1)} == answers
    # the clear blocks 1, 2 and 3: only the unsettled two are parked
    assert _parked(s, root) == {2, 3}


def test_a_block_off_its_pin_is_not_settled(concepts):
    # 1's pin elsewhere: it is not settled, though its relation holds
    away = (-0.2, 0.2, Z)
    s = Expander(_settling(concepts, pins=((1, away),)), "admissible", greedy_pruning=False)
    root = s.root()
    assert not s.settled(root, 1, {}) and s.settled(root, 0, {})
    assert _parked(s, root) == {1, 2, 3}
    # 3's pin elsewhere: 3 is not settled, 1 still is
    s = Expander(_settling(concepts, pins=((3, away),)), "admissible", greedy_pruning=False)
    root = s.root()
    assert s.settled(root, 1, {}) and not s.settled(root, 3, {})
    assert _parked(s, root) == {2, 3}


def test_a_pin_is_met_within_a_quarter_edge_on_every_axis(concepts):
    # block 0 pinned to (0, 0.1, e/2) with its x at 0: a quarter edge off in x exactly is met
    problem = _loose_row(concepts)
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    ((oid, at),) = problem.pins
    assert s.unmet_pins(root.pos) == [(oid, at)]
    pin = np.asarray(at, float)
    assert pin[0] == 0.0
    offsets = [((0.25 * E, 0.0, 0.0), True)]
    for axis in range(3):
        for off, met in ((0.2, True), (-0.2, True), (0.3, False), (-0.3, False)):
            d = np.zeros(3)
            d[axis] = off * E
            offsets.append((tuple(d), met))
    for d, met in offsets:
        node = _moved(s, root, oid, pin + np.asarray(d))
        assert (s.unmet_pins(node.pos) == []) == met, d


def test_a_block_clutters_a_cell_to_clear_when_less_than_half_an_edge_from_it(concepts):
    problem = dataclasses.replace(_loose_row(concepts), clear_cells=np.array([(0.0, -0.2, Z)]))
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    assert s.cluttered(root.pos) == set()
    for dx, inside in ((0.0, True), (0.4 * E, True), (-0.4 * E, True), (0.5 * E, False), (0.6 * E, False)):
        node = _moved(s, root, 1, (dx, -0.2, Z))
        assert (s.cluttered(node.pos) == {1}) == inside, dx
        assert s.h_missing(node.rels, node.pos) == s.h_missing(root.rels, root.pos) + inside

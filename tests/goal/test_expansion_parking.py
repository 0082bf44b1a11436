"""Where place-random puts a block (spg.goal.expansion.Expander.park_spot), on a hand-made pool of spots.

The first spot of the pool that keeps PARK_GAP edges (centre to centre, in xy) from every block
but the one that moves, and RESERVED_GAP edges from every goal cell; none when no spot does.
Distances exactly at a gap are built from the same float products the expansion computes, so
"at least" and "more than" give different spots.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.goal.expansion import PARK_GAP, RESERVED_GAP, Expander
from spg.goal.problem import Step
from tests.goal.conftest import E
from tests.goal.test_expansion_moves import _pinned_row

G = PARK_GAP * E  # the gap to other blocks
R = RESERVED_GAP * E  # the gap to the goal's cells
Z = E / 2
GOAL_CELLS = np.array([(0.0, 0.0, Z), (E, 0.0, Z), (2 * E, 0.0, Z)])
# red cubes 0, 1, 3 and the blue die 2 on the table, away from the goal cells
START = {0: (-G, 0.3, Z), 1: (-0.2, -0.25, Z), 3: (0.25, 0.25, Z)}
SPOTS = {
    "near the goal": (0.0, -1.4 * E, Z),  # 1.4 edges from the first goal cell
    "near 3": (0.25 - 1.2 * E, 0.25, Z),  # 1.2 edges from cube 3
    "at the gap from 0": (0.0, 0.3, Z),  # exactly PARK_GAP edges from cube 0
    "at the goal's gap": (0.0, -R, Z),  # exactly RESERVED_GAP edges from the first goal cell
    "far": (-0.25, 0.05, Z),
    "near the last cell": (2 * E, -1.4 * E, Z),  # 1.4 edges from the last goal cell
}


def _spot(concepts, names: list[str], block: int, reserved: np.ndarray = GOAL_CELLS) -> str | None:
    """The name of the spot park_spot picks for `block` from a pool of the named spots."""
    base = _pinned_row(concepts, START)
    problem = dataclasses.replace(
        base, park_pool=np.array([SPOTS[n] for n in names], float).reshape(-1, 3), reserved=reserved
    )
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    spot = s.park_spot(s.park_distances(root), s.index[block])
    if spot is None:
        return None
    (hit,) = [n for n in names if np.allclose(SPOTS[n], spot)]
    return hit


def test_a_parked_block_keeps_the_gap_from_every_other_block_and_the_goal(concepts):
    every = list(SPOTS)
    # cube 1 is far from every spot: the goal's cells rule out the first, cube 3 the second,
    # the third keeps exactly the gap from cube 0
    assert _spot(concepts, every, 1) == "at the gap from 0"
    # exactly the goal's gap is far enough too
    assert _spot(concepts, ["near the goal", "near 3", "at the goal's gap", "far"], 1) == "at the goal's gap"
    # a spot near the last goal cell is as reserved as one near the first
    assert _spot(concepts, ["near the last cell", "far"], 1) == "far"


def test_the_moving_block_itself_does_not_keep_a_spot_away(concepts):
    # cube 3 may park next to where it stands: it leaves that place
    assert _spot(concepts, list(SPOTS), 3) == "near 3"


def test_a_pool_of_one_spot_and_a_pool_with_none_free(concepts):
    assert _spot(concepts, ["far"], 1) == "far"
    assert _spot(concepts, ["near the goal", "near 3"], 1) is None
    assert _spot(concepts, [], 1) is None


def test_with_no_goal_cells_reserved_a_spot_by_them_is_free(concepts):
    assert _spot(concepts, ["near the goal", "far"], 1, reserved=np.zeros((0, 3))) == "near the goal"


def _parked(s: Expander, node) -> set[int]:
    return {k.step.object_id for k in s.successors(node) if k.step.kind == "place-random"}


def test_a_block_with_no_free_spot_does_not_keep_the_others_from_parking(concepts):
    # fully relational (every block may park), one spot in the pool, next to cube 3: 0 and 1 find
    # no spot there, 3 does
    base = _pinned_row(concepts, START)
    problem = dataclasses.replace(
        base, targets={}, park_pool=np.array([SPOTS["near 3"]]), reserved=GOAL_CELLS
    )
    s = Expander(problem, "admissible", greedy_pruning=False)
    assert s.movable == sorted(s.index[i] for i in (0, 1, 3))
    assert _parked(s, s.root()) == {3}


def test_with_known_cells_a_block_out_of_the_way_is_not_parked(concepts):
    # the pinned row's cubes lie away from its cells: none is parked, each may be once in the way
    base = _pinned_row(concepts, START)
    s = Expander(dataclasses.replace(base, reserved=GOAL_CELLS), "admissible", greedy_pruning=False)
    root = s.root()
    assert _parked(s, root) == set()
    in_the_way = s.child(
        root, s.index[1], np.asarray(base.targets[3]), Step(1, START[1], base.targets[3], "move")
    )
    assert _parked(s, in_the_way) == {1}

"""The goal search's decisions, each shown a case where getting it wrong changes the answer.

- the admissible heuristic never exceeds the cost to go along a shortest (breadth-first) plan,
  and equals it one move from the goal: an inflated heuristic (h + 1, 2 h) breaks that;
- greedy pruning drops exactly the moves that do not lower the missing count, and only moves;
- will-not-be-floating: a move that would float a block is never planned, even when it is the
  shortest way to the goal's relations;
- the expansion budget is exact, and the search's refusals say why.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec
from spg.goal import GoalConfig, make_grounding
from spg.goal.expansion import Expander, Node
from spg.goal.planner import search_problems
from spg.goal.problem import Problem
from spg.goal.scenarios import faulty_tower
from spg.goal.search import breadth_first, search
from tests.goal.conftest import E, goal_of
from tests.goal.test_optimality import _cases


def problems(concepts, blocks, goal) -> list[Problem]:
    g = make_grounding("analytic", GoalConfig().world)
    return [p for _placement, p in search_problems(blocks, goal, GoalConfig(), g)]


def faulty(concepts) -> Problem:
    sc = faulty_tower()
    return problems(concepts, sc.blocks, goal_of(concepts, sc.call, sc.anchor))[0]


def path_of(problem: Problem) -> list[Node]:
    """The nodes of a shortest plan (breadth-first), root first, replayed on an Expander."""
    found = breadth_first(problem, max_depth=7)
    assert found is not None
    s = Expander(problem, "admissible", greedy_pruning=False)
    nodes = [s.root()]
    for step in found.steps:
        kids = [k for k in s.successors(nodes[-1]) if k.step == step]
        assert kids, step
        nodes.append(kids[0])
    return nodes


def test_admissible_heuristic_never_exceeds_the_cost_to_go(concepts):
    tight = 0
    for _name, blocks, goal in _cases(concepts):
        for problem in problems(concepts, blocks, goal):
            s = Expander(problem, "admissible", greedy_pruning=False)
            nodes = path_of(problem)
            for k, node in enumerate(nodes):
                to_go = len(nodes) - 1 - k
                h = s.h_fn(node.rels, node.pos)
                assert h <= to_go, (_name, k, h, to_go)
                assert (h == 0) == (to_go == 0), (_name, k)
                tight += h == to_go
            # one move from the goal the bound is exact (one missing relation, pin or clutter)
            assert s.h_fn(nodes[-2].rels, nodes[-2].pos) == 1
    assert tight > 20


def test_heuristics_count_what_is_missing(concepts):
    problem = faulty(concepts)
    s = Expander(problem, "missing-relations", greedy_pruning=True)
    root = s.root()
    missing = problem.goal - root.rels
    assert s.h_missing(root.rels, root.pos) == len(missing) + len(s.unmet_pins(root.pos)) + len(
        s.cluttered(root.pos)
    )
    # a maximal matching of the missing relations: no two counted relations share a block
    assert 1 <= s.h_matching(root.rels, root.pos) <= s.h_missing(root.rels, root.pos)
    assert s.h_fn == s.h_missing
    admissible = Expander(problem, "admissible", True)
    assert (
        admissible.h_fn(root.rels, root.pos)
        == s.h_matching(root.rels, root.pos)
        < s.h_fn(root.rels, root.pos)
    )
    done = path_of(problem)[-1]
    assert s.h_missing(done.rels, done.pos) == 0 == s.h_matching(done.rels, done.pos)


def test_greedy_pruning_drops_exactly_the_moves_that_do_not_help(concepts):
    # fully relational (no known cells): there a move(rel, a, b) may create one goal relation and
    # break another; with known cells every proposed move helps and pruning drops nothing
    kept_equal = dropped = 0
    for _name, blocks, goal in list(_cases(concepts))[:5]:
        for known in problems(concepts, blocks, goal):
            problem = dataclasses.replace(known, targets={})
            free = Expander(problem, "missing-relations", greedy_pruning=False)
            pruned = Expander(problem, "missing-relations", greedy_pruning=True)
            for node in path_of(problem)[:-1]:
                h_now = free.h_missing(node.rels, node.pos)
                all_kids = free.successors(node)
                some = {(k.step, k.key) for k in pruned.successors(node)}
                for kid in all_kids:
                    helps = free.h_missing(kid.rels, kid.pos) < h_now
                    expected = kid.step.kind != "move" or helps
                    assert ((kid.step, kid.key) in some) == expected, (_name, kid.step)
                    dropped += not expected
                    kept_equal += kid.step.kind != "move" and not helps
                assert some <= {(k.step, k.key) for k in all_kids}
    assert dropped > 0 and kept_equal > 0


def floats(problem: Problem, steps) -> list[int]:
    """Ids of the blocks the steps put in the air (above the table with no block right below)."""
    pos = {oid: np.asarray(p, float) for oid, p in zip(problem.ids, problem.positions)}
    out = []
    for st in steps:
        t = np.asarray(st.target, float)
        below = t - np.array([0.0, 0.0, problem.edge])
        held = abs(t[2] - problem.edge / 2) < 0.25 * problem.edge or any(
            oid != st.object_id and np.max(np.abs(p - below)) < 0.25 * problem.edge for oid, p in pos.items()
        )
        if not held:
            out.append(st.object_id)
        pos[st.object_id] = t
    return out


def test_a_move_that_would_float_a_block_is_never_planned(concepts):
    # row(2) of red cubes: one red cube lies on a blue die, the other on the table. Relationally
    # the one-move plan "put the table cube to the right of the raised one" would float it at
    # the second level; the plan must bring the raised cube down instead.
    blocks = [
        BlockSpec(0, "blue", "dice", (0.0, 0.0, E / 2)),
        BlockSpec(1, "red", "cube", (0.0, 0.0, 1.5 * E)),
        BlockSpec(2, "red", "cube", (0.2, 0.1, E / 2)),
    ]
    tried = 0
    for known in problems(concepts, blocks, goal_of(concepts, "row(2, filter('red', 'cube'))")):
        for problem in (known, dataclasses.replace(known, targets={})):
            for heuristic, prune in (("admissible", False), ("missing-relations", True)):
                steps = search(problem, heuristic, greedy_pruning=prune).steps
                assert steps and floats(problem, steps) == [], steps
                tried += 1
            found = breadth_first(problem, max_depth=3)
            assert found is not None and floats(problem, found.steps) == []
            # every successor of the start stands on something
            s = Expander(problem, "admissible", greedy_pruning=False)
            assert all(floats(problem, [k.step]) == [] for k in s.successors(s.root()))
    assert tried >= 6


def test_supported_asks_the_table_or_the_block_below(concepts):
    problem = faulty(concepts)
    s = Expander(problem, "admissible", greedy_pruning=False)
    root = s.root()
    spare = s.index[3]  # the red cube lying alone on the table
    on_table = np.array([0.3, -0.2, E / 2])
    assert s.supported(s.child(root, spare, on_table, _step(3)), spare, on_table)
    in_air = np.array([0.3, -0.2, 1.5 * E])
    assert not s.supported(s.child(root, spare, in_air, _step(3)), spare, in_air)
    top = root.pos[s.index[2]] + np.array([0.0, 0.0, E])  # on the tower's top block
    assert s.supported(s.child(root, spare, top, _step(3)), spare, top)
    beside = root.pos[s.index[2]] + np.array([E, 0.0, 0.0])  # next to it, two levels up
    assert not s.supported(s.child(root, spare, beside, _step(3)), spare, beside)
    off_table = np.array([5.0, 5.0, E / 2])  # at table height but past the table's edge
    assert not s.supported(s.child(root, spare, off_table, _step(3)), spare, off_table)


def _step(oid: int):
    from spg.goal.problem import Step

    return Step(oid, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), "place-random")


def test_the_expansion_budget_is_exact(concepts):
    problem = faulty(concepts)
    needed = search(problem, "admissible", greedy_pruning=False).expansions
    assert needed >= 2
    assert search(problem, "admissible", greedy_pruning=False, max_expansions=needed).expansions == needed
    with pytest.raises(CannotBeDoneError) as err:
        search(problem, "admissible", greedy_pruning=False, max_expansions=needed - 1)
    assert str(err.value) == f"no plan: the search budget ran out after {needed} expansions"


def test_an_unknown_heuristic_is_refused(concepts):
    with pytest.raises(
        ValueError, match=r"unknown heuristic 'greedy' \(expected one of: missing-relations, admissible\)"
    ):
        search(faulty(concepts), "greedy")


def test_breadth_first_limits(concepts):
    problem = faulty(concepts)
    best = breadth_first(problem)
    assert best is not None and len(best.steps) == 4
    assert breadth_first(problem, max_depth=3) is None
    assert breadth_first(problem, max_depth=4) is not None
    assert breadth_first(problem, max_nodes=1) is None
    assert best.expansions > 1
    assert breadth_first(problem, max_nodes=best.expansions) is not None


def test_a_goal_already_met_needs_no_move(concepts):
    blocks = [BlockSpec(i, "red", "cube", (0.0, 0.0, (i + 0.5) * E)) for i in range(3)]
    goal = goal_of(concepts, "tower(3, filter('red', 'cube'))", (0.0, 0.0, E / 2))
    for problem in problems(concepts, blocks, goal):
        assert search(problem).steps == () and search(problem).expansions == 0
        found = breadth_first(problem)
        assert found is not None and found.steps == ()

"""The A* loop's bookkeeping, each decision shown a case where getting it wrong changes the answer.

- the default search is the paper's: heuristic "missing-relations" with greedy pruning;
- no state is expanded twice (a state reached again at no lower cost is not queued again);
- fully relational problems (no known cells, many more states) are solved optimally by A* with
  the admissible heuristic and no pruning: its plan is as short as breadth-first search's;
- a goal no reachable state meets is refused as such, not as a spent budget.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec
from spg.goal.expansion import Expander
from spg.goal.problem import Problem
from spg.goal.search import breadth_first, search
from tests.goal.conftest import E, goal_of
from tests.goal.test_optimality import _cases
from tests.goal.test_search_decisions import faulty, problems


def relational(problem: Problem) -> Problem:
    return dataclasses.replace(problem, targets={})


def test_the_default_search_is_the_papers_pruned_one(concepts):
    problem = relational(faulty(concepts))
    default = search(problem)
    pruned = search(problem, "missing-relations", greedy_pruning=True)
    free = search(problem, "missing-relations", greedy_pruning=False)
    assert default == pruned
    # pruning drops moves, so the pruned search expands fewer nodes here
    assert pruned.expansions < free.expansions
    assert len(pruned.steps) == len(free.steps) == 4


def test_no_state_is_expanded_twice(concepts, monkeypatch):
    expanded: list[bytes] = []
    original = Expander.successors

    def recording(self, node):
        expanded.append(node.key)
        return original(self, node)

    monkeypatch.setattr(Expander, "successors", recording)
    runs = 0
    for _name, blocks, goal in list(_cases(concepts))[:4]:
        for known in problems(concepts, blocks, goal):
            for problem in (known, relational(known)):
                for heuristic, prune in (("admissible", False), ("missing-relations", True)):
                    expanded.clear()
                    found = search(problem, heuristic, greedy_pruning=prune)
                    assert len(expanded) == found.expansions
                    assert len(set(expanded)) == len(expanded), (_name, heuristic)
                    runs += 1
                # breadth-first search too, and it counts what it expands
                expanded.clear()
                found = breadth_first(problem, max_depth=5)
                assert found is not None and len(expanded) == found.expansions > 0
                assert len(set(expanded)) == len(expanded), _name
    assert runs >= 20
    expanded.clear()
    met = dataclasses.replace(faulty(concepts), goal=frozenset(), pins=(), clear_cells=np.zeros((0, 3)))
    found = breadth_first(met)
    assert found is not None and found.steps == () and found.expansions == 0 and expanded == []


def _relational_cases(concepts):
    for name, blocks, goal in _cases(concepts):
        for known in problems(concepts, blocks, goal)[:2]:
            yield name, relational(known)


def test_relational_plans_are_as_short_as_breadth_first(concepts):
    # and the heuristic guides: A* expands no more nodes than breadth-first search, which expands
    # every state closer than the goal (f = g - h instead of g + h would expand them all too)
    lengths, guided, blind = [], 0, 0
    for name, problem in _relational_cases(concepts):
        best = breadth_first(problem, max_depth=5)
        assert best is not None, name
        optimal = search(problem, "admissible", greedy_pruning=False)
        assert len(optimal.steps) == len(best.steps), name
        assert optimal.expansions <= best.expansions, name
        lengths.append(len(best.steps))
        guided, blind = guided + optimal.expansions, blind + best.expansions
    assert max(lengths) >= 4 and len(lengths) >= 10
    assert guided < blind


def test_a_goal_no_reachable_state_meets_is_refused_as_such(concepts):
    # nothing may move: the start is the only reachable state and it does not meet the goal
    problem = dataclasses.replace(faulty(concepts), movable=frozenset())
    for budget in (1, 20_000):
        with pytest.raises(CannotBeDoneError) as err:
            search(problem, "admissible", greedy_pruning=False, max_expansions=budget)
        assert str(err.value) == "no plan: no reachable state meets the goal after 1 expansions"
    assert breadth_first(problem) is None


def test_breadth_first_looks_six_moves_deep_by_default(concepts):
    # a tower of 4 red cubes where green, red, red stand: three blocks off, four on: 7 moves
    blocks = [
        BlockSpec(i, c, "cube", (0.0, 0.0, (i + 0.5) * E)) for i, c in enumerate(["green", "red", "red"])
    ]
    blocks += [BlockSpec(3 + k, "red", "cube", (0.15 + 0.08 * k, 0.12, E / 2)) for k in range(2)]
    (problem,) = problems(
        concepts, blocks, goal_of(concepts, "tower(4, filter('red', 'cube'))", (0.0, 0.0, E / 2))
    )
    assert breadth_first(problem) is None
    found = breadth_first(problem, max_depth=7)
    assert found is not None and len(found.steps) == 7
    assert len(search(problem, "admissible", greedy_pruning=False).steps) == 7

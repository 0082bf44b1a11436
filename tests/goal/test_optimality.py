"""Plan lengths against exhaustive breadth-first search on small cases.

The default planner (the paper's heuristic with greedy pruning) must be within one move of the
optimum; A* with the admissible heuristic and no pruning must equal it (the claim proved in
spg/goal/search.py and docs/goal.md).
"""

import numpy as np
import pytest

from spg.core.types import BlockSpec
from spg.goal import GoalConfig, make_grounding, plan_to_goal
from spg.goal.planner import borrowed_blocks, search_problems, structures_of
from spg.goal.scenarios import faulty_tower
from spg.goal.search import breadth_first, search
from tests.goal.conftest import E, goal_of

OPTIMAL = GoalConfig(heuristic="admissible", greedy_pruning=False)


def _optimum(blocks, goal, config=GoalConfig()):
    """The planner's objective minimised by breadth-first search over every candidate placement:
    fewest blocks taken from other structures, then fewest moves. Returns the number of moves."""
    g = make_grounding("analytic", config.world)
    structures = structures_of(blocks, config)
    scores = []
    for placement, problem in search_problems(blocks, goal, config, g):
        found = breadth_first(problem, max_depth=7)
        if found is not None:
            moved = {st.object_id for st in found.steps}
            scores.append((len(borrowed_blocks(placement, moved, structures)), len(found.steps)))
            assert len(search(problem, "admissible", greedy_pruning=False).steps) == len(found.steps)
    assert scores, "no plan within the depth limit"
    return min(scores)[1]


def _random_stack(seed: int):
    """A stack of 2-4 red/green cubes at the origin, 1-2 spare red cubes, a distractor."""
    rng = np.random.default_rng(seed)
    height = int(rng.integers(2, 5))
    colors = rng.choice(["red", "green"], size=height, p=[0.6, 0.4])
    blocks = [BlockSpec(i, str(c), "cube", (0.0, 0.0, (i + 0.5) * E)) for i, c in enumerate(colors)]
    for k in range(int(rng.integers(1, 3))):
        yaw = 0.0 if rng.random() < 0.5 else float(rng.uniform(-0.6, 0.6))
        blocks.append(BlockSpec(height + k, "red", "cube", (0.15 + 0.1 * k, 0.1, E / 2), yaw))
    blocks.append(BlockSpec(len(blocks), "blue", "dice", (-0.15, 0.1, E / 2), 0.3))
    return blocks


def _cases(concepts):
    sc = faulty_tower()
    yield "faulty tower, anchored", sc.blocks, goal_of(concepts, sc.call, sc.anchor)
    yield "faulty tower, relational", sc.blocks, goal_of(concepts, sc.call)
    pyramid = [
        BlockSpec(i, c, "cube", ((i - 1) * E, 0.0, E / 2)) for i, c in enumerate(["red", "green", "red"])
    ]
    pyramid += [
        BlockSpec(3, "red", "cube", (0.0, 0.0, 1.5 * E)),
        BlockSpec(4, "red", "cube", (0.2, 0.2, E / 2)),
    ]
    yield "pyramid(2), wrong middle", pyramid, goal_of(concepts, "pyramid(2, filter('red', 'cube'))")
    row = [BlockSpec(0, "red", "cube", (0.0, 0.0, E / 2)), BlockSpec(1, "yellow", "lego", (E, 0.0, E / 2))]
    row += [
        BlockSpec(2, "red", "cube", (E, 0.0, 1.5 * E)),
        BlockSpec(3, "red", "cube", (-0.2, 0.2, E / 2), 0.5),
    ]
    yield "row(3) through a stack", row, goal_of(concepts, "row(3, filter('red', 'cube'))", (0.0, 0.0, E / 2))
    for seed in range(6):
        blocks = _random_stack(seed)
        n_red = sum(b.color == "red" for b in blocks)
        anchor = (0.0, 0.0, E / 2) if seed % 2 == 0 else None
        yield (
            f"random stack {seed}",
            blocks,
            goal_of(concepts, f"tower({min(3, n_red)}, filter('red', 'cube'))", anchor),
        )


def test_plans_are_within_one_move_of_the_optimum(concepts):
    gaps = {}
    for name, blocks, goal in _cases(concepts):
        best = _optimum(blocks, goal)
        default = len(plan_to_goal(blocks, goal).moves)
        optimal = len(plan_to_goal(blocks, goal, OPTIMAL).moves)
        assert optimal == best, name
        assert best <= default <= best + 1, name
        gaps[name] = default - best
    assert len(gaps) == 10


@pytest.mark.parametrize("anchored", [True, False])
def test_exhaustive_search_finds_the_repair(concepts, anchored):
    sc = faulty_tower()
    goal = goal_of(concepts, sc.call, sc.anchor if anchored else None)
    # Relational too: building elsewhere would take blocks of the faulty tower, which is repaired instead.
    assert _optimum(sc.blocks, goal) == 4

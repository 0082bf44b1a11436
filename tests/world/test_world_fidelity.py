"""Simulator fidelity: tall and wide structures stand as real ones would (PhysicsConfig defaults).

A tower of 15 identical cubes used to sway apart while blocks landed on it; two solver sub-steps
per time step keep a tower of 20 of every block type standing, and a boundary of 10.
"""

from __future__ import annotations

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.ground.demonstration import TaskSpec
from spg.lang import Interpreter, parse_call
from spg.world.scenes import choose_start, distractor_kinds, scatter_blocks
from spg.world.sim_builder import SimBuilder
from spg.world.tabletop import PhysicsConfig, TabletopEnv
from tests.world.test_world_structures import assert_structure, expected_cells

CONCEPTS = paper_concepts()


def build_and_check(env: TabletopEnv, concept: str, n: int, shape: str, seed: int) -> None:
    """concept(n) of `shape` blocks built physically: every placement stands, and still after 1 s more."""
    cfg, e = env.config, env.config.edge
    rng = np.random.default_rng(seed)
    cells = expected_cells(concept, n)
    start = choose_start(rng, cfg, cells)
    keep_out = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in cells]
    kinds = [("red", shape)] * len(cells) + distractor_kinds(rng, 3, ("red", shape))
    env.reset(seed, scatter_blocks(rng, cfg, [kinds[i] for i in rng.permutation(len(kinds))], keep_out))
    call = parse_call(TaskSpec(concept, (n,), "red", shape).call_text(), CONCEPTS)
    trace = Interpreter(CONCEPTS, SimBuilder(env, start)).run(call)
    assert all(p.supported for p in trace.placements), [p.reason for p in trace.placements if not p.supported]
    assert env.stability_check(1.0) < 0.05 * e
    assert_structure(cells, {i: np.array(env.position(i)) for i in env.placed}, start, e)


@pytest.mark.parametrize("shape", ["cube", "lego", "dice"])
def test_tower_of_twenty_stands(env: TabletopEnv, shape: str) -> None:
    """tower(20) of each block type stands (it did not before sub-stepping: 13 was the limit)."""
    build_and_check(env, "tower", 20, shape, seed=7)


def test_boundary_of_ten_stands(env: TabletopEnv) -> None:
    """boundary(10): 40 blocks side by side on the table, none pushed out of its cell."""
    build_and_check(env, "boundary", 10, "cube", seed=3)


def test_without_sub_steps_a_tall_tower_falls() -> None:
    """The tuning matters: with one solver sub-step the same tower(20) does not stand."""
    with TabletopEnv(physics=PhysicsConfig(sub_steps=1)) as env, pytest.raises(AssertionError):
        build_and_check(env, "tower", 20, "cube", seed=7)

"""Every registered head mover (move_head) moves the head about one block edge the way it is told,
and a tower demonstration is planned with it.

A head mover registered in spg.plan.part_registry.HEAD_MOVERS (the neural one by
spg.neural.planner_modules, from the small pre-trained checkpoints) is run here without a test of its own.
"""

from __future__ import annotations

import numpy as np
import pytest

import spg.neural.planner_modules  # noqa: F401  (registers the neural parts)
from spg.core.types import Direction
from spg.plan import PlanConfig, plan_demonstration
from spg.plan.part_registry import HEAD_MOVERS, PartsContext
from spg.world.config import WorldConfig

E = WorldConfig().edge


@pytest.mark.parametrize("name", HEAD_MOVERS.names())
def test_every_head_mover_steps_and_plans(name, small_run, make_demo, library):
    mover = HEAD_MOVERS.get(name)(PartsContext(neural_dir=small_run[0]))
    head = (0.0, 0.1, E / 2)
    for d in (Direction.RIGHT, Direction.TOP):
        step = np.subtract(mover.move(head, d), head) / E
        want = np.array(d.unit, dtype=float)
        assert float(np.dot(step, want)) > 0.5 and np.linalg.norm(step - want) < 0.5
    lib, table = library("tower")
    result = plan_demonstration(
        make_demo("tower", 3, seed=2), lib, PlanConfig(head_mover=mover), macros=table
    )
    assert result.plans

"""Every registered primitive policy (pi) prunes the search of a tower demonstration to one
primitive per state, and the search still finds plans.

A policy registered in spg.plan.part_registry.POLICIES (the neural one by spg.neural.planner_modules,
from the small pre-trained checkpoints) is run here without a test of its own.
"""

from __future__ import annotations

import pytest

import spg.neural.planner_modules  # noqa: F401  (registers the neural parts)
from spg.core.movers import POLICY_ACTIONS
from spg.plan import PlanConfig, plan_demonstration
from spg.plan.part_registry import POLICIES, PartsContext


@pytest.mark.parametrize("name", POLICIES.names())
def test_every_policy_prunes_a_search(name, small_run, make_demo, library):
    policy = POLICIES.get(name)(PartsContext(neural_dir=small_run[0]))
    seen = []

    class Spy:
        """The policy, recording what it proposes."""

        name = policy.name

        def propose(self, head_box, next_box):
            action = policy.propose(head_box, next_box)
            seen.append(action)
            return action

    lib, table = library("tower")
    result = plan_demonstration(make_demo("tower", 3, seed=2), lib, PlanConfig(policy=Spy()), macros=table)
    assert result.plans and seen and all(a in POLICY_ACTIONS for a in seen)

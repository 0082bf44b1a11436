"""Helpers: plan through the public API, execute in PyBullet, check the physical final scene."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.core.types import BlockSpec
from spg.goal import ExecutionReport, Goal, GoalConfig, GoalPlan, execute_plan, goal_from_call, plan_to_goal
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

E = WorldConfig().edge


@pytest.fixture(scope="session")
def concepts():
    return paper_concepts()


@pytest.fixture(scope="session")
def env():
    with TabletopEnv() as e:
        yield e


def goal_of(concepts, call: str, anchor=None) -> Goal:
    return goal_from_call(concepts, call, E, anchor)


def run(
    env: TabletopEnv, blocks, goal: Goal, config: GoalConfig = GoalConfig()
) -> tuple[GoalPlan, ExecutionReport]:
    """Plan, reset the simulator to the scene, execute every move."""
    plan = plan_to_goal(blocks, goal, config)
    env.reset(seed=0, blocks=blocks)
    report = execute_plan(env, plan, config)
    return plan, report


def assert_structure(report: ExecutionReport, goal: Goal, blocks, at=None) -> dict[int, int]:
    """The settled scene holds the goal: one block per slot, right attributes, right cells.

    Blocks are matched to slots by where they stand (the plan's assignment is not trusted).
    at: the world position of the head's start cell when the goal is anchored.
    Returns slot index -> object id.
    """
    assert report.error == "", report.error
    assert report.goal_satisfied, (report.missing, report.unmet_pins)
    pos = {o.id: np.array(o.pose.position) for o in report.final.objects}
    attrs = {b.id: (b.color, b.shape) for b in blocks}
    first = goal.slots[0]
    origins = (
        [np.array(at)]
        if at is not None
        else [p - np.array(first.cell) * E for oid, p in pos.items() if first.accepts(*attrs[oid])]
    )
    for origin in origins:
        found = {}
        for s in goal.slots:
            t = origin + np.array(s.cell) * E
            hit = [oid for oid, p in pos.items() if np.max(np.abs(p - t)) < 0.2 * E]
            if len(hit) == 1 and s.accepts(*attrs[hit[0]]):
                found[s.index] = hit[0]
        if len(found) == len(goal.slots):
            return found
    raise AssertionError("the goal structure does not stand in the final scene")


def unmoved(report: ExecutionReport, blocks, ids) -> None:
    """These blocks are where the scene had them (within 3 mm)."""
    start = {b.id: b.position for b in blocks}
    final = {o.id: o.pose.position for o in report.final.objects}
    for i in ids:
        assert math.dist(start[i], final[i]) < 0.003, f"block {i} moved"


def scattered(kinds, seed: int, first_id: int = 0, keep_out=()) -> tuple[BlockSpec, ...]:
    """Loose blocks of the given (color, shape) kinds at random free spots."""
    from spg.world.scenes import scatter_blocks

    return scatter_blocks(np.random.default_rng(seed), WorldConfig(), kinds, keep_out, first_id)

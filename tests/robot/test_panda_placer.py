"""The Panda builds in physics: it grasps with its fingers, stacks, aligns yaw; a failed grasp is named."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.demos.episode import layout_for, run_episode
from spg.lang import parse_call
from spg.robot.pick_place import PandaPlacer, RobotError
from spg.robot.registry import make_robot
from spg.robot.routes import yaw_of
from spg.world.bullet import import_pybullet
from spg.world.tabletop import TabletopEnv

CONCEPTS = paper_concepts()


def test_panda_stacks_a_tower_of_three() -> None:
    """tower(3) by the arm: every block picked first time, on its cell within 5 mm, yaw on the lattice."""
    bot = make_robot("panda")
    call = "tower(3, filter('blue', 'lego'))"
    layout = layout_for(CONCEPTS, parse_call(call, CONCEPTS), np.random.default_rng(4), region=bot.region)
    assert bot.region is not None and all(bot.region(b.position[0], b.position[1]) for b in layout.blocks)
    with TabletopEnv(placer=bot.placer) as env:
        result = run_episode(CONCEPTS, call, layout, env=env, seed=4)
        assert result.error == "" and result.all_supported
        placed = result.trace.placements
        assert len(placed) == 3 and [p.target[2] for p in placed] == pytest.approx([0.025, 0.075, 0.125])
        for p in placed:
            assert math.dist(p.final, p.target) < 0.005
            yaw, upright = yaw_of(env.pose(p.object_id).orientation)
            assert upright and abs((math.degrees(yaw) + 45) % 90 - 45) < 3.0
        assert isinstance(bot.placer, PandaPlacer)
        assert [r.grasp["ok"] and r.grasp["first_try"] for r in bot.placer.records] == [True] * 3
        assert all(r.duration_s > 1.0 for r in bot.placer.records)  # the arm really moved, in simulated time
        # held by friction alone: the only constraint in the world couples the two fingers
        pb = import_pybullet()
        assert pb.getNumConstraints(physicsClientId=env.client) == 1
        assert env.stability_check(0.5) < 0.002


def test_a_failed_grasp_is_retried_once_then_named() -> None:
    """A block with frictionless faces slips out of the fingers: retried once, then named."""
    bot = make_robot("panda")
    call = "tower(1, filter('red', 'cube'))"
    layout = layout_for(CONCEPTS, parse_call(call, CONCEPTS), np.random.default_rng(1), region=bot.region)
    with TabletopEnv(placer=bot.placer) as env:
        env.reset(1, layout.blocks)
        block = next(b.id for b in layout.blocks if (b.color, b.shape) == ("red", "cube"))
        pb = import_pybullet()
        pb.changeDynamics(env.body_of(block), -1, lateralFriction=0.0, physicsClientId=env.client)
        with pytest.raises(
            RobotError,
            match=rf"could not move block {block}: block {block} slipped .*; then block {block} slipped",
        ):
            env.place(block, layout.start)
    assert isinstance(bot.placer, PandaPlacer)
    (record,) = bot.placer.records
    assert record.grasp["ok"] is False and record.grasp["attempts"] == 2


def test_out_of_reach_is_refused_by_name() -> None:
    """A target beyond the arm's ring is an error naming the block, before anything moves."""
    bot = make_robot("panda")
    call = "tower(1, filter('red', 'cube'))"
    layout = layout_for(CONCEPTS, parse_call(call, CONCEPTS), np.random.default_rng(2), region=bot.region)
    with TabletopEnv(placer=bot.placer) as env:
        env.reset(2, layout.blocks)
        before = env.observe()
        with pytest.raises(RobotError, match=r"block 0 has its target at \(0\.850, 0\.000, 0\.025\), out of"):
            env.place(0, (0.85, 0.0, 0.025))
        assert env.observe() == before

"""Every registered robot builds a tower of two in physics: each block on its cell, within reach.

A robot registered in spg.robot.registry.ROBOTS is run here without a test of its own.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.demos.episode import layout_for, run_episode
from spg.lang import parse_call
from spg.robot.registry import ROBOTS, make_robot
from spg.world.tabletop import TabletopEnv

CONCEPTS = paper_concepts()
CALL = "tower(2, filter('red', 'cube'))"


@pytest.mark.parametrize("name", ROBOTS.names())
def test_every_robot_builds_a_small_tower(name: str) -> None:
    frames: list[int] = []
    bot = make_robot(name, on_frame=lambda env: frames.append(1))
    assert bot.name == name
    layout = layout_for(CONCEPTS, parse_call(CALL, CONCEPTS), np.random.default_rng(4), region=bot.region)
    if bot.region is not None:
        assert all(bot.region(b.position[0], b.position[1]) for b in layout.blocks)
    with TabletopEnv(placer=bot.placer) as env:
        result = run_episode(CONCEPTS, CALL, layout, env=env, seed=4)
    assert result.error == "" and result.all_supported
    placed = result.trace.placements
    assert len(placed) == 2 and all(math.dist(p.final, p.target) < 0.005 for p in placed)
    assert frames  # the frame hook saw the build (a video can be made of it)

"""The arm's decisions that need no grasp: reach, release opening, rising, frames, its own bodies.

tests/robot/test_panda_placer.py builds with the arm in physics (a tower, a slipping block, a
grasp on air); these pin the checks and small computations those runs pass through, each on a
case that tells a right one from a wrong one, and one placement's record in full.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.core.types import BlockSpec
from spg.robot.collision import HELD_SHRINK, Grip
from spg.robot.config import RobotConfig
from spg.robot.pick_place import PandaPlacer, RobotError
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

E = WorldConfig().edge


@pytest.fixture(scope="module")
def env():
    with TabletopEnv() as e:
        yield e


@pytest.mark.parametrize(
    "where, ok",
    [
        ((0.5, 0.0, 0.025), True),
        ((0.0, -0.5, 0.025), True),
        ((0.735, 0.0, 0.025), True),  # inside the ring without its layout margin (0.74 - 0.03)
        ((0.285, 0.0, 0.025), True),
        ((0.75, 0.0, 0.025), False),
        ((0.26, 0.0, 0.025), False),
        ((0.0, 0.5, 0.025), False),  # behind the base: the blind wedge
        ((0.5, 0.0, 0.6), True),  # grasp point 0.603 m high
        ((0.5, 0.0, 0.617), True),  # 0.620 m exactly: the highest grasp
        ((0.5, 0.0, 0.62), False),  # 0.623 m: above the highest grasp
    ],
)
def test_reach_is_the_ring_and_the_highest_grasp(env, where, ok):
    problem = PandaPlacer()._reach_problem(env, 3, where, "lies")
    assert (problem == "") == ok, problem


def test_an_unreachable_block_is_named_with_where_and_why(env):
    problem = PandaPlacer()._reach_problem(env, 3, (0.8, -0.1, 0.025), "has its target")
    assert problem == (
        "block 3 has its target at (0.800, -0.100, 0.025), out of the arm's reach (0.27-0.74 m from its "
        "base, not behind it, grasp points up to 0.62 m high)"
    )
    tall = RobotConfig(max_hand_height=0.7)
    assert PandaPlacer(tall)._reach_problem(env, 3, (0.5, 0.0, 0.62), "lies") == ""


def test_release_opening_is_five_mm_clear_of_the_block_as_it_is_held():
    wide = PandaPlacer(RobotConfig(finger_open=0.04))
    square = HELD_SHRINK * E + 0.005
    assert wide._release_open(E, Grip(0.0)) == pytest.approx(square)
    turned = HELD_SHRINK * E * (math.cos(0.1) + math.sin(0.1)) + 0.005
    for rel in (0.1, 0.1 + math.pi / 2, -0.1, 0.1 - math.pi):
        assert wide._release_open(E, Grip(rel)) == pytest.approx(turned), rel
    diagonal = HELD_SHRINK * E * math.sqrt(2) + 0.005
    assert wide._release_open(E, Grip(math.pi / 4)) == pytest.approx(diagonal)
    narrow = PandaPlacer(RobotConfig(finger_open=0.035))  # no wider than the fingers open
    assert narrow._release_open(E, Grip(math.pi / 4)) == 0.035 < diagonal
    assert PandaPlacer()._release_open(E, Grip(0.0)) == pytest.approx(min(0.03, square))
    assert PandaPlacer(RobotConfig(finger_open=0.02))._release_open(E, Grip(0.0)) == 0.02


def test_rising_goes_straight_up_unless_already_high_enough():
    placer = PandaPlacer(RobotConfig(hand_speed=0.5))
    assert placer._rise(np.array([0.1, 0.2, 0.3]), 0.4, 0.3) == []
    assert placer._rise(np.array([0.1, 0.2, 0.35]), 0.4, 0.3) == []
    route = placer._rise(np.array([0.1, 0.2, 0.1]), 0.4, 0.3)
    assert len(route) == 5  # every 4 cm
    assert all(p[:2] == (0.1, 0.2) and yaw == 0.4 and speed == 0.5 for p, yaw, speed in route)
    assert route[-1][0][2] == pytest.approx(0.3) and route[0][0][2] == pytest.approx(0.14)


def test_nothing_works_before_the_environment_is_reset_with_the_arm(env):
    placer = PandaPlacer()
    assert placer.own_bodies() == ()
    with pytest.raises(RuntimeError, match="^PandaPlacer used before the environment was reset with it$"):
        placer._arm_of(env)
    with pytest.raises(RuntimeError, match="^PandaPlacer used before the environment was reset with it$"):
        placer._check_of()


def test_frames_every_n_steps_and_the_other_blocks(env):
    frames: list[int] = []
    stepped: list[int] = []
    placer = PandaPlacer(on_frame=lambda e: frames.append(e.steps_simulated), frame_every=3)
    placer.on_step = lambda e: stepped.append(1)
    blocks = [BlockSpec(i, "red", "cube", (0.4 + 0.1 * i, 0.0, E / 2)) for i in range(3)]
    env.reset(0, blocks)
    start = env.steps_simulated
    for _ in range(7):
        placer._step(env)
    assert env.steps_simulated == start + 7 and placer._steps == 7
    assert frames == [start + 3, start + 6]
    assert placer._others(env, 1) == [env.body_of(0), env.body_of(2)]
    assert placer._others(env, -1) == [env.body_of(i) for i in range(3)]


def test_one_placement_and_its_record():
    """One block carried by the arm: the attach, the grasp's details and the time it took."""
    steps: list[int] = []
    placer = PandaPlacer(on_step=lambda e: steps.append(e.steps_simulated))
    blocks = [
        BlockSpec(0, "red", "cube", (0.45, -0.1, E / 2)),
        BlockSpec(1, "blue", "cube", (0.3, -0.35, E / 2)),
    ]
    target = (0.5, 0.1, E / 2)
    with TabletopEnv(placer=placer) as env:
        env.reset(0, blocks)
        (arm,) = placer.own_bodies()
        assert arm not in (env.body_of(0), env.body_of(1))
        assert env.step_hook is placer.on_step and placer.records == []
        start = env.steps_simulated
        env.place(0, target)
        assert math.dist(env.position(0), target) < 0.005
        assert math.dist(env.position(1), blocks[1].position) < 0.002  # the other block untouched
        (rec,) = placer.records
        assert (rec.object_id, rec.target) == (0, target)
        g = rec.grasp
        assert g["ok"] is True and g["attempts"] == 1 and g["first_try"] is True and "retried_after" not in g
        assert g["off_centre_mm"] == 0.0
        assert 0.8 * 1000 * E <= float(g["finger_opening_mm"]) <= 1000 * E + 1  # closed on the block
        assert all(int(c) > 0 for c in g["finger_contacts"])  # type: ignore[attr-defined]
        assert abs(float(g["turned_in_fingers_deg"])) < 5.0
        assert abs((float(g["yaw_deg"]) + 45) % 90 - 45) < 3.0
        assert rec.duration_s <= (env.steps_simulated - start) * env.config.time_step
        assert rec.duration_s > 1.0
        assert len(steps) >= env.steps_simulated - start  # every physics step reached the hook
        # reset again: the records are forgotten, the arm reloaded
        env.reset(1, blocks)
        assert placer.records == [] and placer.own_bodies() != ()


def test_a_block_lying_out_of_reach_is_named_before_anything_moves():
    placer = PandaPlacer()
    blocks = [BlockSpec(0, "red", "cube", (0.8, 0.0, E / 2))]
    with TabletopEnv(placer=placer) as env:
        env.reset(0, blocks)
        before = env.steps_simulated
        with pytest.raises(
            RobotError, match=r"^block 0 lies at \(0\.800, 0\.000, 0\.025\), out of the arm's reach"
        ):
            placer.carry(env, 0, (0.5, 0.0, E / 2))
        assert env.steps_simulated == before and placer.records == []
        env.reset(1, [BlockSpec(0, "red", "cube", (0.5, 0.0, E / 2))])
        with pytest.raises(
            RobotError, match=r"^block 0 has its target at \(0\.000, 0\.800, 0\.025\), out of the arm's"
        ):
            placer.carry(env, 0, (0.0, 0.8, E / 2))


def test_aim_is_used_once():
    placer = PandaPlacer()
    placer.aim((0.1, 0.2, 0.025), 0.3)
    assert placer._aim == ((0.1, 0.2, 0.025), 0.3)

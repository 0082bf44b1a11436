"""The agent's perceived state, decision by decision, on hand-made blocks and one tiny render.

`track` decides which detection a block is, whether it moved, whose words it keeps and which
ids newcomers take; `PerceivedBlock.color` which of the instruction's words a block is; `observe`
what the camera shows. The agent tests (tests/agent/test_agent_perception.py) reach them only
through whole episodes.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import torch

from spg.core.types import BlockSpec
from spg.perception.demos import SeenFrame
from spg.perception.detect import Detection
from spg.perception.grounding_net import Grounder, GrounderConfig
from spg.perception.scene_state import (
    SURE,
    PerceivedBlock,
    as_scene,
    blocks_of_frame,
    likeness,
    observe,
    track,
)
from spg.world.config import WorldConfig
from spg.world.geometry import Camera
from spg.world.placer import TeleportPlacer
from spg.world.tabletop import TabletopEnv

E = 0.05
COLORS = (("red", 0.2), ("blue", 0.7))
SHAPES = (("cube", 0.9), ("dice", 0.1))


def block(i: int, x: float, votes: int = 50, yaw: float = 0.0, colors=COLORS, named=frozenset()):
    return PerceivedBlock(i, (x, 0.0, E / 2), yaw, colors, SHAPES, votes, True, named)


# ----- the words a block is -----


def test_colour_is_the_surest_named_word_that_reaches_sure():
    p = (("red", 0.6), ("green", 0.8), ("blue", 0.95))
    assert block(0, 0.0, colors=p).color == "blue"  # nothing named: the most probable word
    assert block(0, 0.0, colors=p, named=frozenset({"red", "green"})).color == "green"
    assert block(0, 0.0, colors=p, named=frozenset({"red"})).color == "red"
    assert block(0, 0.0, colors=p, named=frozenset({"yellow"})).color == "blue"


def test_a_named_word_counts_from_exactly_sure():
    at = (("red", SURE), ("blue", 0.9))
    below = (("red", SURE - 1e-9), ("blue", 0.9))
    assert SURE == 0.5
    assert block(0, 0.0, colors=at, named=frozenset({"red"})).color == "red"
    assert block(0, 0.0, colors=below, named=frozenset({"red"})).color == "blue"


def test_shape_follows_the_same_rule():
    b = PerceivedBlock(0, (0.0, 0.0, E / 2), 0.0, COLORS, (("cube", 0.9), ("lego", 0.6)), 5)
    assert b.shape == "cube"
    assert dataclasses.replace(b, named=frozenset({"lego"})).shape == "lego"
    assert dataclasses.replace(b, named=frozenset({"lego", "cube"})).shape == "cube"
    low = PerceivedBlock(0, (0.0, 0.0, E / 2), 0.0, COLORS, (("cube", 0.9), ("lego", 0.3)), 5)
    assert dataclasses.replace(low, named=frozenset({"lego"})).shape == "cube"


def test_spec_json_and_attributes():
    b = PerceivedBlock(7, (0.1, 0.2, 0.025), 0.3, (("red", 0.123456), ("blue", 0.7)), SHAPES, 9)
    assert b.spec() == BlockSpec(7, "blue", "cube", (0.1, 0.2, 0.025), 0.3)
    assert b.attributes.colors == {"red": 0.123456, "blue": 0.7}
    assert b.attributes.shapes == {"cube": 0.9, "dice": 0.1}
    assert b.to_json() == {
        "id": 7,
        "position": [0.1, 0.2, 0.025],
        "yaw": 0.3,
        "color": "blue",
        "shape": "cube",
        "p_color": {"red": 0.1235, "blue": 0.7},
        "p_shape": {"cube": 0.9, "dice": 0.1},
    }


def test_likeness_is_the_product_of_the_two_dot_products():
    a = PerceivedBlock(0, (0, 0, 0), 0.0, (("red", 0.5), ("blue", 0.25)), (("cube", 0.5), ("dice", 1.0)), 1)
    b = PerceivedBlock(1, (0, 0, 0), 0.0, (("red", 0.5), ("blue", 1.0)), (("cube", 0.25), ("dice", 0.5)), 1)
    assert likeness(a, b) == pytest.approx((0.25 + 0.25) * (0.125 + 0.5))


# ----- from a grounded frame, and as a scene -----


def _grounder() -> Grounder:
    torch.manual_seed(0)
    return Grounder(GrounderConfig(colors=("red", "blue"), shapes=("cube",)))


def test_blocks_of_frame_number_round_and_carry_the_probabilities():
    from spg.core.types import Box

    box = Box(0.1, 0.1, 0.2, 0.2, 1.0)
    dets = (
        Detection((0.1234567, 0.2, 0.025), 0.1234567, box, 12, np.arange(12)),
        Detection((0.3, -0.1, 0.075), -0.2, box, 0, np.arange(0)),
    )
    frame = SeenFrame(
        dets, np.zeros((2, 5, 16, 16)), np.array([[0.9, 0.1], [0.5, 0.5]]), np.array([[0.8], [0.5]])
    )
    named = frozenset({"red"})
    a, b = blocks_of_frame(frame, _grounder(), first_id=3, named=named)
    assert (a.id, b.id) == (3, 4)
    assert a.position == (0.12346, 0.2, 0.025) and a.yaw == 0.12346
    assert a.p_color == (("red", 0.9), ("blue", 0.1)) and a.p_shape == (("cube", 0.8),)
    assert b.p_color == (("red", 0.5), ("blue", 0.5)) and (a.votes, b.votes) == (12, 0)
    assert a.seen and b.seen and a.named == b.named == named
    assert blocks_of_frame(frame, _grounder())[0].id == 0


def test_as_scene_projects_the_perceived_poses():
    world = WorldConfig()
    b = PerceivedBlock(4, (0.1, 0.05, 0.025), 0.4, COLORS, SHAPES, 9)
    (obj,) = as_scene([b], world.camera, E).objects
    q = (0.0, 0.0, math.sin(0.2), math.cos(0.2))
    assert (obj.id, obj.color, obj.shape) == (4, "blue", "cube")
    assert obj.pose.position == b.position and obj.pose.orientation == pytest.approx(q)
    assert obj.box == Camera(world.camera).box_of_block(b.position, E, q)
    assert obj.box != Camera(world.camera).box_of_block(b.position, E, (0.0, 0.0, 0.0, 1.0))


# ----- following the state -----


def test_a_block_that_stayed_keeps_its_pose_and_one_that_moved_takes_the_new():
    state = [block(0, 0.0, yaw=0.0), block(1, 4 * E, yaw=0.0)]
    seen = [block(9, 0.1 * E, yaw=0.05), block(8, 4 * E + 0.2 * E, yaw=0.07)]
    a, b = track(state, seen, E)
    assert (a.id, a.position, a.yaw, a.seen) == (0, (0.0, 0.0, E / 2), 0.0, True)
    assert (b.id, b.position, b.yaw, b.seen) == (1, seen[1].position, 0.07, True)


def test_a_block_is_expected_where_the_agent_put_it():
    state = [block(0, 0.0)]
    seen = [block(5, 3 * E)]
    (moved,) = track(state, seen, E, expected={0: (3 * E, 0.0, E / 2)})
    assert (moved.id, moved.position, moved.seen) == (0, seen[0].position, True)
    # not expected there: the block is unseen where it was, the detection a newcomer
    old, new = track(state, seen, E)
    assert (old.id, old.position, old.seen) == (0, (0.0, 0.0, E / 2), False)
    assert (new.id, new.position, new.seen) == (1, seen[0].position, True)


def test_matching_reaches_half_an_edge():
    state = [block(0, 0.0)]
    (near,) = track(state, [block(3, 0.49 * E)], E)
    assert near.id == 0 and near.seen and near.position == (0.49 * E, 0.0, E / 2)
    far = track(state, [block(3, 0.51 * E)], E)
    assert [(b.id, b.seen) for b in far] == [(0, False), (1, True)]


def test_matching_is_greedy_by_distance():
    # the detections' pixel counts (votes) say which one each block took
    state = [block(0, 0.0, votes=1), block(1, 0.3 * E, votes=1)]
    seen = [block(7, 0.42 * E, votes=70), block(6, 0.1 * E, votes=60)]
    a, b = track(state, seen, E)  # pairs by distance: 0-0.1 (0.1), 1-0.42 (0.12), 1-0.1, 0-0.42
    assert (a.votes, b.votes) == (60, 70) and a.seen and b.seen
    # one detection, two claimants: the nearer block takes it, the other is unseen
    c, d = track(state, [block(6, 0.2 * E, votes=60)], E)
    assert (c.seen, c.votes, d.seen, d.votes) == (False, 1, True, 60)
    d2, c2 = track(state[::-1], [block(6, 0.2 * E, votes=60)], E)
    assert (d2.id, d2.seen, c2.id, c2.seen) == (1, True, 0, False)


def test_greedy_matching_takes_the_closest_pair_first_not_the_first_block():
    state = [block(0, 0.0, votes=1), block(1, 0.3 * E, votes=1)]
    seen = [block(7, 0.28 * E, votes=70), block(6, -0.3 * E, votes=60)]
    a, b = track(state, seen, E)
    # block 1 takes the detection at 0.28 (0.02 off) though block 0 comes first and is 0.28 off
    assert (a.votes, b.votes) == (60, 70)
    assert a.position == (-0.3 * E, 0.0, E / 2) and b.position == (0.3 * E, 0.0, E / 2)


def test_stay_reaches_fifteen_hundredths_of_an_edge():
    state = [block(0, 0.0, yaw=0.0)]
    (kept,) = track(state, [block(1, 0.14 * E, yaw=0.1)], E)
    assert kept.position == (0.0, 0.0, E / 2) and kept.yaw == 0.0
    (moved,) = track(state, [block(1, 0.16 * E, yaw=0.1)], E)
    assert moved.position == (0.16 * E, 0.0, E / 2) and moved.yaw == 0.1


def test_the_view_with_more_pixels_describes_the_block():
    other = (("red", 0.9), ("blue", 0.1))
    state = [block(0, 0.0, votes=40, named=frozenset({"red"}))]
    (weaker,) = track(state, [block(1, 0.0, votes=30, colors=other)], E)
    assert weaker.p_color == COLORS and weaker.votes == 40 and weaker.named == frozenset({"red"})
    (equal,) = track(state, [block(1, 0.0, votes=40, colors=other)], E)
    assert equal.p_color == COLORS
    (better,) = track(state, [block(1, 0.0, votes=60, colors=other)], E)
    assert better.p_color == other and better.p_shape == SHAPES and better.votes == 60
    assert better.named == frozenset({"red"}) and better.id == 0


def test_newcomers_take_the_next_free_ids_in_detection_order():
    state = [block(2, 0.0), block(5, 3 * E)]
    seen = [block(0, 6 * E), block(1, 0.0), block(2, 8 * E)]
    out = track(state, seen, E)
    assert [(b.id, b.position[0]) for b in out] == [(2, 0.0), (5, 3 * E), (6, 6 * E), (7, 8 * E)]
    assert [b.seen for b in out] == [True, False, True, True]
    fresh = track([], [block(4, 0.0), block(9, E)], E)
    assert [b.id for b in fresh] == [0, 1]


# ----- what the camera shows -----


def test_observe_sees_every_block_once_with_ids_in_order():
    world = WorldConfig()
    e = world.edge
    specs = [
        BlockSpec(0, "red", "cube", (0.0, 0.0, e / 2)),
        BlockSpec(1, "blue", "cube", (0.15, 0.05, e / 2)),
        BlockSpec(2, "green", "cube", (-0.12, 0.08, e / 2)),
    ]
    grounder = _grounder()
    second = dataclasses.replace(world.camera, eye=(0.6, -1.2, 1.0))
    with TabletopEnv(world) as env:
        env.reset(0, specs)
        one = observe(env, grounder, named=frozenset({"red"}))
        two = observe(env, grounder, cameras=(world.camera, second))
    for seen in (one, two):
        assert [b.id for b in seen] == [0, 1, 2]
        nearest = [min(specs, key=lambda s: math.dist(b.position, s.position)) for b in seen]
        assert sorted(s.id for s in nearest) == [0, 1, 2]
        assert all(math.dist(b.position, s.position) < 0.1 * e for b, s in zip(seen, nearest))
    assert all(b.named == frozenset({"red"}) for b in one)
    assert all(b.named == frozenset() for b in two)


def test_matching_and_staying_bounds_are_strict():
    """Dyadic lengths (edge 0.5 m): a detection exactly half an edge away is not the block, one
    exactly STAY edges away moved."""
    e = 0.5
    at = PerceivedBlock(0, (0.0, 0.0, e / 2), 0.0, COLORS, SHAPES, 5)
    half = PerceivedBlock(3, (e / 2, 0.0, e / 2), 0.1, COLORS, SHAPES, 5)
    assert [(b.id, b.seen) for b in track([at], [half], e)] == [(0, False), (1, True)]
    stay = PerceivedBlock(3, (0.15 * e, 0.0, e / 2), 0.1, COLORS, SHAPES, 5)
    (moved,) = track([at], [stay], e)
    assert moved.position == stay.position and moved.yaw == 0.1


def test_json_rounds_the_shape_probabilities_too():
    b = PerceivedBlock(0, (0.0, 0.0, 0.025), 0.0, COLORS, (("cube", 0.123456), ("dice", 0.5)), 3)
    assert b.to_json()["p_shape"] == {"cube": 0.1235, "dice": 0.5}


class _ArmPlacer(TeleportPlacer):
    """A placer whose own body (here one of the scene's blocks, standing in for a robot arm) the
    camera must not see."""

    def __init__(self, own: int) -> None:
        super().__init__()
        self.own = own
        self.env: TabletopEnv | None = None

    def attach(self, env: TabletopEnv) -> None:
        super().attach(env)
        self.env = env

    def own_bodies(self) -> tuple[int, ...]:
        assert self.env is not None
        return (self.env.body_of(self.own),)


def test_observe_hides_the_placer_s_own_bodies_and_fuses_what_each_camera_sees():
    world = WorldConfig()
    e = world.edge
    # a tower of three in front of a lone block: the default camera (in front) cannot see it
    specs = [BlockSpec(i, "red", "cube", (0.0, 0.0, e * (i + 0.5))) for i in range(3)]
    specs += [
        BlockSpec(3, "blue", "cube", (0.0, 1.2 * e, e / 2)),
        BlockSpec(4, "green", "cube", (0.2, 0.0, e / 2)),
    ]
    back = dataclasses.replace(world.camera, eye=(0.0, 1.5, 1.35))
    grounder = _grounder()
    with TabletopEnv(world, placer=_ArmPlacer(own=4)) as env:
        env.reset(0, specs)
        front = observe(env, grounder)
        fused = observe(env, grounder, cameras=(world.camera, back))
        from_back = observe(env, grounder, cameras=(back,))

    def nearest(seen):
        return sorted(min(specs, key=lambda s: math.dist(b.position, s.position)).id for b in seen)

    assert nearest(front) == [0, 1, 2]  # block 4 is the placer's own, block 3 hidden
    assert nearest(fused) == [0, 1, 2, 3] and [b.id for b in fused] == [0, 1, 2, 3]
    assert 3 in nearest(from_back) and 4 not in nearest(from_back)

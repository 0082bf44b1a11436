"""The arm's route decisions: transit heights, grip offsets, the descent, the measured grip, attaching.

On the kinematic stand-in of tests/robot/fake_panda.py (no physics): each test builds a scene that
tells the right decision from a wrong one and reads the waypoints the placer planned.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import spg.robot.pick_place as pick_place
from spg.robot.collision import HELD_SHRINK, Grip
from spg.robot.config import RobotConfig
from spg.robot.routes import arc, hand_over, segment, yaw_choices
from tests.robot.fake_panda import Block, FakeTable, rig

C = RobotConfig()
E = 0.05
OFFSET = E / 2 - C.grasp_depth
TARGET = (0.5, 0.1, E / 2)
CLEAR = C.clearance + E - C.grasp_depth  # grasp point above a top so that a held block clears it by 4 cm
K = 3  # the running maximum's reach, waypoints either side


def expected_heights(need: list[float]) -> list[float]:
    return [max(need[max(0, i - K) : i + K + 1]) for i in range(len(need))]


def transit(blocks, hand, end, floor_end, obj_id=0, config=C):
    placer, table, *_ = rig(blocks, config)
    return placer, table, placer._transit(table, obj_id, np.array(hand), end, 0.0, 0.0, floor_end)


def test_across_an_empty_table_the_hand_flies_low_and_ends_at_its_floor():
    placer, table, route = transit({0: Block(0.45, -0.1, E / 2)}, (0.45, -0.1, 0.3), (0.5, 0.1), 0.11)
    way = placer._arc((0.45, -0.1, 0.3), (0.5, 0.1, 0.3), 0.0, 0.0, C.hand_speed)
    assert [(p[:2], y, s) for p, y, s in route] == [
        (p[:2], y, s) for p, y, s in way
    ]  # the arc around the base
    n = len(way)
    assert n == 7
    need = [CLEAR] * n + [0.11]
    zs = expected_heights(need)[1:]
    zs[0] = max(zs[0], min(0.3, zs[0] + 0.05))  # the first waypoint comes down at most 5 cm
    assert [p[2] for p, _, _ in route] == pytest.approx(zs)
    assert [p[2] for p, _, _ in route] == pytest.approx([CLEAR + 0.05, CLEAR, CLEAR, 0.11, 0.11, 0.11, 0.11])


def test_a_hand_below_the_transit_height_rises_straight_up_first():
    placer, table, route = transit({0: Block(0.45, -0.1, E / 2)}, (0.45, -0.1, 0.028), (0.5, 0.1), 0.11)
    rise = [w for w in route if w[0][:2] == (0.45, -0.1)]
    assert [w[0][2] for w in rise] == pytest.approx([0.048, CLEAR])  # every 4 cm, no higher than needed
    assert all(y == 0.0 and s == C.hand_speed for _, y, s in rise)
    assert route[len(rise)][0][2] == pytest.approx(CLEAR)  # no dip below where it rose to
    _, _, mid = transit({0: Block(0.45, -0.1, E / 2)}, (0.45, -0.1, 0.1), (0.5, 0.1), 0.11)
    assert mid[0][0][:2] != (0.45, -0.1)  # 10 cm high is high enough: no rise
    assert mid[0][0][2] == pytest.approx(0.1)  # and the first waypoint keeps that height


def test_the_way_across_rises_over_a_tower_near_it_and_the_neighbouring_waypoints():
    tower = {i: Block(0.55, 0.0, E / 2 + (i - 1) * E) for i in (1, 2, 3)}  # top 0.15 m
    blocks = {0: Block(0.45, -0.3, E / 2), **tower}
    placer, table, route = transit(blocks, (0.45, -0.3, 0.3), (0.5, 0.2), 0.11)
    pts = [(0.45, -0.3)] + [p[:2] for p, _, _ in route]
    near = [math.hypot(x - 0.55, y) < 0.14 for x, y in pts]
    assert any(near) and not all(near)
    need = [3 * E + CLEAR if n else CLEAR for n in near]
    need[-1] = max(need[-1], 0.11)
    zs = expected_heights(need)[1:]
    zs[0] = max(zs[0], min(0.3, zs[0] + 0.05))
    assert [p[2] for p, _, _ in route] == pytest.approx(zs)
    assert max(zs[1:]) == pytest.approx(3 * E + CLEAR) and min(zs) < 3 * E + CLEAR


def test_the_carried_block_itself_does_not_raise_the_way_across():
    blocks = {0: Block(0.45, -0.1, 2.5 * E), 1: Block(0.2, -0.5, E / 2)}  # carried off a tower's top
    _, _, route = transit(blocks, (0.45, -0.1, 0.3), (0.5, 0.1), 0.11)
    assert route[1][0][2] == pytest.approx(CLEAR)
    far_tower = {0: Block(0.45, -0.1, E / 2), 1: Block(0.2, -0.6, 2.5 * E)}  # 0.5 m away: no matter
    _, _, route = transit(far_tower, (0.45, -0.1, 0.3), (0.5, 0.1), 0.11)
    assert route[1][0][2] == pytest.approx(CLEAR)


@pytest.mark.parametrize("base", [(0.0, 0.0), (0.1, -0.05)])
@pytest.mark.parametrize("z, raised", [(2.5 * E, True), (0.1, False), (E / 2, False)])
def test_a_tall_block_the_forearm_passes_over_raises_the_way_across(z, raised, base):
    """A block more than 10 cm high standing between the base and the hand (in its shadow: within
    12 cm of the line from the base, up to 35 cm before the hand) counts, though it is farther
    than 14 cm from every waypoint."""
    r, a, (bx, by) = 0.65, math.radians(40), base
    start = (bx + r * math.cos(-a), by + r * math.sin(-a), 0.3)
    end = (bx + r * math.cos(a), by + r * math.sin(a))
    qx, qy = 0.35, 0.05  # from the base
    blocks = {0: Block(start[0], start[1], E / 2), 1: Block(bx + qx, by + qy, z)}
    placer, table, route = transit(blocks, start, end, 0.0, config=RobotConfig(base=base))
    pts = [(x - bx, y - by) for x, y in [start[:2]] + [p[:2] for p, _, _ in route]]
    assert all(math.hypot(x - qx, y - qy) > 0.14 for x, y in pts)

    def shadowed(x: float, y: float) -> bool:
        d = math.hypot(x, y)
        ux, uy = x / d, y / d
        return abs(qx * uy - qy * ux) < 0.12 and d - 0.35 <= qx * ux + qy * uy < d

    shadow = [shadowed(x, y) for x, y in pts]
    assert any(shadow) and not all(shadow)
    need = [z + E / 2 + CLEAR if s and raised else CLEAR for s in shadow]
    zs = expected_heights(need)[1:]
    zs[0] = max(zs[0], min(0.3, zs[0] + 0.05))
    assert [p[2] for p, _, _ in route] == pytest.approx(zs)


def test_a_tower_beside_the_start_only_raises_the_first_waypoints():
    blocks = {0: Block(0.45, -0.3, E / 2), **{i: Block(0.45, -0.435, E / 2 + (i - 1) * E) for i in (1, 2, 3)}}
    _, _, route = transit(blocks, (0.45, -0.3, 0.05), (0.5, 0.2), 0.11)
    rise = [w for w in route if w[0][:2] == (0.45, -0.3)]
    assert rise[-1][0][2] == pytest.approx(3 * E + CLEAR)  # the hand rises above it where it starts
    way = route[len(rise) :]
    pts = [(0.45, -0.3)] + [p[:2] for p, _, _ in way]
    near = [math.hypot(x - 0.45, y + 0.435) < 0.14 for x, y in pts]
    assert near[0] and not any(near[1:])
    need = [3 * E + CLEAR if n else CLEAR for n in near]
    need[-1] = max(need[-1], 0.11)
    assert [p[2] for p, _, _ in way] == pytest.approx(expected_heights(need)[1:])


def test_a_tall_block_beyond_the_shadow_depth_or_beyond_the_hand_does_not_raise_the_way():
    r, a = 0.65, math.radians(40)
    start, end = (r * math.cos(-a), r * math.sin(-a), 0.3), (r * math.cos(a), r * math.sin(a))
    for x in (0.28, 0.8):  # nearer the base than 0.35 m before the hand; beyond the hand
        blocks = {0: Block(start[0], start[1], E / 2), 1: Block(x, 0.0, 2.5 * E)}
        _, _, route = transit(blocks, start, end, 0.0)
        assert [p[2] for p, _, _ in route][1:] == pytest.approx([CLEAR] * (len(route) - 1)), x


@pytest.mark.parametrize("m", [1, 4, 14, 18])
def test_a_block_beside_one_waypoint_raises_it_and_three_either_side(m):
    """The running maximum: the hand rises (from low) to the first waypoint's height only, and the
    last waypoint's height is its own window's."""
    r, a = 0.5, math.radians(40)
    start, end = (r * math.cos(-a), r * math.sin(-a), 0.03), (r * math.cos(a), r * math.sin(a))
    placer, _, _ = transit({0: Block(start[0], start[1], E / 2)}, start, end, 0.0)
    way = placer._arc(start, (*end, 0.03), 0.0, 0.0, C.hand_speed)
    pts = [start[:2]] + [w[0][:2] for w in way]
    t = math.atan2(pts[m][1], pts[m][0])
    q = (0.635 * math.cos(t), 0.635 * math.sin(t))  # 13.5 cm outside waypoint m, beyond the hand
    near = [math.dist(p, q) < 0.14 for p in pts]
    assert near == [i == m for i in range(len(pts))] and len(pts) == 19
    _, _, route = transit({0: Block(start[0], start[1], E / 2), 1: Block(*q, E / 2)}, start, end, 0.0)
    rise = [w for w in route if w[0][:2] == start[:2]]
    need = [E + CLEAR if n else CLEAR for n in near]
    heights = expected_heights(need)
    assert rise[-1][0][2] == pytest.approx(heights[0])
    zs = [p[2] for p, _, _ in route[len(rise) :]]
    assert zs == pytest.approx(heights[1:])


def test_a_block_exactly_14_cm_from_a_waypoint_is_not_near_it():
    start, q = (0.5, -0.2, 0.3), (0.64, -0.2)
    assert float(np.hypot(start[0] - q[0], start[1] - q[1])) == 0.14
    _, _, route = transit({0: Block(*start[:2], E / 2), 1: Block(*q, E / 2)}, start, (0.2, -0.5), 0.0)
    assert route[0][0][2] == pytest.approx(CLEAR + 0.05)  # the empty table's first waypoint
    assert [p[2] for p, _, _ in route[1:]] == pytest.approx([CLEAR] * (len(route) - 1))


@pytest.mark.parametrize("q, counts", [((0.65 - 0.35, 0.0), True), ((0.5, -0.12), False)])
def test_the_forearm_s_shadow_begins_35_cm_before_the_hand_and_is_under_12_cm_wide(q, counts):
    """On the shadow's edges, exactly: a tall block 35 cm before the hand counts, one 12 cm to the
    side of the line from the base does not."""
    start, a = (0.65, 0.0, 0.3), math.radians(40)  # straight out from the base: along = x, lateral = |y|
    end = (0.65 * math.cos(a), 0.65 * math.sin(a))
    blocks = {0: Block(*start[:2], E / 2), 1: Block(*q, 2.5 * E)}
    _, _, route = transit(blocks, start, end, 0.0)
    pts = [start[:2]] + [p[:2] for p, _, _ in route]
    assert all(math.dist(p, q) > 0.14 for p in pts)

    def shadowed(x: float, y: float) -> bool:
        d = math.hypot(x, y)
        ux, uy = x / d, y / d
        return abs(q[0] * uy - q[1] * ux) < 0.12 and d - 0.35 <= q[0] * ux + q[1] * uy < d

    shadow = [shadowed(*p) for p in pts]
    assert shadow[0] == counts and not any(shadow[1:])
    need = [3 * E + CLEAR if s else CLEAR for s in shadow]
    zs = expected_heights(need)[1:]
    zs[0] = max(zs[0], min(0.3, zs[0] + 0.05))
    assert [p[2] for p, _, _ in route] == pytest.approx(zs)


def test_the_way_across_is_never_higher_than_the_arm_reaches():
    blocks = {0: Block(0.45, -0.1, E / 2), 1: Block(0.5, 0.0, 0.7)}
    _, _, route = transit(blocks, (0.45, -0.1, 0.3), (0.5, 0.1), 0.11)
    assert max(p[2] for p, _, _ in route) == pytest.approx(C.max_hand_height + E)
    assert route[-1][0][2] == pytest.approx(C.max_hand_height + E)


def grip_shifts(blocks):
    placer, table, arm, check = rig({0: Block(0.45, -0.1, E / 2), **blocks})
    q = arm.q
    shifts = placer._grip_shifts(table, 0, TARGET)
    assert arm.q == q and arm.planning == 0  # planning gave the arm back as it was
    return shifts, check


def test_a_target_with_room_is_gripped_centred():
    shifts, check = grip_shifts({})
    assert shifts == [0.0]
    first = check.calls[0]
    yaw = yaw_choices(C.base, 0.0, TARGET)[0]
    appr = TARGET[2] + E / 2 + C.approach + OFFSET
    assert first["start"] == pytest.approx((0.5, 0.1, appr, yaw, 0.0, 0.0, 0.0))
    assert first["route"][0] == ((0.5, 0.1, pytest.approx(appr)), yaw, C.slow_speed)
    assert first["held"] == 0 and first["ignore"] == {100}
    assert first["grip"] == Grip(0.0, pytest.approx(OFFSET), (0.0, 0.0))
    assert first["fingers"] == pytest.approx(HELD_SHRINK * E + 0.005)


@pytest.mark.parametrize("side, shift", [(1, C.grip_shift), (-1, -C.grip_shift)])
def test_a_taller_neighbour_of_the_target_makes_the_grip_shift_away_from_it(side, shift):
    tower = {1: Block(0.5 + side * 0.055, 0.1, E / 2), 2: Block(0.5 + side * 0.055, 0.1, 1.5 * E)}
    shifts, _ = grip_shifts(tower)
    assert shifts == [shift, 0.0]


def test_a_target_with_no_room_on_any_side_is_tried_centred():
    walls = {
        i: Block(0.5 + dx, 0.1 + dy, z)
        for i, (dx, dy, z) in enumerate(
            [(0.055, 0, E / 2), (0.055, 0, 1.5 * E), (-0.055, 0, E / 2), (-0.055, 0, 1.5 * E)], start=1
        )
    }
    walls.update({5: Block(0.5, 0.155, 1.5 * E), 6: Block(0.5, 0.045, 1.5 * E)})
    shifts, _ = grip_shifts(walls)
    assert shifts == [0.0]


def test_a_target_the_hand_cannot_reach_above_is_tried_centred_without_a_descent():
    placer, table, arm, check = rig({0: Block(0.45, -0.1, E / 2)})
    arm.unreachable = lambda x, y, z: z > 0.1
    assert placer._grip_shifts(table, 0, TARGET) == [0.0]
    assert check.calls == []


def test_the_arm_grips_off_centre_to_set_a_block_beside_a_taller_neighbour():
    placer, table, arm, _ = rig(
        {0: Block(0.45, -0.1, E / 2), 1: Block(0.555, 0.1, E / 2), 2: Block(0.555, 0.1, 1.5 * E)}
    )
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["off_centre_mm"] == 10.0
    assert table.position(0) == pytest.approx(TARGET)
    down = [ev for ev in table.log if ev[0] == "follow"][3]
    assert down[1][-1][:2] == pytest.approx((0.5 - C.grip_shift, 0.1))
    pick = [ev for ev in table.log if ev[0] == "follow"][0]
    assert pick[1][-1][:2] == pytest.approx((0.45 - C.grip_shift, -0.1))


def descent(blocks, start, yaw=0.0):
    placer, table, arm, check = rig({0: Block(0.45, -0.1, E / 2), **blocks})
    q = arm.q
    grip = Grip(0.0, OFFSET, (0.0, 0.0))
    plan = placer._descent(table, 0, TARGET, yaw, grip, (*start, yaw, 0.0, 0.0, 0.0))
    assert arm.q == q and arm.planning == 0
    return placer, plan, check


def test_the_descent_goes_straight_down_to_the_release_point():
    appr = TARGET[2] + E / 2 + C.approach + OFFSET
    placer, plan, check = descent({}, (0.56, 0.16, appr))  # 8.5 cm off: over it in steps
    assert plan is not None and placer._release_above == C.release_gap
    (call,) = check.calls
    route = call["route"]
    assert route == segment((0.56, 0.16, appr), (0.5, 0.1, appr), 0.0, 0.0, C.slow_speed) + segment(
        (0.5, 0.1, appr), (0.5, 0.1, TARGET[2] + OFFSET + C.release_gap), 0.0, 0.0, C.slow_speed
    )
    assert call["start"] == (0.56, 0.16, appr, 0.0, 0.0, 0.0, 0.0)
    assert plan.path[-1][:3] == pytest.approx((0.5, 0.1, TARGET[2] + OFFSET + C.release_gap))


def test_a_descent_from_below_the_approach_height_rises_to_it_first():
    appr = TARGET[2] + E / 2 + C.approach + OFFSET
    placer, plan, check = descent({}, (0.5, 0.1, 0.09))
    assert plan is not None
    route = check.calls[0]["route"]
    assert route[0][0] == pytest.approx((0.5, 0.1, appr)) and max(w[0][2] for w in route) == pytest.approx(
        appr
    )


def test_beside_a_neighbour_the_block_is_let_go_just_high_enough():
    """The hand reaches 1 cm below its grasp point; beside a one-block neighbour it stops where its
    bottom clears the neighbour's top (2 mm margin): the first of the release heights tried that does."""
    appr = TARGET[2] + E / 2 + C.approach + OFFSET
    placer, plan, _ = descent({1: Block(0.555, 0.1, E / 2)}, (0.5, 0.1, appr))
    assert plan is not None
    assert placer._release_above == pytest.approx(C.release_gap + 0.045)
    assert plan.path[-1][2] == pytest.approx(TARGET[2] + OFFSET + C.release_gap + 0.045)
    for lift in (0.01, 0.02, 0.03):
        need = E + 0.012 - (TARGET[2] + OFFSET + C.release_gap)
        assert lift < need < 0.045


@pytest.mark.parametrize(
    "top, lift",
    [(0.015, 0.0), (0.025, 0.01), (0.035, 0.02), (0.045, 0.03), (0.06, 0.045), (0.09, 0.075)],
)
def test_the_release_heights_tried_are_0_1_2_3_cm_then_every_1_5_cm(top, lift):
    appr = 0.2
    placer, plan, _ = descent({1: Block(0.555, 0.1, top - E / 2)}, (0.5, 0.1, appr))
    assert plan is not None and placer._release_above == pytest.approx(C.release_gap + lift)


def test_no_descent_when_the_release_would_be_above_the_approach():
    appr = TARGET[2] + E / 2 + C.approach + OFFSET
    tower = {1: Block(0.555, 0.1, E / 2), 2: Block(0.555, 0.1, 1.5 * E)}
    placer, plan, check = descent(tower, (0.5, 0.1, appr))
    assert plan is None
    assert placer._release_above == 0.0
    placer, plan, _ = descent(tower, (0.5, 0.1, 0.2))  # from higher up it may let go higher
    assert plan is not None and placer._release_above == pytest.approx(C.release_gap + 0.09)
    z90 = TARGET[2] + OFFSET + C.release_gap + np.arange(0.045, 0.23, 0.015)[3]  # the release 9 cm up
    placer, plan, _ = descent(tower, (0.5, 0.1, z90))  # from exactly that high: the release may be there
    assert plan is not None and placer._release_above == pytest.approx(C.release_gap + 0.09)
    tall = {1: Block(0.555, 0.1, 0.235)}  # top 0.26 m: a release 22.5 cm up is the highest tried
    placer, plan, _ = descent(tall, (0.5, 0.1, 0.4))
    assert plan is None
    placer, plan, _ = descent({1: Block(0.555, 0.1, 0.21)}, (0.5, 0.1, 0.4))
    assert plan is not None and placer._release_above == pytest.approx(C.release_gap + 0.225)


def test_the_grip_is_measured_from_where_hand_and_block_are():
    placer, table, arm, _ = rig({0: Block(0.0, 0.0, 0.0)}, at=(0.4, 0.05, 0.1, 0.5))
    lx, ly = 0.01, 0.002
    b = table.blocks[0]
    b.x, b.y = 0.4 + math.cos(0.5) * lx - math.sin(0.5) * ly, 0.05 + math.sin(0.5) * lx + math.cos(0.5) * ly
    b.z, b.yaw = 0.097, 0.6
    g = placer._grip_frame(table, 0)
    assert (g.rel, g.offset, *g.local) == pytest.approx((0.1, 0.003, lx, ly))
    arm.q = (0.4, 0.05, 0.1, -3.0, 0.0, 0.0, 0.0)
    b.x, b.y, b.yaw = 0.4, 0.05, 3.0
    g = placer._grip_frame(table, 0)
    assert g.rel == pytest.approx(6.0 - 2 * math.pi) and g.local == pytest.approx((0.0, 0.0))


def test_the_route_helpers_are_this_arm_s():
    c = RobotConfig(base=(0.1, -0.2), base_yaw=-1.0)
    placer = pick_place.PandaPlacer(c)
    a, b = (-0.2, -0.03, 0.2), (-0.2, -0.37, 0.1)  # either side of straight back from the base
    assert placer._segment(a, b, 0.1, 0.7, 0.3) == segment(a, b, 0.1, 0.7, 0.3)
    assert placer._arc(a, b, 0.1, 0.7, 0.3) == arc((0.1, -0.2), -1.0, a, b, 0.1, 0.7, 0.3)
    assert placer._arc(a, b, 0.1, 0.7, 0.3) != arc((0.0, 0.0), -1.0, a, b, 0.1, 0.7, 0.3)
    assert placer._arc(a, b, 0.1, 0.7, 0.3) != arc((0.1, -0.2), 0.0, a, b, 0.1, 0.7, 0.3)
    assert placer._yaw_choices(0.3, a) == yaw_choices((0.1, -0.2), 0.3, a)
    assert placer._yaw_choices(0.0, (0.25, 0.2, 0.0)) != yaw_choices((0.0, 0.0), 0.0, (0.25, 0.2, 0.0))
    assert placer._hand_over(a, 0.4, (0.01, 0.02)) == hand_over(a, 0.4, (0.01, 0.02))


class _Recorder:
    made: list[tuple[object, ...]] = []

    def __init__(self, *args: object) -> None:
        type(self).made.append((type(self).__name__, *args))
        self.body = 42

    def go_home(self) -> None:
        type(self).made.append(("home",))


class _Arm(_Recorder):
    pass


class _Check(_Recorder):
    pass


def test_attach_loads_the_arm_home_with_its_check_and_forgets_records(monkeypatch):
    monkeypatch.setattr(pick_place, "PandaArm", _Arm)
    monkeypatch.setattr(pick_place, "SceneCheck", _Check)
    _Recorder.made = []
    hook = object()
    c = RobotConfig(check_margin=0.004)
    placer = pick_place.PandaPlacer(c, on_step=hook)  # type: ignore[arg-type]
    placer.records = ["old"]  # type: ignore[list-item]
    table = FakeTable({0: Block(0.4, 0.0, E / 2)}, client=3)
    placer.attach(table)  # type: ignore[arg-type]
    (arm_made, home, check_made) = _Recorder.made
    assert arm_made[0] == "_Arm" and arm_made[2:4] == (3, c) and arm_made[1] is pick_place.import_pybullet()
    assert home == ("home",)
    assert check_made[0] == "_Check" and check_made[1] is table and check_made[2] is placer._arm
    assert check_made[3] == 0.004
    assert table.step_hook is hook and placer.records == [] and placer.own_bodies() == (42,)
    assert placer._env is table and placer._check is not None
    step = arm_made[4]
    step()  # the arm's physics step is the environment's, counted for frames
    assert table.steps_simulated == 1 and placer._steps == 1
    with pytest.raises(AssertionError):
        placer.attach(FakeTable({}, client=None))  # type: ignore[arg-type]

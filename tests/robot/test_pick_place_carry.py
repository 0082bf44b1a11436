"""One placement's decisions, on a kinematic stand-in of the arm (tests/robot/fake_panda.py).

Each test reads what the placer commanded (routes, finger widths, convergence, checks) and what
became of the blocks, in milliseconds; tests/robot/test_panda_placer.py runs the same in physics.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.robot.collision import HELD_SHRINK
from spg.robot.config import RobotConfig
from spg.robot.pick_place import RobotError
from spg.robot.routes import segment
from tests.robot.fake_panda import Block, rig

C = RobotConfig()
E = 0.05
GRASP_Z = E - C.grasp_depth  # a block on the table is grasped 2.2 cm below its top
OFFSET = E / 2 - C.grasp_depth  # the block's centre below the grasp point
APPROACH = E + C.approach  # the hand stops above a block on the table before going down
TARGET = (0.5, 0.1, E / 2)


def scene(**more: Block) -> dict[int, Block]:
    blocks = {0: Block(0.45, -0.1, E / 2), 1: Block(0.3, -0.35, E / 2)}
    blocks.update({int(k[1:]): b for k, b in more.items()})
    return blocks


def events(table, kind: str) -> list[tuple[object, ...]]:
    return [ev for ev in table.log if ev[0] == kind]


def speeds(follow) -> list[float]:
    """The speed of each step of a followed path (m/s): its length over its seconds."""
    path, seconds = follow[1], follow[2]
    return [math.dist(a[:3], b[:3]) / s for a, b, s in zip(path, path[1:], seconds) if s > 0]


def test_a_placement_opens_goes_down_closes_lifts_carries_lowers_lets_go_and_rises():
    placer, table, arm, check = rig(scene())
    placer.carry(table, 0, TARGET)
    kinds = [ev[0] for ev in table.log]
    assert kinds == [
        "set_fingers",  # open before going down
        "follow",  # over the block and down around it
        "move_fingers",  # close
        "follow",  # lift
        "follow",  # across to above the target
        "converge",
        "follow",  # down to the release point
        "converge",
        "move_fingers",  # let go
        "follow",  # back up
        "settle",
    ]
    assert table.log[0] == ("set_fingers", C.finger_open)
    pick, lift, across, down, back = events(table, "follow")
    assert pick[1][-1] == pytest.approx((0.45, -0.1, GRASP_Z, 0.0))  # centred on the block, hand square to it
    over = [q[2] for q in pick[1] if q[:2] == pytest.approx((0.45, -0.1))]
    assert max(over) == pytest.approx(APPROACH)  # an empty table: across at the approach height, not higher
    assert pick[1][1][:2] != pytest.approx((0.45, -0.1))  # around the base first, not straight there
    assert pick[3] == table.config.time_step
    assert table.log[2] == ("move_fingers", 0.0, 50)
    assert lift[1][0] == pytest.approx(pick[1][-1]) and lift[1][-1][:2] == pytest.approx((0.45, -0.1))
    assert across[1][-1] == pytest.approx((0.5, 0.1, TARGET[2] + E / 2 + C.approach + OFFSET, 0.0))
    assert table.log[5] == ("converge", across[1][-1], 0.0005, 48)
    release_z = TARGET[2] + OFFSET + C.release_gap
    assert down[1][-1] == pytest.approx((0.5, 0.1, release_z, 0.0))
    assert table.log[7] == ("converge", down[1][-1], 0.0005, 48)
    assert placer._release_above == pytest.approx(C.release_gap)
    assert table.log[8] == ("move_fingers", min(C.finger_open, HELD_SHRINK * E + 0.005), 30)
    assert back[1][-1] == pytest.approx((0.5, 0.1, TARGET[2] + E + C.approach + OFFSET, 0.0))
    assert all(q[:2] == pytest.approx((0.5, 0.1)) for q in back[1])  # straight up
    assert speeds(back) == pytest.approx([C.slow_speed] * (len(back[1]) - 1))
    assert check.calls[-1]["ignore"] == {100, 101}  # rising, the hand may touch any block: it is above them
    assert table.position(0) == pytest.approx(TARGET) and table.position(1) == (0.3, -0.35, E / 2)
    assert arm.held is None and arm.planning == 0
    (rec,) = placer.records
    assert (rec.object_id, rec.target) == (0, TARGET)
    assert rec.grasp == {
        "yaw_deg": 0.0,
        "finger_opening_mm": 50.0,
        "finger_contacts": [1, 1],
        "off_centre_mm": 0.0,
        "turned_in_fingers_deg": 0.0,
        "ok": True,
        "attempts": 1,
        "first_try": True,
    }
    assert rec.duration_s == pytest.approx(table.steps_simulated * table.config.time_step)
    before = table.steps_simulated
    placer.carry(table, 0, (0.5, -0.1, E / 2))  # the second record counts its own steps only
    assert placer.records[1].duration_s == pytest.approx(
        (table.steps_simulated - before) * table.config.time_step
    )


def test_the_hand_goes_down_and_up_slowly_near_the_block_and_fast_above():
    """Beside a two-block neighbour the transit ends higher than the approach: down fast to the
    approach height, slowly the rest; lifting slowly back to it, then fast."""
    placer, table, arm, _ = rig(scene(b2=Block(0.45, 0.0, E / 2), b3=Block(0.45, 0.0, 1.5 * E)))
    placer.carry(table, 0, TARGET)
    pick, lift = events(table, "follow")[:2]
    transit_z = 2 * E + C.clearance + E - C.grasp_depth  # a held block 4 cm above the neighbour's top
    assert lift[1][-1][2] == pytest.approx(transit_z)
    vertical = [q for q in pick[1] if q[:2] == pytest.approx((0.45, -0.1))]
    assert [q[2] for q in vertical][-1] == pytest.approx(GRASP_Z)
    assert any(q[2] == pytest.approx(APPROACH) for q in vertical)
    path, secs = pick[1], pick[2]
    for a, b, s in zip(path, path[1:], secs):
        if b[:2] == pytest.approx((0.45, -0.1)) and a[:2] == pytest.approx((0.45, -0.1)):
            speed = C.slow_speed if b[2] < APPROACH - 1e-9 else C.hand_speed
            assert math.dist(a[:3], b[:3]) / s == pytest.approx(speed), (a, b)
    lift_speeds = [
        (b[2], math.dist(a[:3], b[:3]) / s) for a, b, s in zip(lift[1], lift[1][1:], lift[2]) if s > 0
    ]
    assert all(
        v == pytest.approx(C.slow_speed if z <= APPROACH + 1e-9 else C.hand_speed) for z, v in lift_speeds
    )
    assert {round(v, 6) for _, v in lift_speeds} == {C.slow_speed, C.hand_speed}
    slow = segment((0.45, -0.1, GRASP_Z), (0.45, -0.1, APPROACH), 0.0, 0.0, C.slow_speed)
    fast = segment(slow[-1][0], (0.45, -0.1, transit_z), 0.0, 0.0, C.hand_speed)
    want = [(*p, y) for p, y, _ in slow + fast]  # slowly to the approach, then fast
    assert np.allclose(lift[1][1:], want, atol=1e-12)


def test_a_grasp_that_closes_on_air_is_named_recovered_and_retried_where_the_block_now_lies():
    placer, table, arm, check = rig(scene())
    arm.snatch = (0.0, 0.06)  # the block leaves the fingers just before they close
    placer.carry(table, 0, TARGET)
    assert table.position(0) == pytest.approx(TARGET)
    (rec,) = placer.records
    assert rec.grasp["ok"] is True and rec.grasp["attempts"] == 2 and rec.grasp["first_try"] is False
    assert rec.grasp["retried_after"] == "grasp of block 0 missed (fingers closed to 0 mm, contacts [0, 0])"
    # the recovery: fingers open, straight up two block edges slowly (any block may be touched), settle
    i = table.log.index(("move_fingers", 0.0, 50))
    assert table.log[i + 1] == ("move_fingers", C.finger_open, 30)
    rise = table.log[i + 2]
    assert rise[0] == "follow" and rise[1][0][:3] == pytest.approx((0.45, -0.1, GRASP_Z))
    assert rise[1][-1][:3] == pytest.approx((0.45, -0.1, GRASP_Z + 2 * E))
    assert all(q[:2] == pytest.approx((0.45, -0.1)) for q in rise[1])
    assert speeds(rise) == pytest.approx([C.slow_speed] * (len(rise[1]) - 1))
    assert table.log[i + 3] == ("settle",)
    second = table.log[i + 5]
    assert second[0] == "follow" and second[1][-1][:3] == pytest.approx((0.45, -0.04, GRASP_Z))


def test_the_recovery_rise_is_skipped_when_it_is_blocked_and_settles_anyway():
    placer, table, arm, check = rig(scene(), at=(0.45, -0.1, GRASP_Z, 0.3))
    arm.unreachable = lambda x, y, z: z > 0.06
    placer._recover(table, arm)
    assert table.log == [("move_fingers", C.finger_open, 30), ("settle",)]
    assert check.calls[0]["ignore"] == {100, 101}
    assert check.calls[0]["route"][-1] == (
        (0.45, -0.1, pytest.approx(GRASP_Z + 2 * E)),
        pytest.approx(0.3),
        C.slow_speed,
    )
    assert check.why == "out of reach at (0.45, -0.1, 0.061)"


def test_the_recovery_rise_ignores_every_block_even_the_one_beside_the_fingers():
    placer, table, arm, check = rig(scene(b2=Block(0.45, -0.04, E / 2)), at=(0.45, -0.1, GRASP_Z, 0.0))
    placer._recover(table, arm)
    assert [ev[0] for ev in table.log] == ["move_fingers", "follow", "settle"]
    assert check.calls[0]["ignore"] == {100, 101, 102}


def test_fingers_that_meet_the_block_with_one_pad_only_are_a_miss():
    placer, table, arm, _ = rig(scene())
    arm.touch_on_close = [1, 0]
    table.steps_simulated = before = 1000  # steps before this placement are not its own
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    missed = "grasp of block 0 missed (fingers closed to 50 mm, contacts [1, 0])"
    assert str(err.value) == f"the panda could not move block 0: {missed}; then {missed}"
    (rec,) = placer.records
    assert rec.grasp == {"ok": False, "attempts": 2, "reasons": [missed, missed]}
    assert (rec.object_id, rec.target) == (0, TARGET)
    assert rec.duration_s == pytest.approx((table.steps_simulated - before) * table.config.time_step)
    assert rec.duration_s > 0


@pytest.mark.parametrize(
    "closed_to, ok",
    [(0.8 * E, True), (0.8 * E - 0.0005, False), (E, True), (0.04712, True), (0.03948, False)],
)
def test_fingers_closed_narrower_than_four_fifths_of_a_block_are_a_miss(closed_to, ok):
    placer, table, arm, _ = rig(scene())
    arm.closes_to = closed_to
    if ok:
        placer.carry(table, 0, TARGET)
        assert placer.records[0].grasp["finger_opening_mm"] == round(1000 * closed_to, 1)
        assert placer.records[0].grasp["attempts"] == 1
    else:
        mm = round(1000 * closed_to)
        with pytest.raises(
            RobotError, match=rf"grasp of block 0 missed \(fingers closed to {mm} mm, contacts \[1, 1\]\)"
        ):
            placer.carry(table, 0, TARGET)


def test_a_block_slipping_out_while_lifting_is_retried_once_then_named():
    placer, table, arm, _ = rig(scene())
    arm.slippery = {0}
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    slip = "block 0 slipped out of the fingers while lifting"
    assert str(err.value) == f"the panda could not move block 0: {slip}; then {slip}"
    assert placer.records[0].grasp == {"ok": False, "attempts": 2, "reasons": [slip, slip]}
    assert len(events(table, "settle")) == 2  # after each recovery, none for a success


def test_a_block_lifted_half_way_has_not_slipped():
    placer, table, arm, _ = rig(scene())
    real = arm.follow

    def lag(path, seconds, dt):  # lifting, the block rises half as far as the hand, and stays so low
        n = real(path, seconds, dt)
        if arm.follows == 2:
            b = table.blocks[0]
            b.z = E / 2 + 0.5 * (b.z - E / 2) + 1e-6
            lx, ly, _, rel = arm.grip_at
            arm.grip_at = (lx, ly, arm.q[2] - b.z, rel)
        return n

    arm.follow = lag
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["attempts"] == 1
    arm.follows, arm.slippery = 0, {0}  # not lifted at all: slipped
    with pytest.raises(RobotError, match="slipped"):
        placer.carry(table, 0, (0.5, -0.1, E / 2))


def test_a_tilted_block_is_not_grasped_from_above():
    placer, table, arm, _ = rig(scene(b0=Block(0.45, -0.1, E / 2, 0.0, 0.5)))
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    tilted = "block 0 lies tilted: no top-down grasp"
    assert str(err.value) == f"the panda could not move block 0: {tilted}; then {tilted}"
    assert events(table, "set_fingers") == []


def test_a_block_that_ends_out_of_reach_after_a_miss_is_named_where_it_now_lies():
    placer, table, arm, _ = rig(scene())
    arm.snatch = (0.35, 0.0)
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    assert str(err.value) == (
        "the panda could not move block 0: grasp of block 0 missed (fingers closed to 0 mm, contacts [0, 0]); "
        "then block 0 now lies at (0.800, -0.100, 0.025), out of the arm's reach (0.27-0.74 m from its base, "
        "not behind it, grasp points up to 0.62 m high)"
    )
    assert placer.records[0].grasp["attempts"] == 2


def test_an_unreachable_target_or_block_is_refused_before_the_arm_moves():
    placer, table, arm, _ = rig(scene())
    with pytest.raises(RobotError, match=r"^block 0 has its target at \(0\.800, 0\.100, 0\.025\), out of"):
        placer.carry(table, 0, (0.8, 0.1, E / 2))
    table.blocks[0].x = 0.1
    with pytest.raises(RobotError, match=r"^block 0 lies at \(0\.100, -0\.100, 0\.025\), out of"):
        placer.carry(table, 0, TARGET)
    assert table.log == [] and placer.records == []


def test_the_aimed_pose_is_grasped_once_then_the_simulator_pose():
    placer, table, arm, _ = rig(scene())
    placer.aim((0.452, -0.098, E / 2), 0.05)  # where the camera saw it
    placer.carry(table, 0, TARGET)
    pick = events(table, "follow")[0]
    assert pick[1][-1] == pytest.approx((0.452, -0.098, GRASP_Z, 0.05))
    g = placer.records[0].grasp
    assert g["yaw_deg"] == 2.9 and g["turned_in_fingers_deg"] == -2.9  # the block is square, the hand not
    assert placer._aim is None
    table.log.clear()
    placer.carry(table, 0, (0.5, -0.1, E / 2))
    assert events(table, "follow")[0][1][-1] == pytest.approx((0.5, 0.1, GRASP_Z, 0.0))


def test_a_grasp_turned_a_quarter_turn_and_more_reports_the_small_turn():
    placer, table, arm, _ = rig(scene(b0=Block(0.45, -0.1, E / 2, -0.1 + math.pi / 2)))
    placer.aim((0.45, -0.1, E / 2), -0.05)
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["turned_in_fingers_deg"] == round(math.degrees(-0.05), 1)


def test_a_block_crowded_on_every_side_is_not_grasped_and_the_blocker_is_named():
    crowd = {
        f"b{i}": Block(0.45 + dx, -0.1 + dy, E / 2)
        for i, (dx, dy) in enumerate([(0.055, 0.0), (-0.055, 0.0), (0.0, 0.055), (0.0, -0.055)], start=2)
    }
    placer, table, arm, _ = rig(scene(**crowd))
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    no_way = "no collision-free way to grasp block 0 at (0.450, -0.100): the arm would touch block "
    first, second = str(err.value).removeprefix("the panda could not move block 0: ").split("; then ")
    assert first.startswith(no_way) and second.startswith(no_way)
    assert events(table, "set_fingers") == []


def test_the_hand_turns_a_quarter_when_the_square_grasp_would_touch_a_neighbour():
    # 6.4 cm beside the block along y: the open fingers (y) would touch it, the hand's side (x) not
    placer, table, arm, _ = rig(scene(b2=Block(0.45, -0.036, E / 2)))
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["yaw_deg"] == -90.0
    assert events(table, "follow")[0][1][-1][3] == pytest.approx(-math.pi / 2)


def test_a_lift_blocked_by_what_is_above_is_named():
    placer, table, arm, _ = rig(scene())
    arm.unreachable = lambda x, y, z: arm.held is not None and z > 0.05
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    assert "no collision-free way to lift block 0: out of reach at (0.45, -0.1, 0.055); then" in str(
        err.value
    )


def test_a_lift_the_held_block_check_refuses_is_planned_without_it():
    placer, table, arm, check = rig(scene())
    check.veto = lambda pos, yaw, held: "held" if held is not None and arm.follows == 1 else None
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["attempts"] == 1
    lift_checks = [
        c
        for c in check.calls
        if c["route"][0][0][:2] == pytest.approx((0.45, -0.1)) and c["route"][0][0][2] > GRASP_Z
    ]
    assert [c["held"] for c in lift_checks][-2:] == [0, None]


def test_a_block_dropped_on_the_way_across_is_retried_from_where_it_fell():
    placer, table, arm, _ = rig(scene())
    arm.drift = {3: (0.0, 0.5 * E + 0.001, 0.0)}  # it slides out of line in the fingers while carried
    placer.carry(table, 0, TARGET)
    rec = placer.records[0].grasp
    assert rec["attempts"] == 2 and rec["retried_after"] == "block 0 dropped on the way to its target"


def test_a_block_slightly_off_in_the_fingers_after_the_way_across_is_set_down_corrected():
    placer, table, arm, _ = rig(scene())
    arm.drift = {3: (0.006, 0.5 * E - 0.004, 0.04)}
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["attempts"] == 1
    assert table.position(0) == pytest.approx(TARGET, abs=1e-9)
    assert table.blocks[0].yaw == pytest.approx(0.0, abs=1e-9)  # the hand turned -0.04 to set it square
    down = events(table, "follow")[3]
    assert down[1][-1][3] == pytest.approx(-0.04)
    assert down[1][-1][:2] == pytest.approx((0.5 - 0.006, 0.1 - (0.5 * E - 0.004)), abs=2e-3)


@pytest.mark.parametrize("off, dropped", [(0.4 * E + 0.001, True), (0.4 * E - 0.0003, False)])
def test_a_block_more_than_two_fifths_of_a_block_off_its_release_point_is_dropped(off, dropped):
    placer, table, arm, _ = rig(scene())
    arm.drift = {4: (0.0, off, 0.0)}  # while going down
    placer.carry(table, 0, TARGET)
    rec = placer.records[0].grasp
    assert rec["attempts"] == (2 if dropped else 1)
    assert rec.get("retried_after") == ("block 0 dropped on the way to its target" if dropped else None)


@pytest.mark.parametrize("off, dropped", [(0.5 * E + 0.001, True), (0.5 * E - 0.0005, False)])
def test_a_block_more_than_half_a_block_off_above_its_target_is_dropped(off, dropped):
    placer, table, arm, _ = rig(scene())
    arm.drift = {3: (0.0, off, 0.0)}  # on the way across
    placer.carry(table, 0, TARGET)
    rec = placer.records[0].grasp
    assert rec["attempts"] == (2 if dropped else 1)
    assert table.position(0) == pytest.approx(TARGET)


def test_a_block_turned_in_the_fingers_while_lifted_is_carried_turned_back_square():
    placer, table, arm, _ = rig(scene())
    arm.drift = {2: (0.0, 0.0, 0.04)}
    placer.carry(table, 0, TARGET)
    across, down = [ev for ev in table.log if ev[0] == "follow"][2:4]
    assert across[1][-1][3] == pytest.approx(-0.04) and down[1][-1][3] == pytest.approx(-0.04)
    assert table.blocks[0].yaw == pytest.approx(0.0, abs=1e-9)


def test_a_block_turned_almost_a_quarter_in_the_fingers_is_set_down_with_the_least_turn_of_the_hand():
    placer, table, arm, _ = rig(scene())
    arm.drift = {3: (0.0, 0.0, math.pi / 2 - 0.04)}
    placer.carry(table, 0, TARGET)
    down = [ev for ev in table.log if ev[0] == "follow"][3]
    assert down[1][-1][3] == pytest.approx(0.04)  # not -(pi/2 - 0.04): the hand was at 0
    assert table.blocks[0].yaw == pytest.approx(math.pi / 2, abs=1e-9)


def test_the_hand_sets_the_block_down_with_the_yaw_nearest_its_own():
    """Held turned -0.6 rad in the fingers, the block is carried with the hand at 0.6 rad (square
    over a target 41 deg round from the arm's zero) and set down without turning the hand."""
    placer, table, arm, _ = rig(scene(b0=Block(0.45, -0.1, E / 2, -0.6)))
    placer.aim((0.45, -0.1, E / 2), 0.0)
    target = (0.35, 0.3, E / 2)
    placer.carry(table, 0, target)
    across, down = events(table, "follow")[2:4]
    assert across[1][-1][3] == pytest.approx(0.6) and down[1][-1][3] == pytest.approx(0.6)
    assert table.position(0) == pytest.approx(target) and table.blocks[0].yaw == pytest.approx(0.0, abs=1e-9)


def test_beside_a_neighbour_the_block_is_let_go_higher_and_falls_onto_its_target():
    placer, table, arm, _ = rig(scene(b2=Block(0.5, 0.155, E / 2)))  # 5.5 cm beside the target
    placer.carry(table, 0, TARGET)
    assert placer._release_above == pytest.approx(C.release_gap + 0.045)
    down = [ev for ev in table.log if ev[0] == "follow"][3]
    assert down[1][-1][2] == pytest.approx(TARGET[2] + OFFSET + C.release_gap + 0.045)
    assert table.position(0) == pytest.approx(TARGET) and placer.records[0].grasp["attempts"] == 1


def test_the_grip_offset_is_reported_to_a_tenth_of_a_mm():
    config = RobotConfig(grip_shift=0.01234)
    placer, table, arm, _ = rig(scene(b2=Block(0.555, 0.1, E / 2), b3=Block(0.555, 0.1, 1.5 * E)), config)
    placer.carry(table, 0, TARGET)
    assert placer.records[0].grasp["off_centre_mm"] == 12.3


def test_a_placer_attached_elsewhere_refuses_another_environment():
    placer, table, *_ = rig(scene())
    other, *_ = rig(scene())
    with pytest.raises(RuntimeError, match="^PandaPlacer used before the environment was reset with it$"):
        placer._arm_of(other._env)


def test_the_defaults_record_a_frame_every_24_steps_and_keep_no_records():
    from spg.robot.pick_place import PandaPlacer

    frames: list[int] = []
    placer = PandaPlacer(on_frame=lambda env: frames.append(env.steps_simulated))
    hook = object()
    assert PandaPlacer(on_step=hook).on_step is hook  # type: ignore[arg-type]
    assert placer.records == [] and placer.on_step is None
    placer, table, *_ = rig(scene())
    placer.on_frame = lambda env: frames.append(env.steps_simulated)
    for _ in range(50):
        placer._step(table)
    assert frames == [24, 48]


def test_a_target_with_no_way_down_is_an_error_naming_it_not_a_retry():
    placer, table, arm, check = rig(scene())
    check.veto = lambda pos, yaw, held: (
        "the held block would hit another" if held is not None and pos[2] < 0.09 else None
    )
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    assert (
        str(err.value)
        == "no collision-free way to put block 0 at (0.5, 0.1, 0.025): the held block would hit another"
    )
    assert placer.records == [] and events(table, "settle") == []


def test_a_way_down_blocked_after_arriving_above_the_target_is_an_error():
    placer, table, arm, check = rig(scene())
    check.veto = lambda pos, yaw, held: (
        "late" if held is not None and arm.follows >= 3 and pos[2] < 0.12 else None
    )
    with pytest.raises(RobotError) as err:
        placer.carry(table, 0, TARGET)
    assert str(err.value) == "no collision-free way to put block 0 at (0.5, 0.1, 0.025): late"
    assert [ev[0] for ev in table.log][-1] == "converge"


def test_an_approach_point_that_is_blocked_is_approached_three_cm_higher_and_higher():
    """The ways across ending 11.3 cm up (the lowest) and 3 cm higher are refused: the next is
    3 cm higher again, never lower."""
    low = TARGET[2] + E / 2 + C.approach + OFFSET
    placer, table, arm, check = rig(scene())

    def veto(route, held, fingers):
        end = route[-1][0]
        busy = min(abs(end[2] - low), abs(end[2] - low - 0.03)) < 1e-6
        return "busy" if held is not None and fingers is None and arm.follows >= 2 and busy else None

    check.veto_call = veto
    placer.carry(table, 0, TARGET)
    across = events(table, "follow")[2]
    assert across[1][-1][2] == pytest.approx(low + 0.06)
    assert table.position(0) == pytest.approx(TARGET)


def approach_below(arm, height: float):
    """Refuse every way across to above the target that ends lower than `height` (m)."""

    def veto(route, held, fingers):
        end = route[-1][0]
        if held is not None and fingers is None and arm.follows >= 2 and end[:2] == pytest.approx(TARGET[:2]):
            return "low" if end[2] < height else None
        return None

    return veto


def test_the_highest_approach_tried_is_the_last_below_the_arm_s_reach():
    placer, table, arm, check = rig(scene())
    check.veto_call = approach_below(arm, 0.6)
    placer.carry(table, 0, TARGET)
    across = events(table, "follow")[2]
    assert across[1][-1][2] == pytest.approx(TARGET[2] + E / 2 + C.approach + OFFSET + 17 * 0.03)  # 0.623 m


def test_no_approach_above_the_arm_s_reach_is_tried():
    placer, table, arm, check = rig(scene())
    check.veto_call = approach_below(arm, 0.65)
    with pytest.raises(
        RobotError, match=r"^no collision-free way to put block 0 at \(0\.5, 0\.1, 0\.025\): low$"
    ):
        placer.carry(table, 0, TARGET)


def test_the_descent_is_tried_from_where_the_way_across_ends():
    tower = {f"b{i}": Block(0.55, 0.1, E / 2 + (i - 2) * E) for i in range(2, 5)}  # 5 cm beside the target
    placer, table, arm, check = rig(scene(**tower))
    placer.carry(table, 0, (0.5, 0.1, E / 2))
    across = events(table, "follow")[2]
    end = across[1][-1]
    (i,) = [
        i
        for i, c in enumerate(check.calls)
        if c["held"] == 0 and c["fingers"] is None and c["route"][-1][0] == pytest.approx(end[:3])
    ]
    dry = check.calls[i + 1]  # the dry run of the descent, from the joints the way across ends at
    assert dry["fingers"] is not None and dry["start"] == pytest.approx((*end, 0.0, 0.0, 0.0))
    over = [q[2] for q in across[1] if q[:2] == pytest.approx(across[1][-1][:2])]
    assert len(over) >= 3 and over[0] > over[-1]  # high over the tower's side, then straight down
    assert all(0 < a - b <= 0.04 + 1e-9 for a, b in zip(over, over[1:]))  # in steps of at most 4 cm


def test_a_target_named_in_an_error_is_rounded_to_the_mm():
    placer, table, arm, check = rig(scene())
    check.veto = lambda pos, yaw, held: "no" if held is not None and pos[2] < 0.09 else None
    with pytest.raises(
        RobotError, match=r"^no collision-free way to put block 0 at \(0\.5, 0\.1, 0\.025\): no$"
    ):
        placer.carry(table, 0, (0.50043, 0.1, E / 2))
    placer, table, arm, check = rig(scene())
    check.veto = lambda pos, yaw, held: (
        "no" if held is not None and arm.follows >= 3 and pos[2] < 0.12 else None
    )
    with pytest.raises(
        RobotError, match=r"^no collision-free way to put block 0 at \(0\.5, 0\.1, 0\.025\): no$"
    ):
        placer.carry(table, 0, (0.50043, 0.1, E / 2))


def test_the_retreat_is_skipped_when_blocked_and_the_placement_still_counts():
    placer, table, arm, _ = rig(scene())
    arm.unreachable = lambda x, y, z: arm.held is None and arm.follows >= 4 and z > 0.1
    placer.carry(table, 0, TARGET)
    assert [ev[0] for ev in table.log][-3:] == ["converge", "move_fingers", "settle"]
    assert placer.records[0].grasp["ok"] is True


def test_the_retreat_may_pass_other_blocks_but_the_carry_may_not():
    placer, table, arm, check = rig(scene(b2=Block(0.6, 0.3, E / 2)))
    placer.carry(table, 0, TARGET)
    puts = [c for c in check.calls if c["held"] == 0]
    assert puts and all(c["ignore"] == {100} for c in puts)
    grips = [c["grip"] for c in puts]
    assert all((g.rel, g.offset, *g.local) == pytest.approx((0.0, OFFSET, 0.0, 0.0)) for g in grips)
    descents = [c for c in puts if c["fingers"] is not None]
    assert descents and all(c["fingers"] == pytest.approx(HELD_SHRINK * E + 0.005) for c in descents)
    assert check.calls[-1]["ignore"] == {100, 101, 102} and check.calls[-1]["held"] is None


def test_own_bodies_is_the_arm():
    placer, *_ = rig(scene())
    assert placer.own_bodies() == (7,)


def test_the_way_across_clears_a_tower_between_block_and_target():
    tower = {f"b{i}": Block(0.55, 0.0, E / 2 + (i - 2) * E) for i in range(2, 5)}  # top 0.15 m
    placer, table, arm, _ = rig(scene(**tower))
    placer.carry(table, 0, TARGET)
    across = events(table, "follow")[2]
    near = [
        q for q in across[1] if math.hypot(q[0] - 0.55, q[1]) < 0.14 and q[:2] != pytest.approx(TARGET[:2])
    ]
    assert near and all(q[2] - OFFSET - E / 2 >= 3 * E + C.clearance - 1e-9 for q in near)
    assert all(b.z == pytest.approx(E / 2 + (i - 2) * E) for i, b in table.blocks.items() if i >= 2)
    assert np.isclose(table.position(0), TARGET).all()

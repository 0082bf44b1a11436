"""Collision checks of a planned arm motion against the blocks on the table.

A plan is a list of Cartesian waypoints for the grasp point (spg.robot.routes.Waypoint); it is
turned into joint angles by inverse kinematics and each waypoint, and the joint-space midpoint
before it, is checked kinematically (the true joint state is given back afterwards): the arm
may not come within a margin of a block it is not handling, and the block it holds (a box a
little smaller than a block, where the grip puts it) may not overlap another block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from spg.robot.panda import HandPose, Joints, PandaArm
from spg.robot.routes import Waypoint, hand_yaw
from spg.world.bullet import import_pybullet
from spg.world.tabletop import TabletopEnv

HELD_SHRINK = 0.48
"""Half-extent of the held block's checking box, in block edges (a hair under half an edge)."""
HELD_OVERLAP = 0.003
"""Overlap (m) of the held block's box with another block that counts as a hit (contact is not)."""


@dataclass(frozen=True)
class Grip:
    """How the hand holds a block.

    `rel` the block's yaw relative to the hand (rad); `offset` the block centre's depth below
    the grasp point (m); `local` the block centre's horizontal offset from the grasp point in the
    hand's frame (m, x along the hand's thin side, y between the fingers).
    """

    rel: float = 0.0
    offset: float = 0.0
    local: tuple[float, float] = (0.0, 0.0)


NO_GRIP = Grip()


@dataclass
class Plan:
    """Joint-space waypoints and the least seconds (s) to reach each from the previous one."""

    path: list[Joints] = field(default_factory=list)
    seconds: list[float] = field(default_factory=list)


class SceneCheck:
    """Plans checked against the blocks of one TabletopEnv for one arm; `why` says what blocked the last."""

    def __init__(self, env: TabletopEnv, arm: PandaArm, margin: float) -> None:
        """`margin` (m): the least distance the arm keeps from a block it is not handling."""
        pb = import_pybullet()
        self._env, self._arm, self.margin = env, arm, margin
        half = [env.config.edge * HELD_SHRINK] * 2 + [env.config.edge / 2]
        self._box = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=env.client)
        self.why = ""

    def plan(
        self,
        waypoints: list[Waypoint],
        ignore: set[int],
        held: int | None = None,
        grip: Grip = NO_GRIP,
        start: Joints | None = None,
        fingers: float | None = None,
    ) -> Plan | None:
        """IK and collision check of `waypoints`; None if blocked (then `why` says how).

        `ignore` bodies the arm may touch (the block it handles); `held` the object id of the
        block in the hand (None: empty hand) held as `grip` says; `start` joint angles to plan
        from (default: the arm's); `fingers` each finger's travel (m) to check with (default: as
        they are), e.g. opened as they will be to let go.
        """
        env, arm = self._env, self._arm
        bodies = [env.body_of(s.id) for s in env.specs if env.body_of(s.id) not in ignore]
        held_body = env.body_of(held) if held is not None else -1
        saved = arm.begin_plan()
        if start is not None:
            arm.reset_joints(start)
        if fingers is not None:
            arm.pose_fingers(fingers)
        plan = Plan([arm.joints()], [])
        self.why = ""
        try:
            prev_pos = arm.hand_pose()[0]
            for pos, yaw, speed in waypoints:
                q = arm.solve(HandPose(pos, yaw), plan.path[-1])
                if q is None:
                    self.why = f"out of reach at {tuple(round(v, 3) for v in pos)}"
                    return None
                mid = tuple((np.array(q) + np.array(plan.path[-1])) / 2)
                for check in (mid, q):
                    arm.reset_joints(check)
                    hit = arm.touching(bodies, self.margin)
                    if hit:
                        self.why = f"the arm would touch block {env.object_of(hit[0])}"
                        return None
                    if held is not None and self.held_hits(held_body, bodies, grip):
                        self.why = "the held block would hit another"
                        return None
                plan.path.append(q)
                plan.seconds.append(float(np.linalg.norm(np.array(pos) - prev_pos)) / speed)
                prev_pos = np.array(pos)
            return plan
        finally:
            arm.end_plan(saved)

    def held_hits(self, held_body: int, bodies: list[int], grip: Grip) -> bool:
        """Whether the held block, where the hand in its current kinematic state holds it, overlaps one of `bodies`."""
        pb, cid = import_pybullet(), self._env.client
        pos, quat = self._arm.hand_pose()
        yaw = hand_yaw(quat)
        lx, ly = grip.local
        centre = [
            float(pos[0] + math.cos(yaw) * lx - math.sin(yaw) * ly),
            float(pos[1] + math.sin(yaw) * lx + math.cos(yaw) * ly),
            float(pos[2] - grip.offset),
        ]
        turn = yaw + grip.rel
        orn = [0.0, 0.0, math.sin(turn / 2), math.cos(turn / 2)]
        for b in bodies:
            if b == held_body:
                continue
            pts = pb.getClosestPoints(
                -1,
                b,
                0.0,
                collisionShapeA=self._box,
                collisionShapePositionA=centre,
                collisionShapeOrientationA=orn,
                physicsClientId=cid,
            )
            if any(p[8] < -HELD_OVERLAP for p in pts or ()):
                return True
        return False

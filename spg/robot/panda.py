"""The Franka Panda of pybullet_data in one PyBullet client: inverse kinematics, motion, fingers.

Every motion is simulated: joint-space trajectories tracked by the joint position motors,
the fingers closed by their prismatic motors with a force limit, so a grasp holds by friction
alone (no constraint welds a block to the hand).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import ModuleType
from typing import Callable, Sequence

import numpy as np

from spg.core.types import Vec3
from spg.robot.config import HOME, RobotConfig

URDF = "franka_panda/panda.urdf"
ARM_JOINTS = tuple(range(7))
FINGERS = (9, 10)
GRASP_LINK = 11
"""panda_grasptarget: the point between the fingertips."""
ARM_FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)

StepHook = Callable[[], None]
Joints = tuple[float, ...]


def _wrap(a: float) -> float:
    """An angle wrapped into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def down_quat(pb: ModuleType, yaw: float) -> tuple[float, float, float, float]:
    """The hand pointing straight down, turned `yaw` rad about z (its x axis at `yaw` in the table plane)."""
    x, y, z, w = pb.getQuaternionFromEuler([math.pi, 0.0, yaw])
    return (float(x), float(y), float(z), float(w))


@dataclass(frozen=True)
class HandPose:
    """Where the grasp point is and how the hand is turned (top-down grasps only)."""

    position: Vec3
    yaw: float


class PandaArm:
    """One Panda, fixed at its base on the table, in the client `client` of `pb`."""

    def __init__(self, pb: ModuleType, client: int, config: RobotConfig, on_step: StepHook) -> None:
        """Load the URDF at `config.base`; `on_step` steps the physics once (the environment's step)."""
        import pybullet_data

        self._pb, self._cid, self.config, self._step = pb, client, config, on_step
        pb.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
        self.body = pb.loadURDF(
            URDF,
            [config.base[0], config.base[1], 0.0],
            pb.getQuaternionFromEuler([0.0, 0.0, config.base_yaw]),
            useFixedBase=True,
            physicsClientId=client,
        )
        info = [pb.getJointInfo(self.body, j, physicsClientId=client) for j in ARM_JOINTS]
        self.lower = [float(i[8]) for i in info]
        self.upper = [float(i[9]) for i in info]
        for finger in FINGERS:
            pb.changeDynamics(
                self.body,
                finger,
                lateralFriction=config.finger_friction,
                spinningFriction=50.0,
                physicsClientId=client,
            )
        # The two fingers move as one mechanism (as the real hand's do): a gear couples them, so a
        # held block cannot slide sideways between them while their motors squeeze it.
        gear = pb.createConstraint(
            self.body,
            FINGERS[0],
            self.body,
            FINGERS[1],
            jointType=pb.JOINT_GEAR,
            jointAxis=[1, 0, 0],
            parentFramePosition=[0, 0, 0],
            childFramePosition=[0, 0, 0],
            physicsClientId=client,
        )
        pb.changeConstraint(gear, gearRatio=-1, erp=0.1, maxForce=50, physicsClientId=client)
        self.reset_joints(HOME, config.finger_open)
        self.hold(HOME)
        self.set_fingers(config.finger_open)

    def go_home(self) -> None:
        """Stand at the waiting pose: hand down above config.home (no dynamics; right after loading)."""
        c = self.config
        pos = (c.base[0] + c.home[0], c.base[1] + c.home[1], c.home[2])
        q = self.solve(HandPose(pos, math.atan2(c.home[1], c.home[0])), HOME) or HOME
        self.reset_joints(q, c.finger_open)
        self.hold(q)

    # ----- state -----
    def joints(self) -> Joints:
        """The arm's seven joint angles (rad)."""
        states = self._pb.getJointStates(self.body, ARM_JOINTS, physicsClientId=self._cid)
        return tuple(float(s[0]) for s in states)

    def reset_joints(self, q: Sequence[float], fingers: float | None = None) -> None:
        """Set the joint angles directly (no dynamics): for planning checks and the initial pose."""
        for j, v in zip(ARM_JOINTS, q):
            self._pb.resetJointState(self.body, j, v, 0.0, physicsClientId=self._cid)
        if fingers is not None:
            for f in FINGERS:
                self._pb.resetJointState(self.body, f, fingers, 0.0, physicsClientId=self._cid)

    def finger_opening(self) -> float:
        """The distance between the two finger pads' joints (m): 2 x each finger's travel."""
        states = self._pb.getJointStates(self.body, FINGERS, physicsClientId=self._cid)
        return float(states[0][0] + states[1][0])

    def hand_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The grasp point's world position and orientation quaternion (x, y, z, w)."""
        s = self._pb.getLinkState(
            self.body, GRASP_LINK, computeForwardKinematics=True, physicsClientId=self._cid
        )
        return np.array(s[4]), np.array(s[5])

    # ----- kinematics -----
    def solve(self, pose: HandPose, seed: Sequence[float], tolerance: float = 0.003) -> Joints | None:
        """Joint angles putting the grasp point at `pose` (refined from `seed`), or None if out of reach.

        Call inside a planning section (begin_plan .. end_plan): it sets the kinematic state.
        """
        orn = down_quat(self._pb, pose.yaw)
        c = self.config
        # the null space pulls towards the folded arm turned to face the point, elbow up
        facing = _wrap(math.atan2(pose.position[1] - c.base[1], pose.position[0] - c.base[0]) - c.base_yaw)
        wrist = HOME[6] + _wrap(facing - pose.yaw)
        rest = [
            float(np.clip(facing, self.lower[0], self.upper[0])),
            HOME[1],
            0.0,
            HOME[3],
            0.0,
            HOME[5],
            float(np.clip(wrist, self.lower[6], self.upper[6])),
        ]
        ranges = [h - lo for lo, h in zip(self.lower, self.upper)]
        for start in (tuple(rest), tuple(seed)):
            q = self._refine(pose.position, orn, start, rest, ranges, tolerance)
            if q is not None:
                return q
        return None

    def _refine(
        self,
        position: Vec3,
        orn: tuple[float, float, float, float],
        start: Joints,
        rest: list[float],
        ranges: list[float],
        tolerance: float,
    ) -> Joints | None:
        """Damped-least-squares IK iterated from `start` (null space towards `rest`); None if it misses."""
        pb, cid = self._pb, self._cid
        q: Joints = start
        self.reset_joints(q)
        for _ in range(4):
            sol = pb.calculateInverseKinematics(
                self.body,
                GRASP_LINK,
                list(position),
                list(orn),
                lowerLimits=self.lower,
                upperLimits=self.upper,
                jointRanges=ranges,
                restPoses=rest,
                maxNumIterations=100,
                residualThreshold=1e-5,
                physicsClientId=cid,
            )
            q = tuple(float(np.clip(v, lo, h)) for v, lo, h in zip(sol[:7], self.lower, self.upper))
            self.reset_joints(q)
            pos, quat = self.hand_pose()
            turn = abs(float(np.dot(quat, orn)))
            if np.linalg.norm(pos - np.array(position)) < tolerance and turn > 0.9995:
                return q
        return None

    # ----- motion (simulated) -----
    def hold(self, q: Sequence[float]) -> None:
        """Command the joint motors to hold angles `q`."""
        self._pb.setJointMotorControlArray(
            self.body,
            ARM_JOINTS,
            self._pb.POSITION_CONTROL,
            targetPositions=list(q),
            forces=list(ARM_FORCES),
            positionGains=[0.25] * 7,
            physicsClientId=self._cid,
        )

    def follow(self, path: Sequence[Joints], seconds_each: Sequence[float], dt: float) -> int:
        """Track a joint-space path (linear between waypoints) in simulated time; the steps taken.

        `seconds_each[i]` (s) is the least time for the segment into waypoint i+1 (the joint
        speed limit config.joint_speed may stretch it); `dt` the physics time step (s).
        """
        steps = 0
        for (a, b), least in zip(zip(path[:-1], path[1:]), seconds_each):
            qa, qb = np.array(a), np.array(b)
            seconds = max(float(np.max(np.abs(qb - qa))) / self.config.joint_speed, least, dt)
            n = max(1, int(math.ceil(seconds / dt)))
            for k in range(1, n + 1):
                self.hold(qa + (qb - qa) * (k / n))
                self._step()
            steps += n
        steps += self.converge(path[-1])
        return steps

    def converge(self, q: Sequence[float], tol: float = 0.002, cap: int = 120) -> int:
        """Hold `q` and step until the joints are within `tol` rad of it (at most `cap` steps)."""
        self.hold(q)
        target = np.array(q)
        for n in range(cap):
            if float(np.max(np.abs(np.array(self.joints()) - target))) < tol:
                return n
            self._step()
        return cap

    def set_fingers(self, each: float) -> None:
        """Command both fingers to `each` m of travel (0 closed, 0.04 open) with the force limit."""
        self._pb.setJointMotorControlArray(
            self.body,
            FINGERS,
            self._pb.POSITION_CONTROL,
            targetPositions=[each, each],
            forces=[self.config.finger_force] * 2,
            physicsClientId=self._cid,
        )

    def move_fingers(self, each: float, steps: int) -> int:
        """Drive the fingers to `each` m for `steps` physics steps (closing stops on the block)."""
        self.set_fingers(each)
        for _ in range(steps):
            self._step()
        return steps

    # ----- planning helpers (kinematic only) -----
    def begin_plan(self) -> tuple[list[float], list[float]]:
        """Remember the true joint state (arm and fingers) before borrowing the kinematics for checks."""
        states = self._pb.getJointStates(self.body, ARM_JOINTS + FINGERS, physicsClientId=self._cid)
        return [float(s[0]) for s in states], [float(s[1]) for s in states]

    def end_plan(self, saved: tuple[list[float], list[float]]) -> None:
        """Give back the joint state (angles and velocities) taken by begin_plan."""
        for j, p, v in zip(ARM_JOINTS + FINGERS, *saved):
            self._pb.resetJointState(self.body, j, p, v, physicsClientId=self._cid)

    def pose_fingers(self, each: float) -> None:
        """Set both fingers' travel (m) kinematically, for a check inside begin_plan .. end_plan."""
        for f in FINGERS:
            self._pb.resetJointState(self.body, f, each, 0.0, physicsClientId=self._cid)

    def touching(self, bodies: Sequence[int], margin: float) -> list[int]:
        """Those of `bodies` within `margin` m of any link of the arm in its current kinematic state."""
        pb, cid = self._pb, self._cid
        return [b for b in bodies if pb.getClosestPoints(self.body, b, margin, physicsClientId=cid)]

    def contacts(self, body: int, link: int) -> int:
        """Number of contact points between one link of the arm and `body` (after the last step)."""
        return len(
            self._pb.getContactPoints(self.body, body, linkIndexA=link, physicsClientId=self._cid) or ()
        )

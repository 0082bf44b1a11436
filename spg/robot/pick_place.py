"""PandaPlacer: the arm picks a block from where it lies and puts it on its target, in physics.

One placement: rise to a transit height above everything standing between the block and its
target, go over the block, down to an approach height, slowly down around it, close the fingers
(the grasp holds by friction), lift, carry it across at the transit height, down to its target
(yaw aligned with the lattice), open the fingers, retreat upwards; the environment then settles.
Every waypoint of the plan is checked against the scene first (the arm and the block it holds
may not come near a block they are not handling), so the arm never sweeps through what is built.
A failed grasp or a dropped block is retried once from where the block lies, then reported as
an error naming the block.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from spg.core.types import Vec3
from spg.lang.errors import ExecutionError
from spg.robot.collision import HELD_SHRINK, Grip, Plan, SceneCheck
from spg.robot.config import RobotConfig
from spg.robot.panda import FINGERS, HandPose, Joints, PandaArm
from spg.robot.routes import Waypoint, arc, hand_over, hand_yaw, segment, wrap, yaw_choices, yaw_of
from spg.robot.workspace import reach_ring
from spg.world.bullet import import_pybullet
from spg.world.tabletop import TabletopEnv

FrameHook = Callable[[TabletopEnv], None]


class RobotError(ExecutionError):
    """The arm could not do a placement (grasp failed twice, out of reach, no collision-free path)."""


class _Attempt(Exception):
    """One attempt failed; the reason is the message. Retried once."""


@dataclass(frozen=True)
class CarryRecord:
    """What the arm did for one placement: the grasp, its duration in simulated seconds."""

    object_id: int
    target: Vec3
    grasp: dict[str, object]
    duration_s: float


class PandaPlacer:
    """A Franka Panda that picks and places blocks for a TabletopEnv (spg.world.placer.Placer)."""

    name = "panda"

    def __init__(
        self,
        config: RobotConfig = RobotConfig(),
        on_frame: FrameHook | None = None,
        frame_every: int = 24,
        on_step: FrameHook | None = None,
    ):
        """`on_frame(env)` is called every `frame_every` physics steps (e.g. to record a video),
        `on_step(env)` after every one (e.g. a replay recorder)."""
        self.config = config
        self.on_step = on_step
        self.on_frame = on_frame
        self.frame_every = frame_every
        self.records: list[CarryRecord] = []
        self._arm: PandaArm | None = None
        self._env: TabletopEnv | None = None
        self._check: SceneCheck | None = None
        self._steps = 0
        self._release_above = 0.0
        self._aim: tuple[Vec3, float] | None = None

    def own_bodies(self) -> tuple[int, ...]:
        """The arm's PyBullet bodies: what a camera image filters out as the robot itself."""
        return () if self._arm is None else (self._arm.body,)

    def aim(self, position: Vec3, yaw: float) -> None:
        """Grasp the next block carried at this pose (its perceived centre, m, and yaw, rad), not at the
        simulator's: the first grasp of the next `carry` is planned there (a retry, after the fingers
        felt a miss, from where the block then lies)."""
        self._aim = (position, yaw)

    # ----- Placer protocol -----
    def attach(self, env: TabletopEnv) -> None:
        """Load the arm into the freshly reset world; forget earlier records."""
        pb, cid = import_pybullet(), env.client
        assert cid is not None
        self._env = env
        env.step_hook = self.on_step
        self._arm = PandaArm(pb, cid, self.config, lambda: self._step(env))
        self._arm.go_home()
        self._check = SceneCheck(env, self._arm, self.config.check_margin)
        self.records = []

    def carry(self, env: TabletopEnv, obj_id: int, target: Vec3) -> None:
        """Pick block `obj_id` where it lies and put it at `target`; record the grasp and the time."""
        arm = self._arm_of(env)
        start = env.steps_simulated
        for problem in (
            self._reach_problem(env, obj_id, env.position(obj_id), "lies"),
            self._reach_problem(env, obj_id, target, "has its target"),
        ):
            if problem:
                raise RobotError(problem)
        reasons: list[str] = []
        grasp: dict[str, object] = {}
        for attempt in (1, 2):
            try:
                problem = self._reach_problem(env, obj_id, env.position(obj_id), "now lies")
                if problem:
                    raise _Attempt(problem)
                grasp = self._pick(env, obj_id, target)
                self._put(env, obj_id, target)
                grasp.update(ok=True, attempts=attempt, first_try=attempt == 1)
                if reasons:
                    grasp["retried_after"] = reasons[0]
                break
            except _Attempt as err:
                reasons.append(str(err))
                self._recover(env, arm)
        else:
            duration = (env.steps_simulated - start) * env.config.time_step
            self.records.append(
                CarryRecord(obj_id, target, {"ok": False, "attempts": 2, "reasons": reasons}, duration)
            )
            raise RobotError(f"the panda could not move block {obj_id}: " + "; then ".join(reasons))
        env.settle()
        duration = (env.steps_simulated - start) * env.config.time_step
        self.records.append(CarryRecord(obj_id, target, grasp, duration))

    # ----- internals -----
    def _arm_of(self, env: TabletopEnv) -> PandaArm:
        """The arm attached to `env` (reset attaches it)."""
        if self._arm is None or self._env is not env:
            raise RuntimeError("PandaPlacer used before the environment was reset with it")
        return self._arm

    def _check_of(self) -> SceneCheck:
        """The collision checker of the attached environment."""
        if self._check is None:
            raise RuntimeError("PandaPlacer used before the environment was reset with it")
        return self._check

    def _step(self, env: TabletopEnv) -> None:
        """One physics step; a frame for the recorder every frame_every steps."""
        env.step()
        self._steps += 1
        if self.on_frame is not None and self._steps % self.frame_every == 0:
            self.on_frame(env)

    def _reach_problem(self, env: TabletopEnv, obj_id: int, where: Vec3, what: str) -> str:
        """A clear message when a block or its target is out of the arm's ring or too high ("" if not)."""
        c = self.config
        top = where[2] + env.config.edge / 2
        ring = dataclasses.replace(reach_ring(c), margin=0.0)
        if not ring(where[0], where[1]) or top - c.grasp_depth > c.max_hand_height:
            return (
                f"block {obj_id} {what} at ({where[0]:.3f}, {where[1]:.3f}, {where[2]:.3f}), out of the "
                f"arm's reach ({c.reach_inner:.2f}-{c.reach_outer:.2f} m from its base, not behind it, grasp "
                f"points up to {c.max_hand_height:.2f} m high)"
            )
        return ""

    def _others(self, env: TabletopEnv, obj_id: int) -> list[int]:
        """Bodies of every block but `obj_id`."""
        return [env.body_of(s.id) for s in env.specs if s.id != obj_id]

    def _transit(
        self,
        env: TabletopEnv,
        obj_id: int,
        hand: np.ndarray,
        end: tuple[float, float],
        yaw_a: float,
        yaw_b: float,
        floor_end: float,
    ) -> list[Waypoint]:
        """From the hand up and around the base to above `end`, following what stands below.

        Each waypoint's grasp-point height carries a held block `clearance` above every block
        (but `obj_id`) within 14 cm of it, and above every tall block the forearm passes over
        there (in the waypoint's shadow, spg.robot.workspace.ReachRing.shadowed); a running
        maximum over the neighbouring waypoints keeps the path from dipping beside a tower; it
        ends no lower than `floor_end` (m).
        """
        e, c, ring = env.config.edge, self.config, reach_ring(self.config)
        here = (float(hand[0]), float(hand[1]), float(hand[2]))
        arc = self._arc(here, (end[0], end[1], here[2]), yaw_a, yaw_b, c.hand_speed)
        pts = np.array([here[:2]] + [w[0][:2] for w in arc])
        rel = pts - np.array(c.base)
        r = np.maximum(np.hypot(rel[:, 0], rel[:, 1]), 1e-9)
        ux, uy = rel[:, 0] / r, rel[:, 1] / r
        tops = np.zeros(len(pts))
        for spec in env.specs:
            if spec.id == obj_id:
                continue
            q = env.position(spec.id)
            near = np.hypot(pts[:, 0] - q[0], pts[:, 1] - q[1]) < 0.14
            if q[2] > ring.shadow_height:
                qx, qy = q[0] - c.base[0], q[1] - c.base[1]
                along = qx * ux + qy * uy
                lateral = np.abs(qx * uy - qy * ux)
                near |= (along < r) & (along >= r - ring.shadow_depth) & (lateral < ring.shadow_half_width)
            tops[near] = np.maximum(tops[near], q[2] + e / 2)
        need = tops + c.clearance + e - c.grasp_depth
        need[-1] = max(need[-1], floor_end)
        k = 3
        height = np.array([need[max(0, i - k) : i + k + 1].max() for i in range(len(need))])
        height = np.minimum(height, c.max_hand_height + e)
        route = self._rise(hand, yaw_a, float(height[0]))
        start = max(here[2], float(height[0]))
        for i, (pos, yaw, speed) in enumerate(arc, start=1):
            z = float(height[i]) if i < len(arc) else float(height[-1])
            if i == 1:
                z = max(z, min(start, z + 0.05))
            route.append(((pos[0], pos[1], z), yaw, speed))
        return route

    def _segment(self, a: Vec3, b: Vec3, yaw_a: float, yaw_b: float, speed: float) -> list[Waypoint]:
        """Straight-line waypoints (spg.robot.routes.segment)."""
        return segment(a, b, yaw_a, yaw_b, speed)

    def _arc(self, a: Vec3, b: Vec3, yaw_a: float, yaw_b: float, speed: float) -> list[Waypoint]:
        """Waypoints around this arm's base (spg.robot.routes.arc)."""
        return arc(self.config.base, self.config.base_yaw, a, b, yaw_a, yaw_b, speed)

    def _yaw_choices(self, base_yaw: float, at: Vec3 | np.ndarray) -> list[float]:
        """Hand yaws over `at` for a block turned `base_yaw` (spg.robot.routes.yaw_choices)."""
        return yaw_choices(self.config.base, base_yaw, at)

    def _hand_over(self, target: Vec3, yaw: float, local: tuple[float, float]) -> tuple[float, float]:
        """Where the grasp point goes (spg.robot.routes.hand_over)."""
        return hand_over(target, yaw, local)

    def _rise(self, hand: np.ndarray, yaw: float, h: float) -> list[Waypoint]:
        """Straight up from the hand's position to height `h` (nothing if it is that high already)."""
        if float(hand[2]) >= h:
            return []
        here = (float(hand[0]), float(hand[1]), float(hand[2]))
        return self._segment(here, (here[0], here[1], h), yaw, yaw, self.config.hand_speed)

    def _pick(self, env: TabletopEnv, obj_id: int, target: Vec3) -> dict[str, object]:
        """Go to the block, grasp it, lift it to the transit height; the grasp's details.

        The grip is chosen for the target: centred on the block if the hand can then set it down
        there, else off-centre along the hand's thin side (config.grip_shift) so that the hand,
        wider than a block, keeps clear of a taller neighbour of the target.
        """
        arm, c, e = self._arm_of(env), self.config, env.config.edge
        check = self._check_of()
        if self._aim is not None:  # where the camera saw it (spg.perception.acting)
            p, block_yaw = self._aim
            self._aim = None
        else:
            pose = env.pose(obj_id)
            block_yaw, upright = yaw_of(pose.orientation)
            if not upright:
                raise _Attempt(f"block {obj_id} lies tilted: no top-down grasp")
            p = pose.position
        top = p[2] + e / 2
        grasp_z = top - c.grasp_depth
        hand, hquat = arm.hand_pose()
        hyaw = hand_yaw(hquat)
        appr = top + c.approach
        body = env.body_of(obj_id)
        plan = None
        for shift in self._grip_shifts(env, obj_id, target):
            for yaw in self._yaw_choices(block_yaw, p):
                gx, gy = self._hand_over(p, yaw, (shift, 0.0))
                route = self._transit(env, obj_id, hand, (gx, gy), hyaw, yaw, appr)
                h = route[-1][0][2]
                route += self._segment((gx, gy, h), (gx, gy, appr), yaw, yaw, c.hand_speed)
                route += self._segment((gx, gy, appr), (gx, gy, grasp_z), yaw, yaw, c.slow_speed)
                plan = check.plan(route, {body})
                if plan is not None:
                    break
            if plan is not None:
                break
        if plan is None:
            raise _Attempt(
                f"no collision-free way to grasp block {obj_id} at ({p[0]:.3f}, {p[1]:.3f}): {check.why}"
            )
        arm.set_fingers(c.finger_open)
        arm.follow(plan.path, plan.seconds, env.config.time_step)
        arm.move_fingers(0.0, 50)
        opening = arm.finger_opening()
        touching = [arm.contacts(body, f) for f in FINGERS]
        info: dict[str, object] = {
            "yaw_deg": round(math.degrees(yaw), 1),
            "finger_opening_mm": round(1000 * opening, 1),
            "finger_contacts": touching,
            "off_centre_mm": round(1000 * shift, 1),
        }
        if min(touching) == 0 or opening < 0.8 * e:
            raise _Attempt(
                f"grasp of block {obj_id} missed (fingers closed to {1000 * opening:.0f} mm, contacts {touching})"
            )
        z0 = env.position(obj_id)[2]
        grip = self._grip_frame(env, obj_id)
        info["turned_in_fingers_deg"] = round(
            math.degrees(wrap(grip.rel + math.pi / 4) % (math.pi / 2) - math.pi / 4), 1
        )
        lift = self._segment((gx, gy, grasp_z), (gx, gy, min(appr, h)), yaw, yaw, c.slow_speed)
        lift += self._segment(lift[-1][0], (gx, gy, h), yaw, yaw, c.hand_speed)
        up = check.plan(lift, {body}, obj_id, grip) or check.plan(lift, {body})
        if up is None:
            raise _Attempt(f"no collision-free way to lift block {obj_id}: {check.why}")
        arm.follow(up.path, up.seconds, env.config.time_step)
        if env.position(obj_id)[2] - z0 < 0.5 * (h - grasp_z):
            raise _Attempt(f"block {obj_id} slipped out of the fingers while lifting")
        return info

    def _grip_shifts(self, env: TabletopEnv, obj_id: int, target: Vec3) -> list[float]:
        """Grip offsets (m, block centre from the grasp point along the hand's x axis) to try, best first.

        Centred first if the hand holding the block so can set it down at `target` (a dry run of
        the descent from the approach height, for every lattice yaw); else the shifted grips
        that can, then centred (the put will say what blocks it).
        """
        arm, c, e = self._arm_of(env), self.config, env.config.edge
        offset = e / 2 - c.grasp_depth
        d = c.grip_shift
        fits: list[float] = []
        for shift in (0.0, d, -d):
            grip = Grip(0.0, offset, (shift, 0.0))
            for yaw in self._yaw_choices(0.0, target):
                tx, ty = self._hand_over(target, yaw, grip.local)
                appr = target[2] + e / 2 + c.approach + offset
                saved = arm.begin_plan()
                start = arm.solve(HandPose((tx, ty, appr), yaw), arm.joints())
                arm.end_plan(saved)
                if start is not None and self._descent(env, obj_id, target, yaw, grip, start):
                    fits.append(shift)
                    break
            if fits == [0.0]:
                return fits
        return fits + [0.0] if 0.0 not in fits else fits

    def _grip_frame(self, env: TabletopEnv, obj_id: int) -> Grip:
        """How the hand holds the block now (measured from the simulated poses)."""
        hand, hquat = self._arm_of(env).hand_pose()
        hyaw = hand_yaw(hquat)
        block_yaw, _ = yaw_of(env.pose(obj_id).orientation)
        at = env.position(obj_id)
        dx, dy = at[0] - hand[0], at[1] - hand[1]
        local = (math.cos(hyaw) * dx + math.sin(hyaw) * dy, -math.sin(hyaw) * dx + math.cos(hyaw) * dy)
        return Grip(wrap(block_yaw - hyaw), float(hand[2] - at[2]), local)

    def _put(self, env: TabletopEnv, obj_id: int, target: Vec3) -> None:
        """Carry the held block over its target, lower it (lattice-aligned), let go, retreat.

        Two stages: across to the approach height over the target; there the grip is measured
        again (a block may turn a little in the fingers on the way) and the hand corrects its
        yaw and position on the way down.
        """
        arm, c, e = self._arm_of(env), self.config, env.config.edge
        check = self._check_of()
        body = env.body_of(obj_id)
        hand, hquat = arm.hand_pose()
        hyaw = hand_yaw(hquat)
        grip = self._grip_frame(env, obj_id)
        low = target[2] + e / 2 + c.approach + grip.offset
        plan = None
        # beside a taller neighbour the hand (wider than a block) stops higher and lets go higher
        for appr in (low, *np.arange(low + 0.03, c.max_hand_height + 0.01, 0.03)):
            for yaw in self._yaw_choices(-grip.rel, target):
                tx, ty = self._hand_over(target, yaw, grip.local)
                route = self._transit(env, obj_id, hand, (tx, ty), hyaw, yaw, appr)
                h = route[-1][0][2]
                route += self._segment((tx, ty, h), (tx, ty, appr), yaw, yaw, c.hand_speed)
                plan = check.plan(route, {body}, obj_id, grip)
                if plan is not None and self._descent(env, obj_id, target, yaw, grip, plan.path[-1]):
                    break
                plan = None
            if plan is not None:
                break
        if plan is None:
            raise RobotError(
                f"no collision-free way to put block {obj_id} at {tuple(round(v, 3) for v in target)}: {check.why}"
            )
        arm.follow(plan.path, plan.seconds, env.config.time_step)
        arm.converge(plan.path[-1], tol=0.0005, cap=48)
        if (
            np.linalg.norm(
                np.array(env.position(obj_id)) - np.array((target[0], target[1], appr - grip.offset))
            )
            > 0.5 * e
        ):
            raise _Attempt(f"block {obj_id} dropped on the way to its target")
        grip = self._grip_frame(env, obj_id)
        _, hquat = arm.hand_pose()
        yaw = min(
            (wrap(-grip.rel + k * math.pi / 2) for k in range(4)),
            key=lambda y: abs(wrap(y - hand_yaw(hquat))),
        )
        down = self._descent(env, obj_id, target, yaw, grip, arm.joints())
        if down is None:
            raise RobotError(
                f"no collision-free way to put block {obj_id} at {tuple(round(v, 3) for v in target)}: {check.why}"
            )
        arm.follow(down.path, down.seconds, env.config.time_step)
        arm.converge(down.path[-1], tol=0.0005, cap=48)
        hand_now = arm.hand_pose()[0]
        release = np.array((target[0], target[1], target[2] + self._release_above))
        if np.linalg.norm(np.array(env.position(obj_id)) - release) > 0.4 * e:
            raise _Attempt(f"block {obj_id} dropped on the way to its target")
        arm.move_fingers(self._release_open(e, grip), 30)
        here = (float(hand_now[0]), float(hand_now[1]), float(hand_now[2]))
        back = self._segment(
            here, (here[0], here[1], target[2] + e + c.approach + grip.offset), yaw, yaw, c.slow_speed
        )
        up = check.plan(back, {body, *self._others(env, obj_id)})
        if up is not None:
            arm.follow(up.path, up.seconds, env.config.time_step)

    def _release_open(self, edge: float, grip: Grip) -> float:
        """Each finger's travel (m) to let the held block go: 5 mm clear of it, no wider (neighbours).

        A block held turned (by `grip.rel`) spans more than its edge between the fingers.
        """
        turn = grip.rel % (math.pi / 2)
        span = HELD_SHRINK * edge * (abs(math.cos(turn)) + abs(math.sin(turn)))
        return min(self.config.finger_open, span + 0.005)

    def _descent(
        self, env: TabletopEnv, obj_id: int, target: Vec3, yaw: float, grip: Grip, start: Joints
    ) -> Plan | None:
        """A checked straight descent from the approach height to the release point (a little higher
        if the hand would otherwise touch a neighbour), from joint angles `start`, hand turned `yaw`
        (rad), the block held as `grip` says; sets the release height it found."""
        arm, c, e = self._arm_of(env), self.config, env.config.edge
        saved = arm.begin_plan()
        arm.reset_joints(start)
        here = arm.hand_pose()[0]
        arm.end_plan(saved)
        tx, ty = self._hand_over(target, yaw, grip.local)
        appr = max(target[2] + e / 2 + c.approach + grip.offset, float(here[2]))
        for lift in (0.0, 0.01, 0.02, 0.03, *np.arange(0.045, 0.23, 0.015)):
            z = target[2] + grip.offset + c.release_gap + lift
            if z > appr:
                break
            route = self._segment(
                (float(here[0]), float(here[1]), float(here[2])), (tx, ty, appr), yaw, yaw, c.slow_speed
            )
            route += self._segment((tx, ty, appr), (tx, ty, z), yaw, yaw, c.slow_speed)
            plan = self._check_of().plan(
                route, {env.body_of(obj_id)}, obj_id, grip, start=start, fingers=self._release_open(e, grip)
            )
            if plan is not None:
                self._release_above = c.release_gap + lift
                return plan
        return None

    def _recover(self, env: TabletopEnv, arm: PandaArm) -> None:
        """After a failed attempt: open the fingers and rise straight up, ready to try again."""
        c, e = self.config, env.config.edge
        arm.move_fingers(c.finger_open, 30)
        hand, hquat = arm.hand_pose()
        here = (float(hand[0]), float(hand[1]), float(hand[2]))
        yaw = hand_yaw(hquat)
        route = self._segment(here, (here[0], here[1], here[2] + 2 * e), yaw, yaw, c.slow_speed)
        plan = self._check_of().plan(route, set(self._others(env, -1)))
        if plan is not None:
            arm.follow(plan.path, plan.seconds, env.config.time_step)
        env.settle()

"""A kinematic stand-in for the Panda, its collision check and the table, for PandaPlacer's decisions.

The placer talks to three things: the arm (spg.robot.panda.PandaArm), the scene check
(spg.robot.collision.SceneCheck) and the environment (spg.world.tabletop.TabletopEnv). Here the
arm's "joint angles" are the grasp point's pose itself (x, y, z, yaw, 0, 0, 0), so a plan is its
waypoints; the fingers close on a block only if one lies between them (else on air, opening 0,
no contacts); a held block moves with the hand unless it is slippery or set to drop; let go, it
falls onto what is below it. The check refuses a waypoint where the hand (a box 6.8 cm along its
x axis, the fingers' width along y, from 1 cm below the grasp point up) or the held block meets a
block it does not handle. Every command is logged in `log`, in order, so a test can read what the
arm did and when. No physics engine: a test runs in milliseconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from spg.core.types import BlockSpec, Pose
from spg.robot.collision import HELD_SHRINK, NO_GRIP, Grip, Plan
from spg.robot.config import RobotConfig
from spg.world.bullet import import_pybullet
from spg.world.config import WorldConfig

HAND_HALF_X = 0.034  # half the hand's width along its x axis (wider than half a block)
PAD = 0.01  # finger thickness outside their travel


def quat(yaw: float, tilt: float = 0.0) -> tuple[float, float, float, float]:
    """A block's orientation: turned `yaw` about z (and tipped `tilt` about x)."""
    return tuple(import_pybullet().getQuaternionFromEuler([tilt, 0.0, yaw]))  # type: ignore[return-value]


@dataclass
class Block:
    x: float
    y: float
    z: float
    yaw: float = 0.0
    tilt: float = 0.0


@dataclass
class FakeTable:
    """What the placer reads of the environment: blocks' poses, bodies, steps, settling."""

    blocks: dict[int, Block]
    config: WorldConfig = field(default_factory=WorldConfig)
    log: list[tuple[object, ...]] = field(default_factory=list)
    steps_simulated: int = 0
    client: int | None = 0
    step_hook: object = None

    @property
    def specs(self) -> list[BlockSpec]:
        return [BlockSpec(i, "red", "cube", self.position(i)) for i in sorted(self.blocks)]

    def body_of(self, obj_id: int) -> int:
        return 100 + obj_id

    def object_of(self, body: int) -> int:
        return body - 100

    def position(self, obj_id: int) -> tuple[float, float, float]:
        b = self.blocks[obj_id]
        return (b.x, b.y, b.z)

    def pose(self, obj_id: int) -> Pose:
        b = self.blocks[obj_id]
        return Pose((b.x, b.y, b.z), quat(b.yaw, b.tilt))

    def step(self) -> None:
        self.steps_simulated += 1

    def settle(self, max_steps: int | None = None) -> int:
        self.log.append(("settle",))
        self.steps_simulated += 10
        return 10

    def support(self, obj_id: int) -> float:
        """The centre height a block falls to where it is: on the table or the highest block below."""
        e, b = self.config.edge, self.blocks[obj_id]
        z = e / 2
        for i, o in self.blocks.items():
            if i != obj_id and abs(o.x - b.x) < e and abs(o.y - b.y) < e and o.z < b.z:
                z = max(z, o.z + e)
        return z


class FakeArm:
    """The arm: joints are the grasp point's (x, y, z, yaw); fingers close on what is between them."""

    body = 7

    def __init__(self, table: FakeTable, config: RobotConfig = RobotConfig(), at=(0.3, -0.3, 0.3, 0.0)):
        self.table, self.config = table, config
        self.q: tuple[float, ...] = (*at, 0.0, 0.0, 0.0)
        self.travel = config.finger_open
        self.held: int | None = None
        self.grip_at: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self.touch = [0, 0]
        self.slippery: set[int] = set()
        self.drop_on_follow: int | None = None  # let go of the held block on this follow (counted from 1)
        self.snatch: tuple[float, float] | None = (
            None  # the block between the fingers moves so before closing
        )
        self.closes_to: float | None = None  # the opening the fingers stop at on a block (default: its edge)
        self.unreachable: object = None  # a predicate on (x, y, z) the solver cannot reach
        self.touch_on_close: list[int] | None = None  # the contact counts closing on a block (default [1, 1])
        self.drift: dict[
            int, tuple[float, float, float]
        ] = {}  # follow number -> the held block's turn in the grip
        self.follows = 0
        self.planning = 0

    @property
    def log(self) -> list[tuple[object, ...]]:
        return self.table.log

    def joints(self) -> tuple[float, ...]:
        return self.q

    def reset_joints(self, q, fingers=None) -> None:
        assert len(q) == 7, q
        self.q = tuple(q)

    def hand_pose(self) -> tuple[np.ndarray, np.ndarray]:
        return np.array(self.q[:3]), np.array(
            import_pybullet().getQuaternionFromEuler([math.pi, 0.0, self.q[3]])
        )

    def solve(self, pose, seed, tolerance: float = 0.003):
        assert len(seed) == 7, seed  # IK is seeded with the joint angles it starts from
        x, y, z = pose.position
        if callable(self.unreachable) and self.unreachable(x, y, z):
            return None
        return (x, y, z, pose.yaw, 0.0, 0.0, 0.0)

    def begin_plan(self):
        self.planning += 1
        return (self.q, self.travel)

    def end_plan(self, saved) -> None:
        self.planning -= 1
        self.q, self.travel = saved

    def pose_fingers(self, each: float) -> None:
        self.travel = each

    def go_home(self) -> None:
        self.log.append(("home",))

    def _carry_held(self) -> None:
        if self.held is None or self.held in self.slippery:
            return
        lx, ly, dz, rel = self.grip_at
        x, y, z, yaw = self.q[:4]
        b = self.table.blocks[self.held]
        b.x, b.y = x + math.cos(yaw) * lx - math.sin(yaw) * ly, y + math.sin(yaw) * lx + math.cos(yaw) * ly
        b.z, b.yaw = z - dz, yaw + rel

    def follow(self, path, seconds_each, dt: float) -> int:
        assert dt > 0 and len(seconds_each) == len(path) - 1, (dt, len(seconds_each), len(path))
        self.follows += 1
        self.log.append(("follow", [tuple(q[:4]) for q in path], list(seconds_each), dt))
        for q in path:
            self.q = tuple(q)
            self.table.step()
            self._carry_held()
        if self.follows in self.drift and self.held is not None:
            dx, dy, turn = self.drift[self.follows]
            lx, ly, dz, rel = self.grip_at
            self.grip_at = (lx + dx, ly + dy, dz, rel + turn)
            self._carry_held()
        if self.follows == self.drop_on_follow and self.held is not None:
            self._let_go()
        return len(path)

    def converge(self, q, tol: float = 0.002, cap: int = 120) -> int:
        assert len(q) == 7 and tol > 0 and cap > 0, (q, tol, cap)
        self.log.append(("converge", tuple(q[:4]), tol, cap))
        self.q = tuple(q)
        self._carry_held()
        return 0

    def set_fingers(self, each: float) -> None:
        assert 0.0 <= each <= 0.04, each
        self.log.append(("set_fingers", each))
        self.travel = each

    def _between(self) -> int | None:
        """The block between the open fingers, if any."""
        e = self.table.config.edge
        x, y, z, yaw = self.q[:4]
        for i, b in self.table.blocks.items():
            dx, dy = b.x - x, b.y - y
            lx, ly = math.cos(yaw) * dx + math.sin(yaw) * dy, -math.sin(yaw) * dx + math.cos(yaw) * dy
            if abs(lx) < e / 2 + 0.005 and abs(ly) < self.travel and abs(z - b.z) < e / 2:
                return i
        return None

    def _let_go(self) -> None:
        held, self.held, self.touch = self.held, None, [0, 0]
        if held is not None:
            self.table.blocks[held].z = self.table.support(held)

    def move_fingers(self, each: float, steps: int) -> int:
        assert 0.0 <= each <= 0.04 and steps > 0, (each, steps)
        self.log.append(("move_fingers", each, steps))
        for _ in range(steps):
            self.table.step()
        if each < self.travel:  # closing
            if self.snatch is not None and (i := self._between()) is not None:
                self.table.blocks[i].x += self.snatch[0]
                self.table.blocks[i].y += self.snatch[1]
                self.snatch = None
            i = self._between()
            if i is None:
                self.travel, self.touch = each, [0, 0]
                return steps
            e = self.table.config.edge
            self.travel = (self.closes_to if self.closes_to is not None else e) / 2
            self.touch, self.held = list(self.touch_on_close or [1, 1]), i
            b, (x, y, z, yaw) = self.table.blocks[i], self.q[:4]
            dx, dy = b.x - x, b.y - y
            lx, ly = math.cos(yaw) * dx + math.sin(yaw) * dy, -math.sin(yaw) * dx + math.cos(yaw) * dy
            self.grip_at = (lx, ly, z - b.z, b.yaw - yaw)
        else:
            self.travel = each
            self._let_go()
        return steps

    def finger_opening(self) -> float:
        return 2 * self.travel

    def contacts(self, body: int, link: int) -> int:
        if self.held is None or self.table.body_of(self.held) != body:
            return 0
        return self.touch[(9, 10).index(link)]


def _boxes_overlap(
    a: tuple[float, float, float, float], b: tuple[float, float, float, float], by: float
) -> bool:
    """Whether two axis-aligned boxes (x0, x1, y0, y1) overlap by more than `by` in both axes."""
    return min(a[1], b[1]) - max(a[0], b[0]) > by and min(a[3], b[3]) - max(a[2], b[2]) > by


class FakeCheck:
    """The scene check: a route is refused where the hand or the held block meets a block not handled."""

    def __init__(self, table: FakeTable, arm: FakeArm, margin: float = 0.002) -> None:
        self.table, self.arm, self.margin = table, arm, margin
        self.why = ""
        self.calls: list[dict[str, object]] = []
        self.veto: object = None  # (position, yaw, held) -> a reason to refuse that waypoint, or None
        self.veto_call: object = None  # (waypoints, held, fingers) -> a reason to refuse that plan, or None

    def _hand_hits(self, pos, yaw: float, fingers: float, bodies: list[int]) -> int | None:
        e, m = self.table.config.edge, self.margin
        half_y = fingers + PAD
        for body in bodies:
            b = self.table.blocks[self.table.object_of(body)]
            if b.z + e / 2 <= pos[2] - 0.01 - m:
                continue
            dx, dy = b.x - pos[0], b.y - pos[1]
            lx, ly = math.cos(yaw) * dx + math.sin(yaw) * dy, -math.sin(yaw) * dx + math.cos(yaw) * dy
            if abs(lx) < HAND_HALF_X + e / 2 + m and abs(ly) < half_y + e / 2 + m:
                return body
        return None

    def _held_hits(self, pos, yaw: float, grip: Grip, bodies: list[int]) -> bool:
        e = self.table.config.edge
        lx, ly = grip.local
        cx = pos[0] + math.cos(yaw) * lx - math.sin(yaw) * ly
        cy = pos[1] + math.sin(yaw) * lx + math.cos(yaw) * ly
        cz = pos[2] - grip.offset
        h = e * HELD_SHRINK
        for body in bodies:
            b = self.table.blocks[self.table.object_of(body)]
            if abs(b.z - cz) < e - 0.003 and _boxes_overlap(
                (cx - h, cx + h, cy - h, cy + h), (b.x - e / 2, b.x + e / 2, b.y - e / 2, b.y + e / 2), 0.003
            ):
                return True
        return False

    def plan(self, waypoints, ignore, held=None, grip: Grip = NO_GRIP, start=None, fingers=None):
        assert held is None or isinstance(held, int), held  # an object id, not a body or a grip
        assert isinstance(grip, Grip) and isinstance(ignore, set), (grip, ignore)
        self.calls.append(
            {
                "route": list(waypoints),
                "ignore": set(ignore),
                "held": held,
                "grip": grip,
                "start": start,
                "fingers": fingers,
            }
        )
        bodies = [self.table.body_of(i) for i in self.table.blocks if self.table.body_of(i) not in ignore]
        travel = self.arm.travel if fingers is None else fingers
        path = [tuple(start) if start is not None else self.arm.q]
        seconds = []
        prev = np.array(path[0][:3])
        self.why = ""
        if callable(self.veto_call) and (reason := self.veto_call(waypoints, held, fingers)):
            self.why = reason
            return None
        for pos, yaw, speed in waypoints:
            q = self.arm.solve(type("P", (), {"position": pos, "yaw": yaw})(), path[-1])
            if q is None:
                self.why = f"out of reach at {tuple(round(v, 3) for v in pos)}"
                return None
            if callable(self.veto) and (reason := self.veto(pos, yaw, held)):
                self.why = reason
                return None
            hit = self._hand_hits(pos, yaw, travel, bodies)
            if hit is not None:
                self.why = f"the arm would touch block {self.table.object_of(hit)}"
                return None
            if held is not None and self._held_hits(pos, yaw, grip, bodies):
                self.why = "the held block would hit another"
                return None
            path.append(q)
            seconds.append(float(np.linalg.norm(np.array(pos) - prev)) / speed)
            prev = np.array(pos)
        return Plan(path, seconds)


def rig(blocks: dict[int, Block], config: RobotConfig = RobotConfig(), at=(0.3, -0.3, 0.3, 0.0)):
    """A PandaPlacer wired to a fake table, arm and check (as `attach` would wire the real ones)."""
    from spg.robot.pick_place import PandaPlacer

    table = FakeTable(blocks)
    arm = FakeArm(table, config, at)
    check = FakeCheck(table, arm, config.check_margin)
    placer = PandaPlacer(config)
    placer._env, placer._arm, placer._check = table, arm, check  # type: ignore[assignment]
    return placer, table, arm, check

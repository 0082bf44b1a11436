"""Robots by name: what places the blocks (teleporting, or an arm) and where scenes must lie.

The CLI reads its `--robot` choices from ROBOTS (a core.registry.Registry); adding a robot is one
`ROBOTS.register(name, factory)` (docs/extending.md), and tests/robot/test_registry_robots.py runs it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from spg.core.errors import BadInputError
from spg.core.registry import Registry
from spg.core.types import Vec3
from spg.demos.episode import Region
from spg.world.placer import Placer, TeleportPlacer
from spg.world.tabletop import TabletopEnv

FrameHook = Callable[[TabletopEnv], None]  # as spg.robot.pick_place's (imported when the arm is made)


@dataclass(frozen=True)
class Robot:
    """A robot ready to plug into a TabletopEnv: its placer and the table region it reaches (None: all)."""

    name: str
    placer: Placer
    region: Region | None


class _FramedTeleport(TeleportPlacer):
    """Teleporting that hands a frame to `on_frame` after every placement (for a video)."""

    def __init__(self, on_frame: FrameHook, on_step: FrameHook | None = None) -> None:
        super().__init__(on_step)
        self.on_frame = on_frame

    def carry(self, env: TabletopEnv, obj_id: int, target: Vec3) -> None:
        """Teleport, settle, then one frame."""
        super().carry(env, obj_id, target)
        env.settle()
        self.on_frame(env)


def _teleport(on_frame: FrameHook | None, on_step: FrameHook | None) -> Robot:
    """No robot: blocks are teleported (the default and fast path); one frame per placement."""
    placer = TeleportPlacer(on_step) if on_frame is None else _FramedTeleport(on_frame, on_step)
    return Robot("teleport", placer, None)


def _panda(on_frame: FrameHook | None, on_step: FrameHook | None) -> Robot:
    """The Franka Panda of pybullet_data on the table's centre (spg.robot.config.RobotConfig)."""
    from spg.robot.config import RobotConfig
    from spg.robot.pick_place import PandaPlacer
    from spg.robot.workspace import reach_ring

    config = RobotConfig()
    return Robot("panda", PandaPlacer(config, on_frame=on_frame, on_step=on_step), reach_ring(config))


RobotFactory = Callable[[FrameHook | None, FrameHook | None], Robot]
ROBOTS: Registry[RobotFactory] = Registry("robot")
ROBOTS.register("teleport", _teleport)
ROBOTS.register("panda", _panda)
DEFAULT_ROBOT = "teleport"


def check_robot(name: str) -> str:
    """`name` if a robot is registered under it, else a BadInputError naming the flag and the choices."""
    if name not in ROBOTS:
        raise BadInputError(f"--robot: unknown robot {name!r} (known: {', '.join(ROBOTS)})")
    return name


def make_robot(name: str, on_frame: FrameHook | None = None, on_step: FrameHook | None = None) -> Robot:
    """The robot registered as `name`; `on_frame(env)` is called every few simulated steps of an
    arm (once per placement when teleporting), `on_step(env)` after every simulated step."""
    return ROBOTS.get(check_robot(name))(on_frame, on_step)


def robot_region(name: str) -> Region | None:
    """The table region the robot `name` reaches (None: the whole table), for laying out scenes."""
    return make_robot(name).region

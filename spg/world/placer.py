"""How a block gets to its target: the Placer protocol, and teleporting (the default, fast path).

A TabletopEnv asks its placer to bring a block to a target cell; the environment then settles
the physics and judges the placement (fell, disturbed others). A robot arm (spg.robot) is a
placer too: it picks the block from where it lies and puts it down with its fingers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable, Protocol

from spg.core.types import Vec3

if TYPE_CHECKING:
    from spg.world.tabletop import TabletopEnv

StepHook = Callable[["TabletopEnv"], None]
"""Called with the environment after every simulated step (TabletopEnv.step_hook)."""


class Placer(Protocol):
    """Brings one block to a target pose in a TabletopEnv."""

    name: str

    def attach(self, env: TabletopEnv) -> None:
        """Called after every reset of `env` (bodies are re-created then): load what the placer needs."""
        ...

    def carry(self, env: TabletopEnv, obj_id: int, target: Vec3) -> None:
        """Bring block `obj_id` to rest at `target` (block centre, m, world frame, yaw 0).

        May raise spg.lang.ExecutionError (e.g. a grasp that failed twice); the environment
        settles and judges the placement afterwards.
        """
        ...


class TeleportPlacer:
    """Puts the block (yaw 0) a hair above its target and lets it drop: no robot, fastest."""

    name = "teleport"

    def __init__(self, on_step: StepHook | None = None) -> None:
        """`on_step(env)` is called after every simulated step (e.g. a replay recorder)."""
        self.on_step = on_step

    def attach(self, env: TabletopEnv) -> None:
        """Nothing to load; hand the environment the step hook."""
        env.step_hook = self.on_step

    def carry(self, env: TabletopEnv, obj_id: int, target: Vec3) -> None:
        """Reset the block's pose `env.physics.drop_gap` above the target, at rest, and wake it."""
        env.teleport(obj_id, (target[0], target[1], target[2] + env.physics.drop_gap))

"""Execute a goal plan in PyBullet, move by move, and check the goal on the physical result."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spg.core.types import Scene, Vec3
from spg.demos.scene_file import yaw_of
from spg.goal.scene_graph import scene_graph
from spg.goal.types import GoalConfig, GoalPlan, Relation
from spg.world.geometry import Camera
from spg.world.tabletop import TabletopEnv


@dataclass(frozen=True)
class ExecutedMove:
    """One pick-and-place as the simulator did it: from, to (the target) and where the block came to rest."""

    object_id: int
    source: Vec3
    target: Vec3
    final: Vec3
    supported: bool
    reason: str = ""

    def to_json(self) -> dict[str, object]:
        """The RESULT.json entry: object_id, from, to."""
        return {"object_id": self.object_id, "from": list(self.source), "to": list(self.target)}


@dataclass(frozen=True)
class ExecutionReport:
    """What executing a plan did: the moves, the final scene, and the goal checked on it."""

    moves: tuple[ExecutedMove, ...]
    final: Scene
    missing: tuple[Relation, ...]
    unmet_pins: tuple[int, ...]
    error: str = ""

    @property
    def goal_satisfied(self) -> bool:
        """Every goal relation and pin holds in the settled physical scene, every move stood."""
        return not self.missing and not self.unmet_pins and not self.error


def check_goal(
    scene: Scene, plan: GoalPlan, config: GoalConfig
) -> tuple[tuple[Relation, ...], tuple[int, ...]]:
    """Goal relations absent from the scene graph of `scene`, and ids of unmet pins."""
    e = config.world.edge
    ids = [o.id for o in scene.objects]
    pos = np.array([o.pose.position for o in scene.objects], float).reshape(-1, 3)
    yaws = np.array([yaw_of(o.pose.orientation) for o in scene.objects], float)
    rels = scene_graph(ids, pos, yaws, Camera(config.world.camera), e, config.iou_threshold)
    missing = tuple(r for r in plan.relations if r not in rels)
    where = {o.id: o.pose.position for o in scene.objects}
    unmet = tuple(oid for oid, at in plan.pins if math.dist(where[oid], at) > 0.25 * e)
    return missing, unmet


def execute_plan(env: TabletopEnv, plan: GoalPlan, config: GoalConfig = GoalConfig()) -> ExecutionReport:
    """Carry out every move of the plan with `env.place` from the env's current (reset) scene.

    Stops at the first move that does not stand (the report's error names it).
    """
    done: list[ExecutedMove] = []
    error = ""
    for m in plan.moves:
        source = env.position(m.object_id)
        outcome = env.place(m.object_id, m.target)
        done.append(
            ExecutedMove(m.object_id, source, m.target, outcome.final, outcome.supported, outcome.reason)
        )
        if not outcome.supported:
            error = f"move {len(done)} ({m.words}) failed: {outcome.reason}"
            break
    final = env.observe()
    missing, unmet = check_goal(final, plan, config)
    return ExecutionReport(tuple(done), final, missing, unmet, error)

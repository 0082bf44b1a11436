"""`spg do` with goal-conditioned planning: when the scene holds blocks that matter to the goal.

Used when built blocks of the goal's kind could be reused, or the `--at` cells are taken.
The agent (spg.agent) reads the instruction, solves its constraints with Z3 and hands over a
grounded structure (slots with cells and the attributes of their blocks). Here its slots become
a `spg.goal.Goal` asking for those attributes (so every constraint on colours and shapes still
holds whichever block of that kind fills a slot), `plan_to_goal` reuses, repairs and clears,
and the plan is executed move by move in PyBullet.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable, Mapping, Sequence

from spg.agent.constraints import Kind
from spg.agent.executors import Execution, Move, save_picture
from spg.agent.goal import Goal as AgentGoal
from spg.agent.goal import GoalSlot
from spg.agent.slot_assignment import as_scene_blocks, grounded_trace, movable
from spg.core.types import BlockSpec, PlacementRecord, Vec3
from spg.goal.execute import execute_plan
from spg.goal.planner import plan_to_goal
from spg.goal.types import Goal, GoalConfig, Slot
from spg.lang import ConceptDef
from spg.world.config import WorldConfig
from spg.world.placer import Placer
from spg.world.tabletop import TabletopEnv


def scene_matters(kind: Kind, blocks: Sequence[BlockSpec], world: WorldConfig) -> bool:
    """Whether built blocks (on or beside others) of the goal's kind could be reused."""
    loose = {b.id for b in movable(as_scene_blocks(blocks), frozenset(), world.edge)}
    return any(kind.matches(b.color, b.shape) and b.id not in loose for b in blocks)


def plan_goal(agent_goal: AgentGoal, anchored: bool, keep_still: Sequence[int] = ()) -> Goal:
    """The agent's grounded structure as a goal over attributes (anchored at its start if `--at`).

    keep_still: blocks that must not move (structures the instruction refers to)."""
    slots = tuple(Slot(s.index, s.cell, s.color, s.shape) for s in agent_goal.slots)
    anchor = agent_goal.start if anchored else None
    return Goal(slots, anchor, description=agent_goal.call, keep_still=tuple(keep_still))


def goal_executor(
    agent_goal: AgentGoal,
    concepts: Mapping[str, ConceptDef],
    blocks: Sequence[BlockSpec],
    world: WorldConfig,
    seed: int = 0,
    png: Path | None = None,
    anchored: bool = False,
    keep_still: Sequence[int] = (),
    placer: Placer | None = None,
    workspace: Callable[[float, float], bool] | None = None,
) -> Execution:
    """Plan from the scene as it is, execute every move in PyBullet; the Execution carries the goal
    as built (its start where the structure stands, its slots' blocks) and the plan in words.

    Raises CannotBeDoneError (exit 4) before anything moves when no plan exists. `placer` moves
    the blocks (default: teleporting; spg.robot's arm picks and places each move); `workspace(x, y)`
    where it reaches (m; no block is parked nor structure begun outside it; None: the whole table).
    """
    config = GoalConfig(world=world, seed=seed, workspace=workspace)
    plan = plan_to_goal(blocks, plan_goal(agent_goal, anchored, keep_still), config)
    with TabletopEnv(world, placer=placer) as env:
        initial = env.reset(seed=seed, blocks=blocks)
        report = execute_plan(env, plan, config)
        if png is not None:
            save_picture(
                env, [*agent_goal.context, *(m.final for m in report.moves)] or [agent_goal.start], png, world
            )
    e = world.edge
    slot_of = dict(plan.assignment)
    first = agent_goal.slots[0]
    where = {o.id: o.pose.position for o in report.final.objects}
    p0 = where[slot_of[first.index]]
    start: Vec3 = (p0[0] - first.cell[0] * e, p0[1] - first.cell[1] * e, world.block_z)
    if plan.placement is not None:
        start = (plan.placement[0], plan.placement[1], world.block_z)
    by_id = {b.id: b for b in blocks}
    slots = tuple(
        GoalSlot(
            s.index,
            s.cell,
            (start[0] + s.cell[0] * e, start[1] + s.cell[1] * e, start[2] + s.cell[2] * e),
            slot_of[s.index],
            by_id[slot_of[s.index]].color,
            by_id[slot_of[s.index]].shape,
        )
        for s in agent_goal.slots
    )
    ids = [s.object_id for s in slots]
    actions, _targets = grounded_trace(concepts, agent_goal.call, ids, blocks, start, world)
    built = dataclasses.replace(agent_goal, start=start, slots=slots, actions=actions)
    placements = tuple(
        PlacementRecord(m.object_id, m.target, m.final, m.supported, m.reason) for m in report.moves
    )
    moves = tuple(Move(m.object_id, m.source, m.final) for m in report.moves)
    error = report.error
    if not error and not report.goal_satisfied:
        error = f"the goal does not hold on the final scene (missing: {', '.join(map(str, report.missing))})"
    return Execution(
        initial, report.final, placements, moves, error, goal=built, words=tuple(m.words for m in plan.moves)
    )

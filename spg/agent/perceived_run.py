"""`spg do --perception`: the agent's state is what its camera sees, from slot assignment to the last move.

One TabletopEnv holds the world. It is laid out from the scene's blocks (the world, not the
agent), then looked at (`Sight.look`): every detection is a block of the agent's state with
its own id, centre and yaw from depth and word probabilities from grounding. The Z3 slot
assignment and the goal planner reason over those blocks (a block inferred under another,
whose pixels are all hidden, is in the scene as an unread block: it matters to what is built
but matches no colour or shape). Every move is `Sight.place`: the body lying at the block's
perceived centre is carried (a physics query, `spg.perception.acting`), then the scene is looked
at again and a placed block that is not where the plan put it is put back. With the goal
planner, a goal still missing on the last image is planned again from that image (once).

The simulator's truth is read only inside `spg.world.truth.ground_truth`: to lay out the world,
to move a body, and to record the final scene for the ground-truth `checks`.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Callable, Mapping, Protocol, Sequence

from spg.agent.executors import Execution, save_picture
from spg.agent.goal import Goal as AgentGoal
from spg.agent.goal import GoalSlot
from spg.agent.slot_assignment import grounded_trace
from spg.core.types import BlockSpec, PlacementRecord, Scene, Vec3
from spg.lang import ConceptDef
from spg.lang.builder import PlaceOutcome
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv
from spg.world.truth import ground_truth

UNREAD = "unread"
"""The colour and shape of a block no pixel of which is seen (it matches no word)."""


class SeenBlock(Protocol):
    """A block of the perceived state (spg.perception.scene_state.PerceivedBlock)."""

    @property
    def id(self) -> int:
        """Its own id."""
        ...

    @property
    def position(self) -> Vec3:
        """Perceived centre (m)."""
        ...

    @property
    def yaw(self) -> float:
        """Perceived yaw (rad)."""
        ...

    @property
    def votes(self) -> int:
        """Pixels that showed it (0: inferred under another block)."""
        ...

    @property
    def color(self) -> str:
        """Most probable colour word."""
        ...

    @property
    def shape(self) -> str:
        """Most probable shape word."""
        ...

    def to_json(self) -> dict[str, Any]:
        """RESULT.json `perceived` entry."""
        ...


class Sight(Protocol):
    """What the agent needs of perception (spg.perception.acting.PerceivedWorld)."""

    @property
    def state(self) -> Sequence[SeenBlock]:
        """The perceived blocks now."""
        ...

    @property
    def initial(self) -> Sequence[SeenBlock]:
        """The perceived blocks of the first look."""
        ...

    def look(self, named: frozenset[str] = frozenset()) -> Sequence[SeenBlock]:
        """The first observation (`named`: the instruction's colour words)."""
        ...

    def place(self, block_id: int, target: Vec3) -> PlaceOutcome:
        """Carry what lies at the block's perceived centre to `target`; look again; repair."""
        ...

    def moves_json(self) -> list[dict[str, Any]]:
        """RESULT.json `moves` (SPEC §11)."""
        ...

    def scene(self) -> Scene:
        """The perceived state as a Scene (for `checks_perceived`)."""
        ...

    def extra_json(self) -> dict[str, Any]:
        """Further RESULT.json fields (repairs, the final perceived state)."""
        ...


SightFactory = Callable[[TabletopEnv], Sight]


def named_colors(reading: Any) -> frozenset[str]:
    """Every colour and shape word of a reading: its structure's kind and the kinds its constraints name."""
    from spg.agent.constraints import Kind

    found: set[str] = set()

    def walk(value: object) -> None:
        if isinstance(value, Kind):
            found.update(w for w in (value.color, value.shape) if w)
        elif isinstance(value, (tuple, list)):
            for v in value:
                walk(v)
        elif dataclasses.is_dataclass(value) and not isinstance(value, type):
            for f in dataclasses.fields(value):
                walk(getattr(value, f.name))

    walk(reading.filter_kind)
    walk(tuple(reading.constraints))
    return frozenset(found)


def seen_specs(blocks: Sequence[SeenBlock]) -> tuple[BlockSpec, ...]:
    """The perceived blocks as BlockSpecs; a block whose pixels are all hidden reads nothing."""
    return tuple(
        BlockSpec(
            b.id, b.color if b.votes > 0 else UNREAD, b.shape if b.votes > 0 else UNREAD, b.position, b.yaw
        )
        for b in blocks
    )


def place_slots(sight: Sight, goal: AgentGoal) -> tuple[list[PlacementRecord], str]:
    """Every slot's perceived block placed at its target in build order; the records and the first error."""
    placements: list[PlacementRecord] = []
    for slot in goal.slots:
        out = sight.place(slot.object_id, slot.target)
        placements.append(PlacementRecord(slot.object_id, slot.target, out.final, out.supported, out.reason))
        if not out.supported:
            return placements, f"block {slot.object_id} (slot {slot.index}): {out.reason}"
    return placements, ""


def record(env: TabletopEnv, png: Path | None, points: Sequence[Vec3], world: WorldConfig) -> Scene:
    """The final scene as the simulator has it (for the ground-truth checks), and its picture."""
    with ground_truth("the final scene is recorded (checks on ground truth)"):
        final = env.observe()
        if png is not None:
            save_picture(env, points, png, world)
    return final


def sighted_teleport(
    sight: Sight, env: TabletopEnv, initial: Scene, goal: AgentGoal, world: WorldConfig, png: Path | None
) -> Execution:
    """The teleport executor on the perceived state: each slot's block moved by what lies at its centre."""
    placements, error = place_slots(sight, goal)
    final = record(env, png, [*goal.context, *(p.final for p in placements)], world)
    return Execution(initial, final, tuple(placements), (), error)


def sighted_goal(
    sight: Sight,
    env: TabletopEnv,
    initial: Scene,
    agent_goal: AgentGoal,
    concepts: Mapping[str, ConceptDef],
    config: Any,
    anchored: bool,
    keep_still: Sequence[int],
    png: Path | None,
) -> Execution:
    """Goal-conditioned planning over the perceived blocks (spg.goal), executed move by move by sight;
    a goal still missing on the last image, or a block of it read again as not of its slot's kind (a
    covered block seen once uncovered), is planned again from that image, once."""
    from spg.agent.goal_bridge import plan_goal
    from spg.goal.execute import check_goal
    from spg.goal.planner import plan_to_goal

    world: WorldConfig = config.world
    goal = plan_goal(agent_goal, anchored, keep_still)
    seen = seen_specs(sight.state)
    plan = plan_to_goal(seen, goal, config)
    placements: list[PlacementRecord] = []
    words: list[str] = []
    error = ""
    for attempt in (1, 2):
        for m in plan.moves:
            out = sight.place(m.object_id, m.target)
            placements.append(PlacementRecord(m.object_id, m.target, out.final, out.supported, out.reason))
            words.append(m.words)
            if not out.supported:
                error = f"move {len(placements)} ({m.words}) failed: {out.reason}"
                break
        missing, unmet = check_goal(sight.scene(), plan, config)
        misread = misread_blocks(plan.assignment, goal, seen_specs(sight.state))
        if not error and not missing and not unmet and not misread:
            break
        if attempt == 2 or error:
            if not error:
                wrong = (
                    f"; read again, not of their slot's kind: {', '.join(map(str, misread))}"
                    if misread
                    else ""
                )
                error = f"the goal does not hold on the last image (missing: {', '.join(map(str, missing))}{wrong})"
            break
        plan = plan_to_goal(seen_specs(sight.state), dataclasses.replace(goal, assignment=()), config)
    final = record(
        env, png, [*agent_goal.context, *(p.final for p in placements)] or [agent_goal.start], world
    )
    built = built_goal(agent_goal, plan, sight, concepts, world)
    return Execution(initial, final, tuple(placements), (), error, goal=built, words=tuple(words))


def misread_blocks(
    assignment: Sequence[tuple[int, int]], goal: Any, blocks: Sequence[BlockSpec]
) -> tuple[int, ...]:
    """The assigned blocks the last image shows not of their slot's kind (a block read under another,
    its top hidden, and read again once uncovered: spg.perception.scene_state)."""
    by_id = {b.id: b for b in blocks}
    slots = {s.index: s for s in goal.slots}
    return tuple(
        oid
        for index, oid in assignment
        if oid in by_id and not slots[index].accepts(by_id[oid].color, by_id[oid].shape)
    )


def built_goal(
    agent_goal: AgentGoal, plan: Any, sight: Sight, concepts: Mapping[str, ConceptDef], world: WorldConfig
) -> AgentGoal:
    """The goal as built, from the perceived state: its start where the structure is seen, its slots' blocks."""
    e = world.edge
    slot_of = dict(plan.assignment)
    by_id = {b.id: b for b in seen_specs(sight.state)}
    first = agent_goal.slots[0]
    p0 = by_id[slot_of[first.index]].position
    start: Vec3 = (p0[0] - first.cell[0] * e, p0[1] - first.cell[1] * e, world.block_z)
    if plan.placement is not None:
        start = (plan.placement[0], plan.placement[1], world.block_z)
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
    actions, _ = grounded_trace(concepts, agent_goal.call, ids, tuple(by_id.values()), start, world)
    return dataclasses.replace(agent_goal, start=start, slots=slots, actions=actions)

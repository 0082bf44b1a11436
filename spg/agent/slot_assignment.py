"""Grounding a reading in a scene: sizes (given, total, find_size), slots, Z3 assignment, anchor, goal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from spg.agent.anchor import check_anchor, free_anchor
from spg.agent.constraints import BaseWidth, Kind, SameSizeAs, Total
from spg.agent.find_size import FoundStructure, SceneBlock, find_size
from spg.agent.goal import Goal, GoalSlot
from spg.agent.reading import Reading
from spg.agent.slots import Slot, concept_slots, size_for_base_width, size_for_total
from spg.agent.solver import Solution, solve
from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec, Vec3
from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, Interpreter, parse_call
from spg.lang.builder import ObjectInfo
from spg.world.config import WorldConfig
from spg.world.lattice import LatticeBuilder


@dataclass(frozen=True)
class Grounding:
    """A reading grounded in a scene: resolved sizes, references found, slots, solution, goal."""

    reading: Reading
    sizes: tuple[int, ...]
    references: tuple[FoundStructure, ...]
    slots: tuple[Slot, ...]
    solution: Solution
    goal: Goal

    @property
    def call(self) -> str:
        """The grounded call."""
        return self.goal.call

    @property
    def structure_text(self) -> str:
        """'a staircase of size 5 using any blocks'."""
        return structure_text(self.reading, self.sizes)


def structure_text(reading: Reading, sizes: tuple[int, ...]) -> str:
    """The structure in words."""
    k = reading.filter_kind
    blocks = k.text(plural=True) if (k.color or k.shape) else "any blocks"
    size = " by ".join(map(str, sizes))
    return f"a {reading.sketch.concept.replace('_', ' ')} of size {size} using {blocks}"


def as_scene_blocks(blocks: Sequence[BlockSpec]) -> list[SceneBlock]:
    """BlockSpecs as SceneBlocks."""
    return [SceneBlock(b.id, b.color, b.shape, b.position) for b in blocks]


def resolve_sizes(
    reading: Reading, concepts: Mapping[str, ConceptDef], blocks: Sequence[SceneBlock], edge: float
) -> tuple[tuple[int, ...], tuple[FoundStructure, ...]]:
    """The structure's size(s): given, from a total, or read off the scene (find_size); all must agree."""
    options: list[tuple[int, str]] = [(s, "given") for s in reading.sketch.sizes[:1]]
    found: list[FoundStructure] = []
    for ref in reading.size_references:
        f = find_size(concepts, ref.concept, ref.subject, blocks, edge)
        if f is None:
            raise CannotBeDoneError(
                f"no existing {ref.concept.replace('_', ' ')} of {ref.subject.text(True)} in the scene "
                f'("{ref.text()}")'
            )
        found.append(f)
        options.append((f.size, f'"{ref.text()}" (found in the scene: size {f.size})'))
    for c in reading.constraints:
        if isinstance(c, Total):
            options.append((size_for_total(concepts, reading.concept, c.n, edge), f'"{c.text()}"'))
        if isinstance(c, BaseWidth):
            options.append((size_for_base_width(concepts, reading.concept, c.n, edge), f'"{c.text()}"'))
    sizes = {s for s, _ in options}
    if len(sizes) > 1:
        shown = " and ".join(f"size {s} from {why}" for s, why in options)
        raise CannotBeDoneError(f"unsatisfiable: the sizes disagree: {shown}")
    if reading.sketch.sizes:
        return reading.sketch.sizes, tuple(found)
    return (options[0][0],), tuple(found)


def movable(blocks: Sequence[SceneBlock], reserved: frozenset[int], edge: float) -> list[SceneBlock]:
    """Loose blocks, the ones the agent may use: on the table, touching no other block, not reserved.

    What is already built (blocks on or beside others, structures referred to) stays where it is;
    reusing it is goal-conditioned planning's job.
    """

    def loose(b: SceneBlock) -> bool:
        if b.position[2] > 0.75 * edge:
            return False
        return not any(
            o.id != b.id
            and abs(o.position[0] - b.position[0]) < 1.2 * edge
            and abs(o.position[1] - b.position[1]) < 1.2 * edge
            and o.position[2] < 2.0 * edge
            for o in blocks
        )

    return [b for b in blocks if b.id not in reserved and loose(b)]


def grounded_trace(
    concepts: Mapping[str, ConceptDef],
    call: str,
    ids: Sequence[int],
    blocks: Sequence[BlockSpec],
    start: Vec3,
    world: WorldConfig,
) -> tuple[tuple[str, ...], tuple[Vec3, ...]]:
    """Run the grounded call on the lattice, `filter` yielding the assigned blocks in slot order.

    Returns the primitive trace and the placement targets (m).
    """
    order = list(ids)

    def assigned(objects: Sequence[ObjectInfo], color: object, shape: object) -> list[int]:
        free = {o.id for o in objects}
        return [i for i in order if i in free]

    builder = LatticeBuilder(
        [ObjectInfo(b.id, b.color, b.shape) for b in blocks],
        {b.id: b.position for b in blocks},
        start,
        world.edge,
        (world.table_half_x, world.table_half_y),
    )
    interp = Interpreter(concepts, builder, selector=assigned)
    trace = interp.run(parse_call(call, concepts))
    return trace.steps, tuple(p.target for p in trace.placements)


def ground(
    reading: Reading,
    concepts: Mapping[str, ConceptDef],
    blocks: Sequence[BlockSpec],
    world: WorldConfig,
    at: tuple[float, float] | None = None,
    start: Vec3 | None = None,
    use_built: bool = False,
) -> Grounding:
    """Ground the reading in the scene (CannotBeDoneError, exit 4, if it cannot be done).

    blocks: the scene; world: its configuration; at: --at X,Y (m); start: a known free start.
    use_built: goal-conditioned planning follows (spg.goal): blocks already built count as
    candidates and --at cells may be taken (the planner clears them).
    """
    e = world.edge
    scene = as_scene_blocks(blocks)
    sizes, refs = resolve_sizes(reading, concepts, scene, e)
    slots = concept_slots(concepts, reading.concept, sizes, e)
    what = structure_text(reading, sizes)
    reserved = frozenset(i for f in refs for i in f.block_ids)
    kind: Kind = reading.filter_kind
    pool = [b for b in scene if b.id not in reserved] if use_built else movable(scene, reserved, e)
    cands = [b for b in pool if kind.matches(b.color, b.shape)]
    kept = sum(kind.matches(b.color, b.shape) for b in scene) - len(cands)
    note = f"; {kept} more matching block(s) are part of something built and are left alone" if kept else ""
    constraints = [c for c in reading.constraints if not isinstance(c, SameSizeAs)]
    solution = solve(slots, constraints, cands, what, note=note)
    if at is not None:
        head = check_anchor(at, slots, [] if use_built else scene, world)
    elif start is not None:
        head = start
    else:
        head = free_anchor(slots, scene, world)
    call = TaskSpec(reading.concept, sizes, reading.sketch.color, reading.sketch.shape).call_text()
    actions, targets = grounded_trace(concepts, call, solution.block_ids, blocks, head, world)
    by_id = {b.id: b for b in blocks}
    goal_slots = []
    for slot, oid in zip(slots, solution.block_ids):
        target = (head[0] + slot.cell[0] * e, head[1] + slot.cell[1] * e, head[2] + slot.cell[2] * e)
        goal_slots.append(GoalSlot(slot.index, slot.cell, target, oid, by_id[oid].color, by_id[oid].shape))
    if len(targets) != len(goal_slots) or any(
        max(abs(a - b) for a, b in zip(t, g.target)) > 1e-6 for t, g in zip(targets, goal_slots)
    ):
        raise RuntimeError(f"the grounded call {call} does not place its blocks at the slots' cells")
    context = tuple(by_id[i].position for f in refs for i in f.block_ids)
    goal = Goal(reading.concept, sizes, call, head, e, tuple(goal_slots), actions, context)
    return Grounding(reading, sizes, refs, slots, solution, goal)

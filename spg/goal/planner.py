"""plan_to_goal: from the scene as it is to the goal's structure (paper App. "Goal-conditioned Planning").

1. The scene graph of the scene (`scene_graph`), the goal's slots (`from_program`).
2. Candidate placements and the slot assignment (`matching`): reuse what already stands right.
3. Goal relations: the scene graph of the expected final scene over the assigned blocks; an
   anchored goal also pins its first slot to the anchor cell.
   A structure built anew (nothing to reuse) goes to a free site of the table
   (`matching.free_origin`), its first slot pinned there.
4. The relevant-object set O' = closure under Related of the assigned blocks and the blocks in
   the goal's cells; nothing else ever moves.
5. A* over scene graphs (`search`); the shortest plan over the candidate placements wins
   — but blocks of another structure are used or moved only when no plan does without
   (`borrowed_blocks`); ties go to the placement reusing more blocks.
"""

from __future__ import annotations

import time
from typing import Sequence

import numpy as np

from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec, Vec3
from spg.goal.free_cells import Grounding, make_grounding
from spg.goal.matching import Placement, candidate_origins, fits_table, free_origin, place_goal
from spg.goal.scene_graph import related_closure, scene_graph
from spg.goal.search import Problem, SearchResult, search
from spg.goal.types import Goal, GoalConfig, GoalPlan, PlannedMove, Relation
from spg.goal.words import step_words
from spg.world.geometry import Camera

PARK_POOL = 512


def goal_relations(goal: Goal, placement: Placement, config: GoalConfig) -> set[Relation]:
    """The scene graph of the expected final scene (assigned blocks in their slots' cells)."""
    e = config.world.edge
    origin = placement.origin or (0.0, 0.0, e / 2)
    where = Placement(origin, (), (), (), ())
    slot_of = dict(placement.assignment)
    ids = [slot_of[s.index] for s in goal.slots]
    pos = np.array([where.target(s, e) for s in goal.slots], float)
    return scene_graph(ids, pos, np.zeros(len(ids)), Camera(config.world.camera), e, config.iou_threshold)


def _park_pool(grounding: Grounding, config: GoalConfig) -> np.ndarray:
    """Candidate place-random spots: samples of the grounding that it judges on the table (and
    within config.workspace, the robot's reach, if there is one)."""
    rng = np.random.default_rng(config.seed)
    pool = grounding.sample_table(PARK_POOL, rng)
    pool = pool[grounding.on_table(pool)]
    if config.workspace is not None:
        reach = config.workspace
        pool = pool[np.array([reach(float(p[0]), float(p[1])) for p in pool], bool).reshape(-1)]
    return pool


def structures_of(scene_blocks: Sequence[BlockSpec], config: GoalConfig) -> list[set[int]]:
    """The structures of the scene as it is: connected parts of its scene graph (2 blocks or more)."""
    e = config.world.edge
    ids = [b.id for b in scene_blocks]
    pos = np.array([b.position for b in scene_blocks], float).reshape(-1, 3)
    yaws = np.array([b.yaw for b in scene_blocks], float)
    rels = scene_graph(ids, pos, yaws, Camera(config.world.camera), e, config.iou_threshold)
    left = {r.a for r in rels} | {r.b for r in rels}
    out = []
    while left:
        part = related_closure({left.pop()}, rels)
        left -= part
        out.append(part)
    return out


def borrowed_blocks(placement: Placement, moved: set[int], structures: list[set[int]]) -> set[int]:
    """Blocks of other structures the plan uses or moves.

    A structure is the goal's own (being repaired) when it lies within the goal's cells and the
    cells right above them, and more of its blocks stand right than sit on top; every other
    structure is another's.
    """
    slot_blocks = {oid for _s, oid in placement.assignment}
    kept = {oid for s, oid in placement.assignment if s in placement.kept}
    toppers = set(placement.toppers)
    own_ok = kept | set(placement.in_cells) | toppers
    out: set[int] = set()
    for part in structures:
        if part <= own_ok and len(part & kept) > len(part & toppers):
            continue
        out |= part & (slot_blocks | moved)
    return out


def search_problems(
    scene_blocks: Sequence[BlockSpec], goal: Goal, config: GoalConfig, grounding: Grounding
) -> list[tuple[Placement, Problem]]:
    """The candidate placements of the goal, best first, each with its search problem."""
    world, e = config.world, config.world.edge
    camera = Camera(world.camera)
    blocks = list(scene_blocks)
    ids = tuple(b.id for b in blocks)
    pos = np.array([b.position for b in blocks], float).reshape(-1, 3)
    yaws = np.array([b.yaw for b in blocks], float)
    rels0 = scene_graph(ids, pos, yaws, camera, e, config.iou_threshold)
    if goal.anchor is not None:
        placements = [place_goal(blocks, goal, (goal.anchor[0], goal.anchor[1], e / 2), rels0, e)]
    else:
        reach = config.workspace
        origins = [o for o in candidate_origins(blocks, goal, e) if fits_table(goal, o, world, reach)]
        placements = [place_goal(blocks, goal, o, rels0, e) for o in origins]
        placements.sort(key=lambda p: (-len(p.kept), len(p.occupants), len(p.borrowed)))
        placements = [p for p in placements if p.kept][: config.max_placements]
        site = free_origin(blocks, goal, world, reach)
        placements.append(place_goal(blocks, goal, site, rels0, e, pinned=site is not None))
    pool = _park_pool(grounding, config)
    return [
        (p, _problem(ids, pos, yaws, goal, p, rels0, config, camera, grounding, pool)) for p in placements
    ]


def plan_to_goal(
    scene_blocks: Sequence[BlockSpec],
    goal: Goal,
    config: GoalConfig = GoalConfig(),
    grounding: Grounding | None = None,
) -> GoalPlan:
    """Plan the pick-and-places that turn the scene into the goal.

    scene_blocks: the scene as it is (ids, attributes, centres in m, yaw in rad).
    goal: the slots (and anchor, and any fixed assignment). config: see GoalConfig.
    grounding: the on-table check and place-random sampler (default: config.grounding).
    Raises CannotBeDoneError (exit 4) when blocks are short or no plan exists.
    """
    t0 = time.perf_counter()
    e = config.world.edge
    grounding = grounding or make_grounding(config.grounding, config.world, config.neural_dir)
    best: tuple[tuple[int, int, int, int], Placement, SearchResult, Problem] | None = None
    expansions, error = 0, ""
    problems = search_problems(scene_blocks, goal, config, grounding)
    structures = structures_of(scene_blocks, config)
    for placement, problem in problems:
        if (
            best is not None
            and best[0][0] == 0
            and best[0][1] < len(goal.slots) - max(len(placement.kept), 1)
        ):
            continue  # every slot not yet filled (but one, if none is) needs a move: cannot do better
        try:
            result = search(problem, config.heuristic, config.greedy_pruning, config.max_expansions)
        except CannotBeDoneError as err:
            error = str(err)
            continue
        expansions += result.expansions
        borrowed = len(borrowed_blocks(placement, {st.object_id for st in result.steps}, structures))
        score = (borrowed, len(result.steps), -len(placement.kept), 0)
        if best is None or score < best[0]:
            best = (score, placement, result, problem)
    if best is None:
        raise CannotBeDoneError(f"{goal.description or 'goal'}: {error}")
    _score, placement, result, problem = best
    attrs = {b.id: (b.color, b.shape) for b in scene_blocks}
    moves = tuple(
        PlannedMove(
            s.object_id, s.source, s.target, s.kind, s.direction, s.reference, step_words(s, attrs, e)
        )
        for s in result.steps
    )
    slot_of = dict(placement.assignment)
    moved = {m.object_id for m in moves}
    return GoalPlan(
        moves=moves,
        assignment=placement.assignment,
        reused=tuple(sorted(slot_of[i] for i in placement.kept if slot_of[i] not in moved)),
        relations=tuple(sorted(problem.goal)),
        pins=problem.pins,
        relevant=tuple(sorted(problem.movable)),
        placement=placement.origin,
        expansions=expansions,
        seconds=time.perf_counter() - t0,
        heuristic=config.heuristic,
        notes=tuple(
            f"borrowed block {b} from another structure"
            for b in sorted(borrowed_blocks(placement, moved, structures))
        ),
    )


def _problem(
    ids: tuple[int, ...],
    pos: np.ndarray,
    yaws: np.ndarray,
    goal: Goal,
    placement: Placement,
    rels0: set[Relation],
    config: GoalConfig,
    camera: Camera,
    grounding: Grounding,
    pool: np.ndarray,
) -> Problem:
    """The search problem of one placement."""
    e = config.world.edge
    slot_of = dict(placement.assignment)
    assigned = set(slot_of.values())
    pins: tuple[tuple[int, Vec3], ...] = ()
    if goal.anchor is not None or placement.pinned:
        first = goal.slots[0]
        pins = ((slot_of[first.index], placement.target(first, e)),)
    relevant = related_closure(assigned | set(placement.occupants), rels0) - set(goal.keep_still)
    reserved = (
        np.array([placement.target(s, e) for s in goal.slots], float)
        if placement.origin is not None
        else np.zeros((0, 3))
    )
    return Problem(
        ids=ids,
        positions=pos,
        yaws=yaws,
        movable=frozenset(relevant),
        goal=frozenset(goal_relations(goal, placement, config)),
        pins=pins,
        goal_objects=frozenset(assigned),
        reserved=reserved,
        edge=e,
        camera=camera,
        threshold=config.iou_threshold,
        grounding=grounding,
        park_pool=pool,
        clear_cells=np.array(placement.clear_cells, float).reshape(-1, 3),
        targets=(
            {slot_of[s.index]: placement.target(s, e) for s in goal.slots}
            if placement.origin is not None
            else {}
        ),
    )

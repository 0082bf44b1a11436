"""plan_to_goal: from the scene as it is to the goal's structure (paper App. "Goal-conditioned Planning").

1. The scene graph of the scene (`scene_graph`), the goal's slots (`from_program`).
2. Candidate placements and the slot assignment (`matching`): reuse what already stands right.
3. Goal relations: the scene graph of the expected final scene over the assigned blocks; an
   anchored goal also pins its first slot to the anchor cell.
4. The relevant-object set O' = closure under Related of the assigned blocks and the blocks in
   the goal's cells; nothing else ever moves.
5. A* over scene graphs (`search`); the shortest plan over the candidate placements wins
   (ties: more blocks reused, fewer borrowed).
"""

from __future__ import annotations

import time
from typing import Sequence

import numpy as np

from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec, Vec3
from spg.goal.grounding import Grounding, make_grounding
from spg.goal.matching import Placement, candidate_origins, place_goal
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
    """Candidate place-random spots: samples of the grounding that it judges on the table."""
    rng = np.random.default_rng(config.seed)
    pool = grounding.sample_table(PARK_POOL, rng)
    return pool[grounding.on_table(pool)]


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
    world, e = config.world, config.world.edge
    grounding = grounding or make_grounding(config.grounding, world, config.neural_dir)
    camera = Camera(world.camera)
    blocks = list(scene_blocks)
    ids = tuple(b.id for b in blocks)
    pos = np.array([b.position for b in blocks], float).reshape(-1, 3)
    yaws = np.array([b.yaw for b in blocks], float)
    rels0 = scene_graph(ids, pos, yaws, camera, e, config.iou_threshold)
    if goal.anchor is not None:
        origins: list[Vec3 | None] = [(goal.anchor[0], goal.anchor[1], e / 2)]
    else:
        origins = list(candidate_origins(blocks, goal, e))
    placements = [place_goal(blocks, goal, o, rels0, e) for o in origins]
    if goal.anchor is None:
        placements.sort(key=lambda p: (-len(p.kept), len(p.occupants), len(p.borrowed)))
        placements = [p for p in placements if p.kept][: config.max_placements]
        placements.append(place_goal(blocks, goal, None, rels0, e))
    pool = _park_pool(grounding, config)
    best: tuple[tuple[int, int, int], Placement, SearchResult, Problem] | None = None
    expansions, error = 0, ""
    for placement in placements:
        if best is not None and best[0][0] <= len(goal.slots) - len(placement.kept):
            continue  # every slot not yet filled needs a move: this placement cannot do better
        problem = _problem(ids, pos, yaws, goal, placement, rels0, config, camera, grounding, pool)
        try:
            result = search(problem, config.heuristic, config.greedy_pruning, config.max_expansions)
        except CannotBeDoneError as err:
            error = str(err)
            continue
        expansions += result.expansions
        score = (len(result.steps), -len(placement.kept), len(placement.borrowed))
        if best is None or score < best[0]:
            best = (score, placement, result, problem)
    if best is None:
        raise CannotBeDoneError(f"{goal.description or 'goal'}: {error}")
    _score, placement, result, problem = best
    attrs = {b.id: (b.color, b.shape) for b in blocks}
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
        notes=tuple(f"borrowed block {b} from another structure" for b in placement.borrowed),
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
    if goal.anchor is not None:
        first = goal.slots[0]
        pins = ((slot_of[first.index], placement.target(first, e)),)
    relevant = related_closure(assigned | set(placement.occupants), rels0)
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
    )

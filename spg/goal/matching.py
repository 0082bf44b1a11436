"""Which block fills which slot, and where a relational goal stands.

Rule (docs/goal.md, "Matching"): for each candidate placement of the structure,
1. keep every block that already stands right: in a slot's cell (within a fifth of an edge,
   turned by a multiple of 90 degrees), with the slot's attributes, on kept blocks or the table;
2. fill the other slots by a minimum-cost assignment (Hungarian method, scipy): a block that
   must leave the goal's cells anyway costs 0, a loose block 1, a block borrowed from another
   structure 10 plus 2 per block stacked on it, so blocks are borrowed only when no free one is left.
Candidate placements of a relational goal put some slot's cell on a block that fits it; the
planner plans the best few and keeps the shortest plan. An anchored goal has one placement.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from spg.core.errors import CannotBeDoneError
from spg.core.types import BlockSpec, Direction, Vec3
from spg.goal.geometry import footprints_overlap
from spg.goal.types import Goal, Relation, Slot
from spg.world.config import WorldConfig

KEEP_TOLERANCE = 0.2  # edges
KEEP_YAW_DEG = 3.0  # more and its corners reach into the neighbouring cells (is-clear fails there)
COST_OCCUPANT, COST_LOOSE, COST_BORROW, COST_PER_ABOVE = 0.0, 1.0, 10.0, 2.0
_FORBIDDEN = 1e9


@dataclass(frozen=True)
class Placement:
    """A placement of the goal and its assignment.

    origin: world position (m) of the head's start cell, None when nothing is reused and the
        structure may rise anywhere. assignment: slot index -> object id. kept: slot indices
        whose block already stands right. occupants: ids of other blocks in the goal's cells or
        right above its columns. borrowed: ids taken from another structure.
    clear_cells: the cells right above the goal's columns (m): they must end up empty, so that
        the finished structure is not part of another one. in_cells: the occupants inside the
        goal's own cells (wrong blocks of the structure being repaired).
    pinned: the first slot is pinned to its cell (a free site chosen for a structure built anew).
    toppers: the occupants of the clear cells (blocks stacked on the structure's columns).
    """

    origin: Vec3 | None
    assignment: tuple[tuple[int, int], ...]
    kept: tuple[int, ...]
    occupants: tuple[int, ...]
    borrowed: tuple[int, ...]
    clear_cells: tuple[Vec3, ...] = ()
    in_cells: tuple[int, ...] = ()
    pinned: bool = False
    toppers: tuple[int, ...] = ()

    def target(self, slot: Slot, edge: float) -> Vec3:
        """World position of a slot's cell (needs an origin)."""
        assert self.origin is not None
        o = self.origin
        return (o[0] + slot.cell[0] * edge, o[1] + slot.cell[1] * edge, o[2] + slot.cell[2] * edge)


def _aligned(yaw: float) -> bool:
    """Turned by a multiple of 90 degrees (a cube then looks the same)."""
    r = math.degrees(yaw) % 90.0
    return min(r, 90.0 - r) <= KEEP_YAW_DEG


def candidate_origins(blocks: Sequence[BlockSpec], goal: Goal, edge: float) -> list[Vec3]:
    """Origins that put some slot's cell on an aligned block fitting that slot."""
    seen: set[tuple[int, int, int]] = set()
    out: list[Vec3] = []
    for s in goal.slots:
        for b in blocks:
            level = (b.position[2] - edge / 2) / edge
            if (
                not s.accepts(b.color, b.shape)
                or not _aligned(b.yaw)
                or abs(level - s.cell[2]) > KEEP_TOLERANCE
            ):
                continue
            o = (b.position[0] - s.cell[0] * edge, b.position[1] - s.cell[1] * edge, edge / 2)
            k = (round(o[0] * 1000), round(o[1] * 1000), 0)
            if k not in seen:
                seen.add(k)
                out.append(o)
    return out


SITE_GAP = 1.6  # edges: a free site keeps every cell this far (centre to centre) from every block


def free_origin(
    blocks: Sequence[BlockSpec],
    goal: Goal,
    world: WorldConfig,
    workspace: Callable[[float, float], bool] | None = None,
) -> Vec3 | None:
    """A site for a structure built anew: every cell on the table, clear of every block.

    Among the sites of a half-edge grid, the one nearest the blocks that fit the slots; None
    when the table has no such room. `workspace(x, y)`: where cell centres (m) may be (a
    robot's reach; None: anywhere on the table).
    """
    e = world.edge
    cells = np.array([s.cell for s in goal.slots], float) * e
    lo, hi = cells.min(axis=0), cells.max(axis=0)
    hx, hy = world.table_half_x - e, world.table_half_y - e
    xs = np.arange(-hx - lo[0], hx - hi[0] + 1e-9, e / 2)
    ys = np.arange(-hy - lo[1], hy - hi[1] + 1e-9, e / 2)
    if len(xs) == 0 or len(ys) == 0:
        return None
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    sites = np.stack([gx.ravel(), gy.ravel()], axis=1)
    ok = np.ones(len(sites), bool)
    pos = np.array([b.position for b in blocks], float).reshape(-1, 3)
    for c in cells:
        if workspace is not None:
            ok &= np.array([workspace(float(x + c[0]), float(y + c[1])) for x, y in sites], bool)
        if len(pos):
            d = np.linalg.norm(sites[:, None, :] + c[None, None, :2] - pos[None, :, :2], axis=2)
            ok &= d.min(axis=1) >= SITE_GAP * e
    if not ok.any():
        return None
    fits = [b.position for b in blocks if any(s.accepts(b.color, b.shape) for s in goal.slots)]
    centre = np.mean(np.array(fits)[:, :2], axis=0) if fits else np.zeros(2)
    good = sites[ok]
    best = good[np.argmin(np.linalg.norm(good - centre, axis=1))]
    return (float(best[0]), float(best[1]), e / 2)


def _height_above(oid: int, relations: set[Relation]) -> int:
    """How many blocks stand on block `oid` (following 'top' relations)."""
    on = {r.b: r.a for r in relations if r.direction is Direction.TOP}
    n, cur = 0, oid
    while cur in on and n < 1000:
        cur = on[cur]
        n += 1
    return n


def fits_table(
    goal: Goal, origin: Vec3, world: WorldConfig, workspace: Callable[[float, float], bool] | None = None
) -> bool:
    """Every cell of the goal at this origin lies on the table (and in `workspace`, a robot's reach, if given)."""
    e = world.edge
    for s in goal.slots:
        x, y = origin[0] + s.cell[0] * e, origin[1] + s.cell[1] * e
        if abs(x) > world.table_half_x - e / 2 or abs(y) > world.table_half_y - e / 2:
            return False
        if workspace is not None and not workspace(x, y):
            return False
    return True


def place_goal(
    blocks: Sequence[BlockSpec],
    goal: Goal,
    origin: Vec3 | None,
    relations: set[Relation],
    edge: float,
    pinned: bool = False,
) -> Placement:
    """Keep what stands right at `origin`, assign the rest (see the module docstring).

    relations: the initial scene graph (tells loose blocks from structures).
    Raises CannotBeDoneError naming the attributes short of blocks (needed vs available).
    """
    by_id = {b.id: b for b in blocks}
    fixed = dict(goal.assignment)
    for oid in fixed.values():
        if oid not in by_id:
            raise CannotBeDoneError(f"the assignment names block {oid}, which is not in the scene")
    assignment: dict[int, int] = {}
    kept: list[int] = []
    occupants: set[int] = set()
    in_cells: set[int] = set()
    toppers: set[int] = set()
    clear_cells: list[Vec3] = []
    slots = sorted(goal.slots, key=lambda s: (s.cell[2], s.index))
    if origin is not None:
        pos = np.array([b.position for b in blocks], float).reshape(-1, 3)
        yaws = np.array([b.yaw for b in blocks], float)
        kept_cells: set[tuple[int, int, int]] = set()
        for s in slots:
            t = np.array(Placement(origin, (), (), (), ()).target(s, edge))
            for b in blocks:
                close = np.max(np.abs(np.array(b.position) - t)) <= KEEP_TOLERANCE * edge
                wanted = fixed.get(s.index, b.id) == b.id and b.id not in assignment.values()
                below_ok = s.cell[2] == 0 or (s.cell[0], s.cell[1], s.cell[2] - 1) in kept_cells
                if close and wanted and s.accepts(b.color, b.shape) and _aligned(b.yaw) and below_ok:
                    assignment[s.index] = b.id
                    kept.append(s.index)
                    kept_cells.add(s.cell)
                    break
            hits = footprints_overlap(t, 0.0, pos, yaws, edge)
            occupants.update(blocks[int(i)].id for i in np.flatnonzero(hits))
        in_cells = occupants - set(assignment.values())
        cells = {s.cell for s in goal.slots}
        for x, y, z in cells:
            if (x, y, z + 1) not in cells:
                c = Placement(origin, (), (), (), ()).target(Slot(-1, (x, y, z + 1)), edge)
                clear_cells.append(c)
                hits = footprints_overlap(np.array(c), 0.0, pos, yaws, edge)
                occupants.update(blocks[int(i)].id for i in np.flatnonzero(hits))
        occupants -= set(assignment.values())
        toppers = occupants - in_cells
    for slot_index, oid in fixed.items():
        assignment.setdefault(slot_index, oid)
    loose = {b.id for b in blocks} - {r.a for r in relations} - {r.b for r in relations}
    todo = [s for s in goal.slots if s.index not in assignment]
    pool = [b for b in blocks if b.id not in assignment.values() and b.id not in goal.keep_still]
    borrowed: list[int] = []
    if todo:
        cost = np.full((len(todo), len(pool)), _FORBIDDEN)
        for j, b in enumerate(pool):
            if b.id in occupants:
                price = COST_OCCUPANT
            elif b.id in loose:
                price = COST_LOOSE
            else:
                price = COST_BORROW + COST_PER_ABOVE * _height_above(b.id, relations)
            for i, s in enumerate(todo):
                if s.accepts(b.color, b.shape):
                    cost[i, j] = price
        from scipy.optimize import linear_sum_assignment  # imported when matching is needed

        rows, cols = linear_sum_assignment(cost) if len(pool) else (np.zeros(0, int), np.zeros(0, int))
        done = {int(r): int(c) for r, c in zip(rows, cols) if cost[r, c] < _FORBIDDEN}
        if len(done) < len(todo):
            raise CannotBeDoneError(_shortage(goal, blocks, assignment))
        for i, j in done.items():
            oid = pool[j].id
            assignment[todo[i].index] = oid
            if oid not in loose and oid not in occupants:
                borrowed.append(oid)
    return Placement(
        origin,
        tuple(sorted(assignment.items())),
        tuple(sorted(kept)),
        tuple(sorted(occupants)),
        tuple(sorted(borrowed)),
        tuple(clear_cells),
        tuple(sorted(in_cells)),
        pinned,
        tuple(sorted(toppers)),
    )


def _shortage(goal: Goal, blocks: Sequence[BlockSpec], assigned: dict[int, int]) -> str:
    """'not enough blocks: 4 red cubes needed, 3 available' for the first kind that runs short."""
    need = Counter(s.wanted for s in goal.slots)
    for wanted, n in need.items():
        proto = next(s for s in goal.slots if s.wanted == wanted)
        have = sum(1 for b in blocks if proto.accepts(b.color, b.shape))
        if have < n:
            return f"not enough blocks: {proto.wanted_count(n)} needed, {have} available"
    return f"not enough blocks: {len(goal.slots)} needed for {goal.description or 'the goal'}"

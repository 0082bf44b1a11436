"""Best-first (A*) search over scene graphs (paper App. "Techniques and heuristic").

State: where every block is; its scene graph follows from the camera boxes (`scene_graph`).
Actions: move(rel, a, b) = assign_head(b), move_head(rel), keep_at_head(a); place-random(a) to a
free table spot; place-at(a, p) for the pinned slot of an anchored goal. Preconditions:
is-clear(a, top) (never take a block from under another), is-clear(b, rel) for the target
cell (`geometry.cell_is_free`), will-not-be-floating(target): on the table by the grounding's
on-table check, or on top of a block by the new scene graph. Only blocks of the relevant set move.

Heuristics (`HEURISTICS`): "missing-relations", the paper's count of goal relations (and pins)
absent from the state; "admissible", the size of a maximal matching in the graph of missing
relations plus the unmet pins. Greedy pruning keeps only the moves that lower the missing count
(a move can only lower it by creating a missing goal relation, so those are the moves generated).

Move generation: with known cells (every placement but the fully relational fallback, see
`spg.goal.planner`) a move puts a goal block into its own cell, next to a goal block already in
place (resting on the one below first): move(rel, a, b) with (rel, a, b) a goal relation; the
pinned block goes to its cell (place-at); place-random is tried for blocks that stand in a goal
cell or a cell to clear, or on another block. Fully relational: every move(rel, a, b) creating a
missing goal relation, wherever b stands.

Optimality (docs/goal.md): with "admissible" and no pruning the plan is a shortest one over these
actions. Proof: a relation's truth depends only on the positions of its two blocks and a move
relocates exactly one block, so every missing relation needs a later move of one of its
endpoints; the edges of a matching share no endpoint, so they need distinct moves; each unmet pin
and each block in a cell to clear needs a move of its own block, and those blocks are left out of
the matching. Hence h <= the cost to go; A* with an admissible heuristic that re-opens states
reached more cheaply returns a cheapest path in the finite graph of states these actions reach.
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from spg.core.errors import CannotBeDoneError
from spg.core.types import Direction, Vec3
from spg.goal.geometry import cell_is_free
from spg.goal.grounding import Grounding
from spg.goal.scene_graph import CANONICAL, block_boxes, head_boxes, relations_from_boxes, similarity
from spg.goal.types import Relation
from spg.world.geometry import Camera

_OPPOSITE = {Direction.RIGHT: Direction.LEFT, Direction.BACK: Direction.FRONT}
PARK_GAP = 1.6  # edges: a parked block keeps this far (centre to centre) from every other block
RESERVED_GAP = 1.5  # edges: and this far from the goal's cells


@dataclass(frozen=True)
class Problem:
    """One search problem.

    ids: object ids (row order of the arrays). positions (n, 3, m), yaws (n,, rad): the start.
    movable: ids of the relevant set. goal: relations to reach. pins: (id, position) to reach.
    goal_objects: the blocks filling slots. reserved (m, 3): cells place-random keeps away from.
    edge: block edge (m). camera: for the boxes. threshold: relation IoU threshold.
    grounding: on-table check and place-random samples. park_pool (k, 3): candidate free spots.
    clear_cells (c, 3): cells that must end up empty (above the goal's columns).
    targets: goal block -> its cell (m) when the placement is known (kept blocks, a pin): moves then
        put a block into its own cell next to a block already in place; empty = fully relational.
    """

    ids: tuple[int, ...]
    positions: np.ndarray
    yaws: np.ndarray
    movable: frozenset[int]
    goal: frozenset[Relation]
    pins: tuple[tuple[int, Vec3], ...]
    goal_objects: frozenset[int]
    reserved: np.ndarray
    edge: float
    camera: Camera
    threshold: float
    grounding: Grounding
    park_pool: np.ndarray
    clear_cells: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    targets: dict[int, Vec3] = field(default_factory=dict)


@dataclass(frozen=True)
class Step:
    """One move found by the search: object, from, to, kind, and the move(rel, a, b) arguments."""

    object_id: int
    source: Vec3
    target: Vec3
    kind: str
    direction: Direction | None = None
    reference: int | None = None


@dataclass(frozen=True)
class SearchResult:
    """The steps in order, and the number of nodes expanded."""

    steps: tuple[Step, ...]
    expansions: int


class _Node:
    __slots__ = ("pos", "yaw", "boxes", "heads", "rels", "g", "parent", "step", "key")

    def __init__(self, pos, yaw, boxes, heads, rels, g, parent, step, key) -> None:
        self.pos, self.yaw, self.boxes, self.heads = pos, yaw, boxes, heads
        self.rels: frozenset[Relation] = rels
        self.g: int = g
        self.parent: _Node | None = parent
        self.step: Step | None = step
        self.key: bytes = key


def _vec(p: np.ndarray) -> Vec3:
    return (float(p[0]), float(p[1]), float(p[2]))


class _Search:
    """The search machinery over one Problem."""

    def __init__(self, problem: Problem, heuristic: str, greedy_pruning: bool) -> None:
        self.p = problem
        self.index = {oid: i for i, oid in enumerate(problem.ids)}
        self.movable = sorted(self.index[i] for i in problem.movable)
        self.h_fn: Callable[[frozenset[Relation], np.ndarray], int] = {
            "missing-relations": self.h_missing,
            "admissible": self.h_matching,
        }[heuristic]
        self.prune = greedy_pruning
        self.e = problem.edge
        self._box_cache: dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]] = {}
        self._table_cache: dict[tuple[int, int, int], bool] = {}
        self._below: dict[int, int] = {}
        self._links: dict[int, tuple[Vec3, list[tuple[Direction, int]]]] = {}
        needed = [np.asarray(t) for t in problem.targets.values()] + list(problem.clear_cells)
        self._needed = np.array(needed, float).reshape(-1, 3)
        at_cell = {self._rkey(np.asarray(t)): oid for oid, t in problem.targets.items()}
        for oid, t in problem.targets.items():
            under = at_cell.get(self._rkey(np.asarray(t) - np.array([0.0, 0.0, self.e])))
            if under is not None:
                self._below[oid] = under
            links = [(r.direction, r.b) for r in problem.goal if r.a == oid]
            links += [
                (_OPPOSITE[r.direction], r.a) for r in problem.goal if r.b == oid and r.direction in _OPPOSITE
            ]
            links.sort(key=lambda x: x[0] is not Direction.TOP)  # rest on the block below first
            self._links[oid] = (t, links)
        pool, res = problem.park_pool, problem.reserved
        self._pool_ok = np.ones(len(pool), bool)
        if len(pool) and len(res):
            d = np.linalg.norm(pool[:, None, :2] - res[None, :, :2], axis=2)
            self._pool_ok &= d.min(axis=1) >= RESERVED_GAP * self.e

    # ----- geometry of one position -----
    def _rkey(self, p: np.ndarray) -> tuple[int, int, int]:
        return (int(round(p[0] * 1e4)), int(round(p[1] * 1e4)), int(round(p[2] * 1e4)))

    def _boxes_at(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = self._rkey(p)
        hit = self._box_cache.get(k)
        if hit is None:
            b = block_boxes(self.p.camera, p[None], np.zeros(1), self.e)[0]
            h = head_boxes(self.p.camera, p[None], self.e)[0]
            hit = self._box_cache[k] = (b, h)
        return hit

    def _on_table(self, p: np.ndarray) -> bool:
        k = self._rkey(p)
        hit = self._table_cache.get(k)
        if hit is None:
            hit = self._table_cache[k] = bool(self.p.grounding.on_table(p[None])[0])
        return hit

    def key_of(self, pos: np.ndarray) -> bytes:
        return np.round(pos[self.movable] * 1e4).astype(np.int64).tobytes()

    # ----- nodes -----
    def root(self) -> _Node:
        p = self.p
        boxes = block_boxes(p.camera, p.positions, p.yaws, self.e)
        heads = head_boxes(p.camera, p.positions, self.e)
        rels = frozenset(relations_from_boxes(p.ids, boxes, heads, self.e, p.threshold))
        pos = np.asarray(p.positions, float).copy()
        return _Node(
            pos, np.asarray(p.yaws, float).copy(), boxes, heads, rels, 0, None, None, self.key_of(pos)
        )

    def child(self, node: _Node, a: int, target: np.ndarray, step: Step) -> _Node:
        """The node after putting block row `a` (unrotated) at `target`."""
        pos, yaw = node.pos.copy(), node.yaw.copy()
        boxes, heads = node.boxes.copy(), node.heads.copy()
        pos[a], yaw[a] = target, 0.0
        box_a, head_a = self._boxes_at(target)
        boxes[a], heads[a] = box_a, head_a
        oid = self.p.ids[a]
        rels = {r for r in node.rels if r.a != oid and r.b != oid}
        thr = self.p.threshold
        near = np.flatnonzero(np.max(np.abs(pos - target), axis=1) < 1.5 * self.e)
        near = near[near != a]
        if len(near):
            as_a = similarity(heads[near], box_a[None, None, :], self.e)  # [b, dir]: a in dir of b
            for b, k in zip(*np.nonzero(as_a > thr)):
                rels.add(Relation(CANONICAL[k], oid, self.p.ids[near[b]]))
            as_b = similarity(head_a[:, None, :], boxes[near][None, :, :], self.e)  # [dir, i]: i in dir of a
            for k, i in zip(*np.nonzero(as_b > thr)):
                rels.add(Relation(CANONICAL[k], self.p.ids[near[i]], oid))
        return _Node(pos, yaw, boxes, heads, frozenset(rels), node.g + 1, node, step, self.key_of(pos))

    # ----- heuristics -----
    def missing(self, rels: frozenset[Relation]) -> frozenset[Relation]:
        return self.p.goal - rels

    def unmet_pins(self, pos: np.ndarray) -> list[tuple[int, Vec3]]:
        lim = 0.25 * self.e
        out = []
        for oid, at in self.p.pins:
            p = pos[self.index[oid]]
            if max(abs(p[0] - at[0]), abs(p[1] - at[1]), abs(p[2] - at[2])) > lim:
                out.append((oid, at))
        return out

    def cluttered(self, pos: np.ndarray) -> set[int]:
        """Ids of blocks standing in a cell that must end up empty."""
        out: set[int] = set()
        for c in self.p.clear_cells:
            near = np.flatnonzero(np.max(np.abs(pos - c), axis=1) < 0.5 * self.e)
            out.update(self.p.ids[int(i)] for i in near)
        return out

    def h_missing(self, rels: frozenset[Relation], pos: np.ndarray) -> int:
        return len(self.missing(rels)) + len(self.unmet_pins(pos)) + len(self.cluttered(pos))

    def h_matching(self, rels: frozenset[Relation], pos: np.ndarray) -> int:
        forced = {oid for oid, _ in self.unmet_pins(pos)} | self.cluttered(pos)
        used = set(forced)
        matched = 0
        for r in sorted(self.missing(rels)):
            if r.a not in used and r.b not in used:
                used.update((r.a, r.b))
                matched += 1
        return len(forced) + matched

    # ----- preconditions -----
    def clear_on_top(self, node: _Node, a: int) -> bool:
        above = node.pos[a] + np.array([0.0, 0.0, self.e])
        return cell_is_free(above, node.pos, node.yaw, self.e, exclude=a)

    def can_place(self, node: _Node, a: int, target: np.ndarray) -> bool:
        """is-clear for the target cell (block `a` itself ignored) and not off the table's extent."""
        if float(np.max(np.abs(node.pos[a] - target))) < 1e-6:
            return False
        return cell_is_free(target, node.pos, node.yaw, self.e, exclude=a)

    def supported(self, child: _Node, a: int, target: np.ndarray) -> bool:
        """will-not-be-floating: on the table (grounding) or on top of a block (the new scene graph)."""
        if abs(float(target[2]) - self.e / 2) < 0.25 * self.e:
            return self._on_table(target)
        oid = self.p.ids[a]
        return any(r.direction is Direction.TOP and r.a == oid for r in child.rels)

    def settled(self, node: _Node, oid: int, memo: dict[int, bool]) -> bool:
        """A goal block whose goal relations (and pin) hold, standing on settled blocks."""
        if self.p.targets:
            return self.in_place(node, oid, memo)
        if oid in memo:
            return memo[oid]
        memo[oid] = False
        if oid not in self.p.goal_objects:
            return False
        mine = [r for r in self.p.goal if oid in (r.a, r.b)]
        if any(r not in node.rels for r in mine):
            return False
        if any(o == oid for o, _ in self.unmet_pins(node.pos)):
            return False
        below = [r.b for r in node.rels if r.direction is Direction.TOP and r.a == oid]
        ok = all(self.settled(node, b, memo) for b in below)
        memo[oid] = ok
        return ok

    def park_distances(self, node: _Node) -> np.ndarray:
        """Squared xy distances (pool, n) from every candidate spot to every block."""
        pool = self.p.park_pool
        return ((pool[:, None, :2] - node.pos[None, :, :2]) ** 2).sum(axis=2)

    def park_spot(self, d2: np.ndarray, a: int) -> np.ndarray | None:
        """The first spot of the pool far enough from every block but `a` and from the goal's cells."""
        if d2.shape[0] == 0:
            return None
        others = np.delete(d2, a, axis=1)
        ok = self._pool_ok.copy()
        if others.shape[1]:
            ok &= others.min(axis=1) >= (PARK_GAP * self.e) ** 2
        hits = np.flatnonzero(ok)
        return self.p.park_pool[hits[0]] if len(hits) else None

    # ----- successors -----
    def successors(self, node: _Node) -> list[_Node]:
        ids = self.p.ids
        clear: dict[int, bool] = {}

        def is_clear(row: int) -> bool:
            if row not in clear:
                clear[row] = self.clear_on_top(node, row)
            return clear[row]

        proposals = self.placed_proposals(node) if self.p.targets else self.relational_proposals(node)
        h_now = self.h_missing(node.rels, node.pos)
        out: list[_Node] = []
        seen: set[tuple[int, tuple[int, int, int]]] = set()
        for a, target, step_info in proposals:
            k = (a, self._rkey(target))
            if k in seen:
                continue
            seen.add(k)
            if not is_clear(a) or not self.can_place(node, a, target):
                continue
            kid = self.child(node, a, target, step_info)
            if not self.supported(kid, a, target):
                continue
            if self.prune and step_info.kind == "move" and self.h_missing(kid.rels, kid.pos) >= h_now:
                continue
            out.append(kid)
        memo: dict[int, bool] = {}
        d2 = self.park_distances(node)
        for a in self.movable:
            oid = ids[a]
            if not is_clear(a) or self.settled(node, oid, memo) or not self.may_park(node, a):
                continue
            spot = self.park_spot(d2, a)
            if spot is None:
                continue
            out.append(self.child(node, a, spot, Step(oid, _vec(node.pos[a]), _vec(spot), "place-random")))
        return out

    def may_park(self, node: _Node, a: int) -> bool:
        """place-random is worth trying: fully relational, or the block is in the way or stacked.

        With known cells, a block on the table outside every goal cell and every cell to clear
        is in nobody's way: parking it changes nothing the goal needs.
        """
        if not self.p.targets:
            return True
        p = node.pos[a]
        if p[2] > 0.75 * self.e:
            return True
        return bool(
            (np.max(np.abs(self._needed - p), axis=1) < 1.21 * self.e).any()
        )  # a turned cube reaches 1.21 e

    def in_place(self, node: _Node, oid: int, memo: dict[int, bool]) -> bool:
        """A block at its target cell, on blocks at theirs (or on the table)."""
        if oid in memo:
            return memo[oid]
        t = self.p.targets.get(oid)
        p = node.pos[self.index[oid]]
        ok = t is not None and max(abs(p[0] - t[0]), abs(p[1] - t[1]), abs(p[2] - t[2])) <= 0.25 * self.e
        below = self._below.get(oid)
        if ok and below is not None:
            ok = self.in_place(node, below, memo)
        memo[oid] = ok
        return ok

    def placed_proposals(self, node: _Node) -> list[tuple[int, np.ndarray, Step]]:
        """move(rel, a, b) putting a goal block into its cell next to a block already in place."""
        out: list[tuple[int, np.ndarray, Step]] = []
        memo: dict[int, bool] = {}
        pinned = {oid for oid, _ in self.p.pins}
        for oid, (t, links) in self._links.items():
            if oid not in self.p.movable or self.in_place(node, oid, memo):
                continue
            i = self.index[oid]
            if oid in pinned:
                out.append((i, np.asarray(t), Step(oid, _vec(node.pos[i]), t, "place-at")))
                continue
            for d, ref in links:
                if self.in_place(node, ref, memo):
                    out.append((i, np.asarray(t), Step(oid, _vec(node.pos[i]), t, "move", d, ref)))
                    break
        return out

    def relational_proposals(self, node: _Node) -> list[tuple[int, np.ndarray, Step]]:
        """move(rel, a, b) creating a missing goal relation, wherever b stands; place-at for pins."""
        e, movable_ids = self.e, self.p.movable
        proposals: list[tuple[int, np.ndarray, Step]] = []
        for r in sorted(self.missing(node.rels)):
            step = np.array(r.direction.unit, float) * e
            ia, ib = self.index[r.a], self.index[r.b]
            if r.a in movable_ids:
                t = node.pos[ib] + step
                proposals.append((ia, t, Step(r.a, _vec(node.pos[ia]), _vec(t), "move", r.direction, r.b)))
            if r.b in movable_ids and r.direction in _OPPOSITE:
                t = node.pos[ia] - step
                d = _OPPOSITE[r.direction]
                proposals.append((ib, t, Step(r.b, _vec(node.pos[ib]), _vec(t), "move", d, r.a)))
        for oid, at in self.unmet_pins(node.pos):
            if oid in movable_ids:
                i = self.index[oid]
                proposals.append((i, np.asarray(at, float), Step(oid, _vec(node.pos[i]), at, "place-at")))
        return proposals


def search(
    problem: Problem,
    heuristic: str = "missing-relations",
    greedy_pruning: bool = True,
    max_expansions: int = 20_000,
) -> SearchResult:
    """A* (f = g + h, ties to the smaller h) from the problem's start to a state meeting the goal.

    heuristic: a name in HEURISTICS. greedy_pruning: the paper's pruning of move(rel, a, b).
    max_expansions: budget; CannotBeDoneError when it runs out or the reachable states end.
    """
    if heuristic not in HEURISTICS:
        raise ValueError(f"unknown heuristic {heuristic!r} (expected one of: {', '.join(HEURISTICS)})")
    s = _Search(problem, heuristic, greedy_pruning)
    root = s.root()
    counter = itertools.count()
    frontier: list[tuple[int, int, int, _Node]] = []
    h0 = s.h_fn(root.rels, root.pos)
    heapq.heappush(frontier, (h0, h0, next(counter), root))
    best: dict[bytes, int] = {root.key: 0}
    expansions = 0
    while frontier:
        _f, _h, _c, node = heapq.heappop(frontier)
        if best.get(node.key, 1 << 30) < node.g:
            continue
        if s.h_missing(node.rels, node.pos) == 0:
            steps: list[Step] = []
            cur: _Node | None = node
            while cur is not None and cur.step is not None:
                steps.append(cur.step)
                cur = cur.parent
            return SearchResult(tuple(reversed(steps)), expansions)
        expansions += 1
        if expansions > max_expansions:
            break
        for kid in s.successors(node):
            if best.get(kid.key, 1 << 30) <= kid.g:
                continue
            best[kid.key] = kid.g
            h = s.h_fn(kid.rels, kid.pos)
            heapq.heappush(frontier, (kid.g + h, h, next(counter), kid))
    why = "the search budget ran out" if expansions > max_expansions else "no reachable state meets the goal"
    raise CannotBeDoneError(f"no plan: {why} after {expansions} expansions")


HEURISTICS: tuple[str, ...] = ("missing-relations", "admissible")


def breadth_first(problem: Problem, max_depth: int = 6, max_nodes: int = 200_000) -> SearchResult | None:
    """Exhaustive breadth-first search over the same actions, no heuristic, no pruning.

    The reference the planner's plan lengths are checked against on small cases: the first goal
    state found is a shortest plan over the action space. None when none exists within `max_depth`.
    """
    s = _Search(problem, "missing-relations", greedy_pruning=False)
    layer = [s.root()]
    seen = {layer[0].key}
    nodes = 0
    for _depth in range(max_depth + 1):
        nxt: list[_Node] = []
        for node in layer:
            if s.h_missing(node.rels, node.pos) == 0:
                steps: list[Step] = []
                cur: _Node | None = node
                while cur is not None and cur.step is not None:
                    steps.append(cur.step)
                    cur = cur.parent
                return SearchResult(tuple(reversed(steps)), nodes)
        for node in layer:
            nodes += 1
            if nodes > max_nodes:
                return None
            for kid in s.successors(node):
                if kid.key not in seen:
                    seen.add(kid.key)
                    nxt.append(kid)
        layer = nxt
    return None

"""Expanding a search node: successor states by move(rel, a, b), place-random and place-at.

State: where every block is, with its camera boxes and the scene graph they give (`scene_graph`),
updated incrementally when one block moves. See `spg.goal.search` for the actions and their
preconditions.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from spg.core.types import Direction, Vec3
from spg.goal.geometry import cell_is_free
from spg.goal.problem import Problem, Step
from spg.goal.scene_graph import CANONICAL, block_boxes, head_boxes, relations_from_boxes, similarity
from spg.goal.types import Relation

_OPPOSITE = {Direction.RIGHT: Direction.LEFT, Direction.BACK: Direction.FRONT}
PARK_GAP = 1.6  # edges: a parked block keeps this far (centre to centre) from every other block
RESERVED_GAP = 1.5  # edges: and this far from the goal's cells


class Node:
    """A search node: positions (n, 3), yaws, boxes, head boxes, scene graph, cost g, parent, step, key."""

    __slots__ = ("pos", "yaw", "boxes", "heads", "rels", "g", "parent", "step", "key")

    def __init__(
        self,
        pos: np.ndarray,
        yaw: np.ndarray,
        boxes: np.ndarray,
        heads: np.ndarray,
        rels: frozenset[Relation],
        g: int,
        parent: Node | None,
        step: Step | None,
        key: bytes,
    ) -> None:
        self.pos, self.yaw, self.boxes, self.heads = pos, yaw, boxes, heads
        self.rels: frozenset[Relation] = rels
        self.g: int = g
        self.parent: Node | None = parent
        self.step: Step | None = step
        self.key: bytes = key


def vec3(p: np.ndarray) -> Vec3:
    return (float(p[0]), float(p[1]), float(p[2]))


class Expander:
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
    def root(self) -> Node:
        p = self.p
        boxes = block_boxes(p.camera, p.positions, p.yaws, self.e)
        heads = head_boxes(p.camera, p.positions, self.e)
        rels = frozenset(relations_from_boxes(p.ids, boxes, heads, self.e, p.threshold))
        pos = np.asarray(p.positions, float).copy()
        return Node(
            pos, np.asarray(p.yaws, float).copy(), boxes, heads, rels, 0, None, None, self.key_of(pos)
        )

    def child(self, node: Node, a: int, target: np.ndarray, step: Step) -> Node:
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
        return Node(pos, yaw, boxes, heads, frozenset(rels), node.g + 1, node, step, self.key_of(pos))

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
    def clear_on_top(self, node: Node, a: int) -> bool:
        above = node.pos[a] + np.array([0.0, 0.0, self.e])
        return cell_is_free(above, node.pos, node.yaw, self.e, exclude=a)

    def can_place(self, node: Node, a: int, target: np.ndarray) -> bool:
        """is-clear for the target cell (block `a` itself ignored) and not off the table's extent."""
        if float(np.max(np.abs(node.pos[a] - target))) < 1e-6:
            return False
        return cell_is_free(target, node.pos, node.yaw, self.e, exclude=a)

    def supported(self, child: Node, a: int, target: np.ndarray) -> bool:
        """will-not-be-floating: on the table (grounding) or on top of a block (the new scene graph)."""
        if abs(float(target[2]) - self.e / 2) < 0.25 * self.e:
            return self._on_table(target)
        oid = self.p.ids[a]
        return any(r.direction is Direction.TOP and r.a == oid for r in child.rels)

    def settled(self, node: Node, oid: int, memo: dict[int, bool]) -> bool:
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

    def park_distances(self, node: Node) -> np.ndarray:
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
    def successors(self, node: Node) -> list[Node]:
        ids = self.p.ids
        clear: dict[int, bool] = {}

        def is_clear(row: int) -> bool:
            if row not in clear:
                clear[row] = self.clear_on_top(node, row)
            return clear[row]

        proposals = self.placed_proposals(node) if self.p.targets else self.relational_proposals(node)
        h_now = self.h_missing(node.rels, node.pos)
        out: list[Node] = []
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
            out.append(self.child(node, a, spot, Step(oid, vec3(node.pos[a]), vec3(spot), "place-random")))
        return out

    def may_park(self, node: Node, a: int) -> bool:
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

    def in_place(self, node: Node, oid: int, memo: dict[int, bool]) -> bool:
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

    def placed_proposals(self, node: Node) -> list[tuple[int, np.ndarray, Step]]:
        """move(rel, a, b) putting a goal block into its cell next to a block already in place."""
        out: list[tuple[int, np.ndarray, Step]] = []
        memo: dict[int, bool] = {}
        pinned = {oid for oid, _ in self.p.pins}
        for oid, (t, links) in self._links.items():
            if oid not in self.p.movable or self.in_place(node, oid, memo):
                continue
            i = self.index[oid]
            if oid in pinned:
                out.append((i, np.asarray(t), Step(oid, vec3(node.pos[i]), t, "place-at")))
                continue
            for d, ref in links:
                if self.in_place(node, ref, memo):
                    out.append((i, np.asarray(t), Step(oid, vec3(node.pos[i]), t, "move", d, ref)))
                    break
        return out

    def relational_proposals(self, node: Node) -> list[tuple[int, np.ndarray, Step]]:
        """move(rel, a, b) creating a missing goal relation, wherever b stands; place-at for pins."""
        e, movable_ids = self.e, self.p.movable
        proposals: list[tuple[int, np.ndarray, Step]] = []
        for r in sorted(self.missing(node.rels)):
            step = np.array(r.direction.unit, float) * e
            ia, ib = self.index[r.a], self.index[r.b]
            if r.a in movable_ids:
                t = node.pos[ib] + step
                proposals.append((ia, t, Step(r.a, vec3(node.pos[ia]), vec3(t), "move", r.direction, r.b)))
            if r.b in movable_ids and r.direction in _OPPOSITE:
                t = node.pos[ia] - step
                d = _OPPOSITE[r.direction]
                proposals.append((ib, t, Step(r.b, vec3(node.pos[ib]), vec3(t), "move", d, r.a)))
        for oid, at in self.unmet_pins(node.pos):
            if oid in movable_ids:
                i = self.index[oid]
                proposals.append((i, np.asarray(at, float), Step(oid, vec3(node.pos[i]), at, "place-at")))
        return proposals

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

from spg.core.errors import CannotBeDoneError
from spg.goal.expansion import Expander, Node
from spg.goal.problem import Problem, SearchResult, Step

__all__ = ["HEURISTICS", "Problem", "SearchResult", "Step", "breadth_first", "search"]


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
    s = Expander(problem, heuristic, greedy_pruning)
    root = s.root()
    counter = itertools.count()
    frontier: list[tuple[int, int, int, Node]] = []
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
            cur: Node | None = node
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
    s = Expander(problem, "missing-relations", greedy_pruning=False)
    layer = [s.root()]
    seen = {layer[0].key}
    nodes = 0
    for _depth in range(max_depth + 1):
        nxt: list[Node] = []
        for node in layer:
            if s.h_missing(node.rels, node.pos) == 0:
                steps: list[Step] = []
                cur: Node | None = node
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

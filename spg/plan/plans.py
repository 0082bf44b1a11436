"""From search leaves to the top-k plans: trim no-effect actions, label merged actions, rank.

Ranking: accumulated (undiscounted) reward first; among equal rewards the shorter plan, then
the one with fewer distinct action kinds (the more regular, easier to generalise), then text.
Where several actions had the same effect (keep_at_head = row(1) = tower(1) ...), the label is
chosen to keep the plan regular: a kind the plan already uses (towers of 1..n in a staircase,
a final row(1) in a pyramid), else the primitive keep_at_head.
"""

from __future__ import annotations

from collections import Counter
from typing import Iterable, Sequence

from spg.core.types import Action, Direction, KeepAtHead, MakeConcept, MoveHead, Plan, ResetHead, StoreHead
from spg.plan.abstract_model import AbstractModel, State
from spg.plan.mcts import Node, is_placing
from spg.world.lattice import Cell

Step = tuple[Action, ...]  # equivalent actions, representative first
_EMPTY: frozenset[Cell] = frozenset()
_HEAD_KEPT: frozenset[type] = frozenset({KeepAtHead, MakeConcept})  # actions that leave the head where it is
_AXIS_DIRS = (
    (Direction.LEFT, Direction.RIGHT),
    (Direction.FRONT, Direction.BACK),
    (Direction.TOP, Direction.TOP),
)


def kind(action: Action) -> str:
    """What an action is, ignoring sizes: 'keep', 'move:right', 'make:tower', 'store', 'reset'.

    A registered primitive's action is its own kind (its call text).
    """
    if isinstance(action, MoveHead):
        return f"move:{action.direction.value}"
    if isinstance(action, MakeConcept):
        return f"make:{action.concept}"
    if isinstance(action, KeepAtHead):
        return "keep"
    if isinstance(action, StoreHead):
        return "store"
    return "reset" if isinstance(action, ResetHead) else str(action)


def _placements(model: AbstractModel, actions: Sequence[Action]) -> tuple[Cell, ...] | None:
    """The cells a plan fills, in order (None if it is invalid)."""
    outs = model.replay(actions)
    return None if outs is None else tuple(c for o in outs for c in o.cells)


def _drop_idle_stack(model: AbstractModel, steps: list[Step]) -> list[Step]:
    """Remove stores never reset, and store/reset pairs whose reset leaves the head where it is."""
    head: Cell = (0, 0, 0)
    stack: list[tuple[Cell, int]] = []
    drop: set[int] = set()
    for i, st in enumerate(steps):
        a = st[0]
        if isinstance(a, MoveHead):
            out = model.move(State(head, (), _EMPTY, 0), a)
            if out is None:
                return steps
            head = out.state.head
        elif isinstance(a, StoreHead):
            stack.append((head, i))
        elif isinstance(a, ResetHead):
            cell, j = stack.pop()
            if cell == head:
                drop.update((i, j))
            head = cell
        elif type(a) not in _HEAD_KEPT:
            return steps  # a registered primitive: where it leaves the head is its own business
    drop.update(j for _, j in stack)
    return [st for i, st in enumerate(steps) if i not in drop]


def _net_moves(steps: list[Step]) -> list[Step]:
    """Rewrite each run of head moves as its net displacement, longest axis first (ties: x, y, z)."""
    out: list[Step] = []
    run: list[int] = [0, 0, 0]

    def flush() -> None:
        """Emit the pending run of moves."""
        axes = sorted(range(3), key=lambda i: (-abs(run[i]), i))
        for i in axes:
            d = _AXIS_DIRS[i][run[i] > 0]
            out.extend([(MoveHead(d),)] * abs(run[i]))
        run[:] = [0, 0, 0]

    for st in steps:
        if isinstance(st[0], MoveHead):
            u = st[0].direction.unit
            run[:] = [run[i] + u[i] for i in range(3)]
        else:
            flush()
            out.append(st)
    flush()
    return out


def trim(model: AbstractModel, steps: Sequence[Step]) -> list[Step]:
    """Drop actions with no effect on placements (trailing moves, idle stack use, back-and-forth).

    Each run of moves becomes its net displacement; every rewrite is checked by replay.
    """
    original = _placements(model, [s[0] for s in steps])
    cur = list(steps)
    while cur and not is_placing(cur[-1][0]):
        cur.pop()
    for rewrite in (_net_moves, lambda st: _drop_idle_stack(model, st), _net_moves):
        for _ in range(len(cur) + 1):
            new = rewrite(cur)
            while new and not is_placing(new[-1][0]):
                new.pop()
            if new == cur or _placements(model, [s[0] for s in new]) != original:
                break
            cur = new
    return cur


def label(steps: Sequence[Step]) -> tuple[Action, ...]:
    """Pick one action per step, keeping the plan regular (see module docstring)."""
    forced = {kind(s[0]) for s in steps if len(s) == 1}
    common = Counter(kind(a) for s in steps if len(s) > 1 for a in s)
    out = []
    for s in steps:
        if len(s) == 1:
            out.append(s[0])
            continue
        out.append(max(s, key=lambda a: (kind(a) in forced, kind(a) == "keep", common[kind(a)], -s.index(a))))
    return tuple(out)


def rank_key(plan: Plan) -> tuple[float, int, int, str]:
    """Sort key: reward (desc), length, distinct kinds, text."""
    return (-round(plan.reward, 6), len(plan.actions), len({kind(a) for a in plan.actions}), str(plan))


def top_plans(
    model: AbstractModel, leaves: Iterable[Node], k: int, group_cap: int = 4000
) -> tuple[Plan, ...]:
    """The k best distinct plans over root-to-leaf paths, best first."""
    ordered = sorted(leaves, key=lambda n: (-round(n.total, 6), n.depth))
    found: dict[tuple[Action, ...], Plan] = {}
    group_total, in_group = None, 0
    for leaf in ordered:
        total = round(leaf.total, 6)
        if total != group_total:
            if len(found) >= k:
                break
            group_total, in_group = total, 0
        in_group += 1
        if in_group > group_cap:
            continue
        actions = label(trim(model, [n.alts for n in leaf.path()]))
        if actions not in found:
            found[actions] = Plan(actions, leaf.total, leaf.matched, model.n_expected)
    return tuple(sorted(found.values(), key=rank_key)[:k])

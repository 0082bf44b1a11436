"""MCTS plan search (docs/design.md, "Sketch → Plan → Generalize"; paper §4 "(Plan)" and App.
"Details for Plan-Search"): no rollouts, Q-learning backups V(s) = max_a Q(s,a),
Q(s,a) = r + gamma V(s'), UCB selection.

Variants: `mcts+l+p` (macros A_c plus the one primitive pi proposes), `mcts+l-p` (macros plus
all primitives), `mcts-l+p` (no search: follow pi greedily). One expansion = one new tree node
(one transition evaluated). Children that lead to the same state with the same reward (e.g.
keep_at_head, row(1), tower(1)) are merged into one node that remembers every equivalent
action, so the tree branches only on distinct effects; the plan writer picks the label.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass

from spg.core.movers import PrimitivePolicy
from spg.core.types import Action, Box, Direction, MakeConcept, MoveHead
from spg.lang.primitives import planned, primitive_actions
from spg.plan.abstract_model import AbstractModel, Outcome, State
from spg.plan.variants import DEFAULT_VARIANT, SEARCH_VARIANTS, SearchVariant

VARIANTS: tuple[str, ...] = SEARCH_VARIANTS.names()  # the built-in ones; the registry is authoritative


@dataclass(frozen=True)
class SearchConfig:
    """Search knobs: variant, expansion budget, discount, UCB constant, seed, early-stop slack.

    `head_stack`: with pruning, also offer store_head/reset_head where they can matter (see
    `MCTS.head_stack`); `plan_demonstration` turns it on when the first search falls short.
    """

    variant: str = DEFAULT_VARIANT
    expansions: int = 5000
    gamma: float = 0.95
    ucb_c: float = 0.3
    seed: int = 0
    extra_expansions: int = 200
    max_idle: int | None = None
    head_stack: bool = False

    def __post_init__(self) -> None:
        """Reject unknown variants early with the list of known ones (UnknownNameError)."""
        SEARCH_VARIANTS.get(self.variant)

    @property
    def search_variant(self) -> SearchVariant:
        """The registered variant this configuration names."""
        return SEARCH_VARIANTS.get(self.variant)


class Node:
    """A search-tree node: the state reached by a path and its statistics."""

    __slots__ = (
        "state",
        "parent",
        "alts",
        "reward",
        "total",
        "matched",
        "children",
        "n",
        "v",
        "live",
        "done",
        "idle",
        "depth",
    )

    def __init__(
        self,
        state: State,
        parent: Node | None,
        alts: tuple[Action, ...],
        reward: float,
        matched: int,
        idle: int,
    ) -> None:
        self.state, self.parent, self.alts, self.reward = state, parent, alts, reward
        self.total: float = reward + (parent.total if parent is not None else 0.0)
        self.matched: int = matched + (parent.matched if parent is not None else 0)
        self.depth: int = parent.depth + 1 if parent is not None else 0
        self.children: list[Node] | None = None
        self.n, self.v, self.live, self.done, self.idle = 0, 0.0, 0, False, idle

    def path(self) -> list[Node]:
        """Nodes from the root's first child down to this node."""
        out, node = [], self
        while node.parent is not None:
            out.append(node)
            node = node.parent
        return out[::-1]


@dataclass(frozen=True)
class SearchResult:
    """The search's leaves (root-to-leaf paths are the candidate plans) and its effort."""

    leaves: tuple[Node, ...]
    expansions: int
    solved: bool
    transitions: int = 0


def is_placing(action: Action) -> bool:
    """True for actions that place blocks (macros, and primitives whose row says so: keep_at_head)."""
    return isinstance(action, MakeConcept) or planned(action).places


class _Proposer:
    """Caches pi's proposal per (head cell, next expected box)."""

    def __init__(self, model: AbstractModel, policy: PrimitivePolicy) -> None:
        self.model, self.policy = model, policy
        self._cache: dict[tuple[tuple[int, int, int], Box], Action] = {}

    def __call__(self, state: State) -> Action | None:
        """The policy's primitive for this state (None once nothing is left to place)."""
        target = self.model.next_box(state)
        if target is None:
            return None
        key = (state.head, target)
        act = self._cache.get(key)
        if act is None:
            act = self._cache[key] = self.policy.propose(self.model.cell_box(state.head), target)
        return act


class MCTS:
    """One search over one demonstration's abstract model."""

    def __init__(self, model: AbstractModel, policy: PrimitivePolicy, config: SearchConfig) -> None:
        self.model, self.config = model, config
        self.propose = _Proposer(model, policy)
        self.rng = random.Random(config.seed)
        variant = config.search_variant
        self.macros, self.pruned, self.tree = variant.macros, variant.pruned, variant.tree
        # the primitives' actions tried at every step, in table order (pruned: those pi does not know)
        self.offered = primitive_actions(pruned=self.pruned)
        self.max_idle = config.max_idle if config.max_idle is not None else model.region_span + 2
        self.thr = model.limits.match_threshold
        self.expansions = 0
        self.transitions = 0
        self.solved_at: int | None = None
        self.nodes: list[Node] = []

    # ----- tree construction -----
    def _new(self, parent: Node | None, alts: tuple[Action, ...], out: Outcome | None, state: State) -> Node:
        """Create (and count) a node; terminal nodes are born done."""
        reward = out.reward if out is not None else 0.0
        matched = sum(1 for s in out.sims if s >= self.thr) if out is not None else 0
        idle = 0 if out is None or out.cells else (parent.idle + 1 if parent is not None else 1)
        node = Node(state, parent, alts, reward, matched, idle)
        self.nodes.append(node)
        if parent is not None:
            self.expansions += 1
        if self.model.is_terminal(state):
            node.done = True
            if node.matched >= self.model.n_expected and self.solved_at is None:
                self.solved_at = self.expansions
        return node

    def successors(self, node: Node) -> list[tuple[tuple[Action, ...], Outcome]]:
        """Valid distinct transitions from a node: (equivalent actions, outcome)."""
        s, model = node.state, self.model
        outs: list[Outcome | None] = []
        offered = self.offered
        if self.pruned:  # pi's proposal, and the actions of primitives pi does not know
            act = self.propose(s)
            if act is not None:
                outs.append(model.apply(s, act))
            if self.config.head_stack:
                outs.extend(self.head_stack(s, act))
        outs.extend(model.apply(s, a) for a in offered)
        if node.idle >= self.max_idle:
            outs = [o for o in outs if o is not None and o.cells]
        if self.macros:
            outs.extend(model.macros(s))
            self.transitions += len(model.macro_names)
        self.transitions += len(offered) + (1 if self.pruned else 0)
        merged: dict[tuple[State, float], tuple[list[Action], Outcome]] = {}
        for o in outs:
            if o is None:
                continue
            key = (o.state, round(o.reward, 9))
            if key in merged:
                if o.action not in merged[key][0]:
                    merged[key][0].append(o.action)
            else:
                merged[key] = ([o.action], o)
        return [(tuple(acts), o) for acts, o in merged.values()]

    def head_stack(self, s: State, proposed: Action | None) -> list[Outcome | None]:
        """store_head/reset_head beside the pruned primitive, where they can matter.

        The language has no downward move: a structure that goes up and then continues lower
        (a staircase built from primitives) needs the head stored before going up and reset
        afterwards. So store_head is offered when the policy proposes moving up, and reset_head
        when the head stack is not empty and the next expected block lies below the head.
        """
        out: list[Outcome | None] = []
        if isinstance(proposed, MoveHead) and proposed.direction is Direction.TOP:
            out.append(self.model.store(s))
        if s.stack:
            target = self.model.next_cell(s)
            if target is not None and target[2] < s.head[2]:
                out.append(self.model.reset(s))
        return out

    def _expand(self, node: Node) -> None:
        """Create all children of a leaf; its value is the best immediate reward (no rollouts)."""
        node.children = [self._new(node, alts, o, o.state) for alts, o in self.successors(node)]
        node.live = sum(1 for c in node.children if not c.done)
        node.v = max((c.reward for c in node.children), default=0.0)
        if node.live == 0:
            node.done = True

    def _select(self, node: Node) -> Node:
        """UCB over the live children: normalised Q plus exploration, seeded jitter on ties."""
        gamma, c = self.config.gamma, self.config.ucb_c
        inv = 1.0 / max(1, self.model.n_expected)
        logn = math.log(node.n + 1.0)
        best, best_u = node, -math.inf
        rnd = self.rng.random
        for ch in node.children or ():
            if ch.done:
                continue
            u = (ch.reward + gamma * ch.v) * inv + c * math.sqrt(logn / (ch.n + 1.0)) + 1e-9 * rnd()
            if u > best_u:
                best, best_u = ch, u
        return best

    def _backup(self, path: list[Node]) -> None:
        """Visit counts, Q-learning max backups, and 'done' propagation along the path."""
        gamma = self.config.gamma
        for nd in path:
            nd.n += 1
        for i in range(len(path) - 1, 0, -1):
            ch, par = path[i], path[i - 1]
            q = ch.reward + gamma * ch.v
            if q <= par.v:
                break
            par.v = q
        if path[-1].done:
            for i in range(len(path) - 1, 0, -1):
                par = path[i - 1]
                par.live -= 1
                if par.live > 0:
                    break
                par.done = True

    def run(self) -> SearchResult:
        """Search until the budget, an exhausted tree, or shortly after a full explanation."""
        root = self._new(None, (), None, self.model.initial())
        if not self.tree:
            return self._greedy(root)
        cfg = self.config
        while not root.done and self.expansions < cfg.expansions:
            path, node = [root], root
            while node.children is not None:
                child = self._select(node)
                if child is node:  # no live child (cannot happen while 'live' is consistent)
                    node.done = True
                    break
                node = child
                path.append(node)
            if node.children is None:
                self._expand(node)
            self._backup(path)
            if self.solved_at is not None and self.expansions >= self.solved_at + cfg.extra_expansions:
                break
        leaves = tuple(n for n in self.nodes if not n.children)
        return SearchResult(leaves, self.expansions, self.solved_at is not None, self.transitions)

    def _greedy(self, root: Node) -> SearchResult:
        """No tree (mcts-l+p): follow the policy's primitive at every step."""
        node = root
        while not node.done and self.expansions < self.config.expansions and node.idle < self.max_idle:
            act = self.propose(node.state)
            out = self.model.apply(node.state, act) if act is not None else None
            self.transitions += 1
            if out is None:
                break
            child = self._new(node, (out.action,), out, out.state)
            node.children = [child]
            node = child
        return SearchResult((node,), self.expansions, self.solved_at is not None, self.transitions)


__all__ = ["MCTS", "Node", "SearchConfig", "SearchResult", "VARIANTS", "is_placing"]

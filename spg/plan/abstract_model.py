"""The planner's abstract transition model over the object-centric state, on lattice cells.

A state is the head cell, the head stack, the set of placed cells and how many blocks of the
filtered object set were consumed (the demonstration says how many were placed; enough objects
are assumed). Boxes, similarities, support checks, head moves and macro footprints are cached,
so the search's hot loop is dict look-ups and small tuples (no interpreter, no numpy).

Physically impossible placements (floating: nothing below and not on the table; overlapping a
placed block or a block lying on the table; off the table) make an action invalid (None).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from spg.core.movers import AnalyticHeadMover, HeadMover
from spg.core.types import (
    Action,
    Box,
    Direction,
    KeepAtHead,
    MakeConcept,
    MoveHead,
    ResetHead,
    StoreHead,
    box_similarity,
)
from spg.lang.primitives import planned
from spg.plan.cells import CellSpace
from spg.plan.macros import MacroTable, Offsets, Sizes, make_action
from spg.plan.relevance import FAMILIES, MACRO_BUDGET, MacroChoice, choose, fitting_macros
from spg.plan.targets import DemoTargets
from spg.world.config import WorldConfig
from spg.world.lattice import Cell

KEEP = KeepAtHead()
STORE = StoreHead()
RESET = ResetHead()
MOVES: tuple[MoveHead, ...] = tuple(MoveHead(d) for d in Direction)
Chosen = tuple[Sizes, tuple[Cell, ...], tuple[float, ...]]


@dataclass(frozen=True)
class State:
    """Head cell, head stack, placed cells, and the number of blocks placed (= objects consumed)."""

    head: Cell
    stack: tuple[Cell, ...]
    placed: frozenset[Cell]
    count: int


@dataclass(frozen=True)
class Outcome:
    """One transition: the action, the next state, its reward, the cells it filled and their scores."""

    action: Action
    state: State
    reward: float
    cells: tuple[Cell, ...] = ()
    sims: tuple[float, ...] = ()


@dataclass(frozen=True)
class ModelLimits:
    """Bounds keeping the state space finite (head region margin, stack depth) and the match threshold."""

    head_margin: int = 2
    max_stack: int = 3
    match_threshold: float = 0.5
    prune_macros: bool = True  # offer only macros whose footprint fits the demo (spg.plan.relevance)
    macro_budget: int = MACRO_BUDGET  # at most this many of them (pruned search only)
    macro_family: str = FAMILIES[0]  # which, when more fit (spg.plan.relevance.FAMILIES)


def _nested(table: Sequence[tuple[Sizes, Offsets]]) -> bool:
    """True when each size's footprint starts with the previous size's footprint."""
    return all(b[1][: len(a[1])] == a[1] for a, b in zip(table, table[1:]))


class AbstractModel:
    """Transitions, validity and rewards for one demonstration (caches live on the instance)."""

    def __init__(
        self,
        targets: DemoTargets,
        macros: MacroTable | None,
        world: WorldConfig = WorldConfig(),
        head_mover: HeadMover | None = None,
        limits: ModelLimits = ModelLimits(),
    ) -> None:
        self.targets, self.limits = targets, limits
        self.cells = CellSpace(targets, world, limits.head_margin)
        self.edge, self.camera, self.n_expected = targets.edge, self.cells.camera, targets.n_expected
        self.mover = head_mover or AnalyticHeadMover(self.edge)
        self.macro_names: tuple[str, ...] = macros.names if macros is not None else ()
        self.macros_cut = False  # the budget left out macros that fit (a family chose among them)
        if macros is not None and limits.prune_macros:
            found = fitting_macros(macros, self.macro_names, self.cells.target_cells, self.n_expected)
            self.macro_names, self.macros_cut = choose(
                found, MacroChoice(limits.macro_family, limits.macro_budget)
            )
        self._sized = {n: macros.sized_grid(n, self.n_expected) for n in self.macro_names} if macros else {}
        self._offsets = {(n, s): o for n, table in self._sized.items() for s, o in table}
        self._prefix = frozenset(n for n, t in self._sized.items() if _nested(t))
        self._at_head = frozenset(n for n, t in self._sized.items() if all(o[0] == (0, 0, 0) for _, o in t))
        self._steps: dict[tuple[Cell, Direction], Cell | None] = {}
        self._fitting: dict[tuple[str, int], list[tuple[Sizes, Offsets]]] = {}
        self.cell_box, self.similarity = self.cells.cell_box, self.cells.similarity

    @property
    def region_span(self) -> int:
        """Manhattan diameter of the head region."""
        return self.cells.region_span

    def next_box(self, state: State) -> Box | None:
        """The demonstration's next expected box (for a several-box step: the first not yet matched)."""
        if state.count >= self.n_expected:
            return None
        group = self.targets.groups[state.count]
        if len(group) == 1:
            return group[0]
        thr = self.limits.match_threshold
        for box in group:
            if not any(box_similarity(self.cell_box(c), box, self.edge) >= thr for c in state.placed):
                return box
        return group[0]

    def next_cell(self, state: State) -> Cell | None:
        """The lattice cell of the demonstration's next expected block (None once all are placed)."""
        box = self.next_box(state)
        return None if box is None else self.cells.cell_of(self.camera.backproject(box))

    # ----- transitions -----
    def initial(self) -> State:
        """Head at the demonstration's start, nothing placed."""
        return State((0, 0, 0), (), frozenset(), 0)

    def is_terminal(self, state: State) -> bool:
        """True once as many blocks are placed as the demonstration placed."""
        return state.count >= self.n_expected

    def _walk(self, state: State, offs: Offsets) -> tuple[list[Cell], list[float]]:
        """The valid leading cells of a footprint placed at the head, and cumulative similarities."""
        placed, ground, n0 = state.placed, self.cells.ground, state.count
        hx, hy, hz = state.head
        new: set[Cell] = set()
        cells: list[Cell] = []
        cum, acc = [0.0], 0.0
        free, sim, known = self.cells.statically_free, self.similarity, self.cells.has_box
        for j, o in enumerate(offs):
            c = (hx + o[0], hy + o[1], hz + o[2])
            if not known(c):  # project the rest of the footprint in one batch
                self.cells.ensure_boxes([(hx + q[0], hy + q[1], hz + q[2]) for q in offs[j:]])
            if c in placed or c in new or not free(c):
                break
            if c[2] != ground:
                below = (c[0], c[1], c[2] - 1)
                if below not in placed and below not in new:
                    break
            new.add(c)
            cells.append(c)
            acc += sim(c, n0 + j)
            cum.append(acc)
        return cells, cum

    def _outcome(
        self, state: State, action: Action, cells: tuple[Cell, ...], sims: tuple[float, ...]
    ) -> Outcome:
        """The outcome of filling already validated cells."""
        nxt = State(state.head, state.stack, state.placed.union(cells), state.count + len(cells))
        return Outcome(action, nxt, sum(sims), cells, sims)

    def place(self, state: State, offs: Offsets, action: Action) -> Outcome | None:
        """Fill the head-relative cells `offs` in order; None if any is impossible or too many blocks."""
        if state.count + len(offs) > self.n_expected:
            return None
        cells, cum = self._walk(state, offs)
        if len(cells) < len(offs):
            return None
        return self._outcome(state, action, tuple(cells), tuple(b - a for a, b in zip(cum, cum[1:])))

    def keep(self, state: State) -> Outcome | None:
        """keep_at_head: the next object into the head cell."""
        return self.place(state, ((0, 0, 0),), KEEP)

    def move(self, state: State, action: MoveHead) -> Outcome | None:
        """move_head(d) through the head mover, snapped to a cell; None outside the head region."""
        key = (state.head, action.direction)
        if key in self._steps:
            cell = self._steps[key]
        else:
            cs = self.cells
            cell = cs.cell_of(self.mover.move(cs.position_of(state.head), action.direction))
            cell = self._steps[key] = cell if cs.in_region(cell) and cell != state.head else None
        if cell is None:
            return None
        return Outcome(action, State(cell, state.stack, state.placed, state.count), 0.0)

    def store(self, state: State) -> Outcome | None:
        """store_head: push the head (bounded stack depth)."""
        if len(state.stack) >= self.limits.max_stack:
            return None
        return Outcome(STORE, State(state.head, state.stack + (state.head,), state.placed, state.count), 0.0)

    def reset(self, state: State) -> Outcome | None:
        """reset_head: pop the head; only with a non-empty stack."""
        if not state.stack:
            return None
        return Outcome(RESET, State(state.stack[-1], state.stack[:-1], state.placed, state.count), 0.0)

    def make(self, state: State, concept: str, size: int | Sizes) -> Outcome | None:
        """Make_<concept>(size...) at the head; the head is unchanged afterwards (concept-call rule)."""
        sizes = (size,) if isinstance(size, int) else tuple(size)
        offs = self._offsets.get((concept, sizes))
        return self.place(state, offs, make_action(concept, sizes)) if offs else None

    def choose_size(self, state: State, concept: str) -> Chosen | None:
        """The greedy size for Make_<concept> here, with its cells and similarities (None if none is valid).

        The paper picks "the smallest size that achieves the maximum average reward from the
        current state". Read literally that is always size 1 when placements are perfect (average
        1.0), so we score each valid size 1..(remaining demo placements) by matched minus
        mismatched blocks, score = sum(sim) - (blocks - sum(sim)), and take the best score, the
        smallest size on ties. A size that overshoots the demonstration loses a point per extra
        block; one that stops short forgoes the blocks it could have matched.
        """
        key = (concept, self.n_expected - state.count)
        sized = self._fitting.get(key)
        if sized is None:
            sized = self._fitting[key] = [(z, o) for z, o in self._sized.get(concept, ()) if len(o) <= key[1]]
        if not sized:
            return None
        choice, best, best_cells, best_cum = None, float("-inf"), [], [0.0]
        if concept in self._prefix:  # every size extends the previous one: one walk over the largest
            cells, cum = self._walk(state, sized[-1][1])
            for size, offs in sized:
                m = len(offs)
                if m <= len(cells) and 2.0 * cum[m] - m > best + 1e-12:
                    choice, best, best_cells, best_cum = size, 2.0 * cum[m] - m, cells[:m], cum[: m + 1]
        else:
            for size, offs in sized:
                m = len(offs)
                if m <= best:  # cannot beat the best even if every block matched
                    continue
                cells, cum = self._walk(state, offs)
                if len(cells) == m and 2.0 * cum[m] - m > best + 1e-12:
                    choice, best, best_cells, best_cum = size, 2.0 * cum[m] - m, cells, cum
        if choice is None:
            return None
        return choice, tuple(best_cells), tuple(b - a for a, b in zip(best_cum, best_cum[1:]))

    def macro(self, state: State, concept: str) -> Outcome | None:
        """Make_<concept> at the greedily chosen size (see `choose_size`), or None."""
        chosen = self.choose_size(state, concept)
        return None if chosen is None else self._outcome(state, make_action(concept, chosen[0]), *chosen[1:])

    def macros(self, state: State) -> list[Outcome]:
        """Every library macro's greedy outcome here; equal footprints share one next state."""
        head_ok = self._walk(state, ((0, 0, 0),))[0] != []
        out: list[Outcome] = []
        seen: dict[tuple[Cell, ...], Outcome] = {}
        for name in self.macro_names:
            if not head_ok and name in self._at_head:
                continue
            chosen = self.choose_size(state, name)
            if chosen is None:
                continue
            size, cells, sims = chosen
            prev = seen.get(cells)
            if prev is None:
                prev = seen[cells] = self._outcome(state, make_action(name, size), cells, sims)
                out.append(prev)
            else:
                out.append(Outcome(make_action(name, size), prev.state, prev.reward, cells, sims))
        return out

    def apply(self, state: State, action: Action) -> Outcome | None:
        """Any grounded action (macros with their explicit size); None if invalid.

        A primitive's action runs its row's transition (spg.lang.primitives.planned); TypeError
        for an action no row plans.
        """
        if isinstance(action, MakeConcept):
            return self.make(state, action.concept, action.args)
        transition = planned(action).transition
        if transition is None:  # registration refuses such a row
            raise TypeError(f"{action!r} has no abstract transition")
        out: Outcome | None = transition(self, state, action)
        return out

    def replay(self, actions: Sequence[Action]) -> list[Outcome] | None:
        """Execute a plan from the initial state; None if any step is invalid."""
        state, out = self.initial(), []
        for a in actions:
            o = self.apply(state, a)
            if o is None:
                return None
            out.append(o)
            state = o.state
        return out

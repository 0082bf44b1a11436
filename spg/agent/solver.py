"""Slot -> block assignment under the constraints, with Z3; unsat cores name the conflicting constraints.

Blocks of the same colour and shape are interchangeable, so Z3 chooses a kind (colour, shape) per
slot, within the counts the scene holds; concrete blocks are then taken in id order per kind.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from dataclasses import dataclass
from typing import Sequence

import z3

from spg.agent.constraints import (
    FACE_OFFSETS,
    OFFSETS,
    AdjacentDiffer,
    AllDifferent,
    AllSame,
    Alternating,
    BaseWidth,
    Constraint,
    CountOf,
    Kind,
    Near,
    NeighbourImplies,
    NoneOf,
    NotNear,
    Only,
    Position,
    Rest,
    SameAsNeighbour,
    SameSizeAs,
    Total,
    base_width_of,
    kinds_of,
    place_indices,
)
from spg.agent.find_size import SceneBlock
from spg.agent.slots import Cell, Slot
from spg.core.errors import CannotBeDoneError

KindKey = tuple[str, str]
SUPPLY = "the blocks available"


@dataclass(frozen=True)
class Solution:
    """The kind and the block chosen for every slot (build order), and the solver's time (s)."""

    kinds: tuple[KindKey, ...]
    block_ids: tuple[int, ...]
    seconds: float


def _add(a: Cell, b: Cell) -> Cell:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def neighbour_pairs(slots: Sequence[Slot], offset: Cell) -> list[tuple[int, int]]:
    """(i, j) with slot j's cell = slot i's cell + offset."""
    where = {s.cell: s.index for s in slots}
    return [(s.index, where[_add(s.cell, offset)]) for s in slots if _add(s.cell, offset) in where]


def _matches(kind: Kind, color: str, shape: str) -> bool:
    """Kind.matches on a projected kind (a blurred attribute is never mentioned by `kind`)."""
    return (kind.color is None or kind.color == color) and (kind.shape is None or kind.shape == shape)


class _Encoding:
    """The Z3 variables of one problem: a kind index per slot (an Int in [0, K)).

    When the kinds differ in one attribute only, neighbour relations are (in)equalities of these
    indices; otherwise colour and shape are auxiliary Booleans, one per value. Counts are
    pseudo-Boolean constraints over `slot == kind`, which Z3 solves natively.
    """

    def __init__(self, n: int, kinds: list[KindKey]) -> None:
        self.kinds = kinds
        self.k = [z3.Int(f"slot{i}") for i in range(n)]
        self.x = [[v == j for j in range(len(kinds))] for v in self.k]
        self.base: list[z3.BoolRef] = [z3.And(v >= 0, v < len(kinds)) for v in self.k]
        self.single: set[str] = set()
        self.values: dict[str, list[str]] = {
            "color": sorted({c for c, _ in kinds}),
            "shape": sorted({s for _, s in kinds}),
        }
        self.flags: dict[str, list[list[z3.BoolRef]]] = {}
        for attribute, values in self.values.items():
            pos = 0 if attribute == "color" else 1
            if values == [ANY_VALUE]:
                continue
            if len(set(values)) == len(kinds):  # the kinds differ in this attribute only
                order = [next(j for j, k in enumerate(kinds) if k[pos] == v) for v in values]
                self.flags[attribute] = [[row[j] for j in order] for row in self.x]
                self.single.add(attribute)
                continue
            table = []
            for i in range(n):
                row = []
                for v in values:
                    f = z3.Bool(f"slot{i}_{attribute}_{v}")
                    self.base.append(f == z3.Or([self.x[i][j] for j, k in enumerate(kinds) if k[pos] == v]))
                    row.append(f)
                table.append(row)
            self.flags[attribute] = table

    def is_(self, kind: Kind, i: int) -> z3.BoolRef:
        """Slot i holds a block of `kind`."""
        js = [j for j, (c, s) in enumerate(self.kinds) if _matches(kind, c, s)]
        return z3.Or([self.x[i][j] for j in js]) if js else z3.BoolVal(False)

    def same(self, attribute: str, i: int, j: int) -> z3.BoolRef:
        """Slots i and j have the same colour (shape)."""
        if attribute in self.single:
            return self.k[i] == self.k[j]
        a, b = self.flags[attribute][i], self.flags[attribute][j]
        return z3.And([fa == fb for fa, fb in zip(a, b)])

    def differ(self, attribute: str, i: int, j: int) -> z3.BoolRef:
        """Slots i and j have different colours (shapes)."""
        if attribute in self.single:
            return self.k[i] != self.k[j]
        a, b = self.flags[attribute][i], self.flags[attribute][j]
        return z3.And([z3.Not(z3.And(fa, fb)) for fa, fb in zip(a, b)])

    def value(self, attribute: str, i: int) -> z3.ArithRef:
        """Slot i's colour (shape) as an integer: the index of its value."""
        if attribute in self.single:
            return self.k[i]
        flags = self.flags[attribute][i]
        out: z3.ArithRef = z3.IntVal(0)
        for j, f in enumerate(flags[1:], start=1):
            out = z3.If(f, z3.IntVal(j), out)
        return out

    def count(self, kind: Kind, op: str, n: int) -> z3.BoolRef:
        """How many slots hold a block of `kind`, compared with n ('exactly', 'at least', 'at most')."""
        terms = [(self.is_(kind, i), 1) for i in range(len(self.x))]
        if op == "exactly":
            return z3.PbEq(terms, n)
        return z3.PbGe(terms, n) if op == "at least" else z3.PbLe(terms, n)


def _encode(c: Constraint, e: _Encoding, slots: Sequence[Slot]) -> list[z3.BoolRef]:
    """The Z3 formulas of one constraint."""
    n = len(slots)
    if isinstance(c, SameAsNeighbour):
        pairs = neighbour_pairs(slots, OFFSETS[c.direction])
        return [e.same(c.attribute, i, j) if c.same else e.differ(c.attribute, i, j) for i, j in pairs]
    if isinstance(c, AdjacentDiffer):
        return [
            e.differ(c.attribute, i, j) for off in FACE_OFFSETS[::2] for i, j in neighbour_pairs(slots, off)
        ]
    if isinstance(c, NeighbourImplies):
        pairs = neighbour_pairs(slots, c.reference_offset)
        return [z3.Implies(e.is_(c.condition, j), e.is_(c.consequence, i)) for i, j in pairs]
    if isinstance(c, NotNear):
        out = []
        for off in FACE_OFFSETS:
            for i, j in neighbour_pairs(slots, off):
                out.append(z3.Not(z3.And(e.is_(c.subject, i), z3.Or([e.is_(o, j) for o in c.others]))))
        return out
    if isinstance(c, Alternating):
        if not c.values:
            return [e.differ(c.attribute, i, i + 1) for i in range(n - 1)]
        m = len(c.values)
        phase = z3.Int(f"phase_{id(c)}")
        out = [phase >= 0, phase < m]
        for i in range(n):
            out += [z3.Implies(phase == r, e.is_(c.values[(i + r) % m], i)) for r in range(m)]
        return out
    if isinstance(c, CountOf):
        return [e.count(c.subject, c.op, c.n)]
    if isinstance(c, Only):
        return [e.is_(c.subject, i) for i in range(n)]
    if isinstance(c, NoneOf):
        return [z3.Not(e.is_(c.subject, i)) for i in range(n)]
    if isinstance(c, Rest):
        return [z3.Or([e.is_(k, i) for k in (*c.others, c.subject)]) for i in range(n)]
    if isinstance(c, Total):
        return [z3.BoolVal(n == c.n)]
    if isinstance(c, BaseWidth):
        return [z3.BoolVal(base_width_of([s.cell for s in slots]) == c.n)]
    if isinstance(c, Position):
        return [e.is_(c.subject, i) for i in place_indices(c.place, [s.cell for s in slots])]
    if isinstance(c, AllSame):
        return [e.same(c.attribute, 0, i) for i in range(1, n)] if c.attribute in e.flags else []
    if isinstance(c, AllDifferent):
        if n < 2:
            return []
        if c.attribute not in e.flags:  # one value only: any two blocks share it
            return [z3.BoolVal(False)]
        return [z3.Distinct([e.value(c.attribute, i) for i in range(n)])]
    if isinstance(c, Near):
        out = []
        around: dict[int, list[int]] = {i: [] for i in range(n)}
        for off in FACE_OFFSETS:
            for i, j in neighbour_pairs(slots, off):
                around[i].append(j)
        for i in range(n):
            touching = [e.is_(o, j) for j in around[i] for o in c.others]
            out.append(z3.Implies(e.is_(c.subject, i), z3.Or(touching) if touching else z3.BoolVal(False)))
        return out
    if isinstance(c, SameSizeAs):
        return []  # resolved into the size before solving (find_size); re-checked on the scene
    raise TypeError(f"no encoding for {c!r}")


ANY_VALUE = "*"


def _attributes_used(constraints: Sequence[Constraint]) -> frozenset[str]:
    """Which attributes (color, shape) the constraints can tell apart."""
    used: set[str] = set()
    for c in constraints:
        if isinstance(c, (SameAsNeighbour, AdjacentDiffer, AllSame, AllDifferent)) or (
            isinstance(c, Alternating) and not c.values
        ):
            used.add(c.attribute)
        for k in kinds_of(c):
            used |= {a for a, v in (("color", k.color), ("shape", k.shape)) if v is not None}
    return frozenset(used)


def _project(key: KindKey, used: frozenset[str]) -> KindKey:
    """A kind with the attributes no constraint mentions blurred (blocks then interchangeable)."""
    return (key[0] if "color" in used else ANY_VALUE, key[1] if "shape" in used else ANY_VALUE)


def _count_text(n: int, kind: Kind) -> str:
    """'1 red cube', '3 red cubes', '1 blue die', '2 blue dice', '2 blocks'."""
    return f"{n} {kind.text(plural=n != 1)}"


def _supply_text(supply: Counter[KindKey]) -> str:
    """'3 red cubes, 2 blue dice, 1 red cube' (most first)."""
    return ", ".join(_count_text(n, Kind(c, s)) for (c, s), n in supply.most_common()) or "none"


def _needs(c: Constraint, n: int, supply: Counter[KindKey]) -> str:
    """'needs 6 red blocks, the scene has 3' for constraints that demand a number of a kind."""

    def have(kind: Kind) -> int:
        return sum(v for (col, shp), v in supply.items() if kind.matches(col, shp))

    if isinstance(c, Only):
        return f"needs {_count_text(n, c.subject)}, the scene has {have(c.subject)}"
    if isinstance(c, CountOf) and c.op != "at most":
        return f"needs {_count_text(c.n, c.subject)}, the scene has {have(c.subject)}"
    if isinstance(c, Alternating) and c.values:
        m = len(c.values)
        need = ", ".join(_count_text(math.floor(n / m), v) for v in c.values)
        have_text = ", ".join(_count_text(have(v), v) for v in c.values)
        return f"needs at least {need}, the scene has {have_text}"
    return ""


def solve(
    slots: Sequence[Slot],
    constraints: Sequence[Constraint],
    candidates: Sequence[SceneBlock],
    what: str,
    timeout_ms: int = 20_000,
    note: str = "",
) -> Solution:
    """Choose a block for every slot satisfying every constraint (CannotBeDoneError if impossible).

    slots: the structure's slots in build order; candidates: the blocks that may be used (already
    restricted to the build part's filter); what: the structure in words, for messages; note:
    added to not-enough-blocks messages (e.g. which blocks were left out and why).
    """
    t0 = time.perf_counter()
    n = len(slots)
    supply = Counter((b.color, b.shape) for b in candidates)
    if n > len(candidates):
        raise CannotBeDoneError(
            f"not enough blocks: {what} needs {_count_text(n, Kind())}, the scene has {len(candidates)} "
            "that can be used "
            f"({_supply_text(supply)}){note}"
        )
    used = _attributes_used(constraints)
    grouped = Counter(_project(key, used) for key in supply.elements())
    kinds = sorted(grouped)
    enc = _Encoding(n, kinds)
    solver = z3.Solver()
    solver.set("core.minimize", True)
    solver.set("timeout", timeout_ms)
    solver.add(enc.base)
    names: dict[str, Constraint | None] = {SUPPLY: None}
    limits = [z3.PbLe([(enc.x[i][j], 1) for i in range(n)], grouped[key]) for j, key in enumerate(kinds)]
    solver.assert_and_track(z3.And(limits), z3.Bool(SUPPLY))
    for idx, c in enumerate(constraints):
        label = f"c{idx}: {c.text()}"
        names[label] = c
        solver.assert_and_track(z3.And(_encode(c, enc, slots)), z3.Bool(label))
    verdict = solver.check()
    if verdict == z3.unknown:
        raise CannotBeDoneError(f"the constraint solver gave up ({solver.reason_unknown()})")
    if verdict == z3.unsat:
        raise CannotBeDoneError(_conflict(solver, names, n, supply, what) + note)
    model = solver.model()
    chosen = [
        kinds[next(j for j, v in enumerate(row) if z3.is_true(model.eval(v, model_completion=True)))]
        for row in enc.x
    ]
    pools = {
        key: sorted(b.id for b in candidates if _project((b.color, b.shape), used) == key) for key in kinds
    }
    ids = tuple(pools[key].pop(0) for key in chosen)
    by_id = {b.id: (b.color, b.shape) for b in candidates}
    return Solution(tuple(by_id[i] for i in ids), ids, time.perf_counter() - t0)


def _conflict(
    solver: z3.Solver, names: dict[str, Constraint | None], n: int, supply: Counter[KindKey], what: str
) -> str:
    """The message of an unsat core: the conflicting constraints by their text."""
    core = {str(b) for b in solver.unsat_core()}
    # in the order the instruction gave them (Z3's core has no order of its own)
    named = [k for c, k in names.items() if c in core and k is not None]
    texts = [f'"{k.text()}"' for k in named]
    if SUPPLY in core:
        needs = [x for k in named if (x := _needs(k, n, supply))]
        why = f" ({'; '.join(needs)})" if needs else ""
        lead = f"not enough blocks: {what} with " + " and ".join(texts) if texts else "not enough blocks"
        return f"{lead} cannot be built from the blocks available{why}: {_supply_text(supply)}"
    return "unsatisfiable: these constraints conflict for " + what + ": " + " and ".join(texts)

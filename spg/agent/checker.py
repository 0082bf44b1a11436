"""The independent checker: every constraint re-checked on the final physical scene.

It never sees the solver's model or the assignment: it executes the concept's program again on
the lattice to know which cells the structure fills, looks up which block of the final scene (the
simulator's ground truth) rests in each cell, and evaluates every constraint on those blocks.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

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
    place_indices,
)
from spg.agent.find_size import SceneBlock, find_size
from spg.agent.slots import Cell, concept_slots
from spg.core.types import Scene, Vec3
from spg.lang import ConceptDef


@dataclass(frozen=True)
class Check:
    """One re-checked constraint: its text, whether the final scene satisfies it, and why not."""

    constraint: str
    satisfied: bool
    detail: str = ""


@dataclass(frozen=True)
class Observed:
    """A block found in a structure cell of the final scene."""

    id: int
    color: str
    shape: str


def scene_blocks(scene: Scene) -> list[SceneBlock]:
    """The blocks of a Scene as SceneBlocks (id, attributes, centre)."""
    return [SceneBlock(o.id, o.color, o.shape, o.pose.position) for o in scene.objects]


def observe_cells(
    scene: Scene, cells: Sequence[Cell], start: Vec3, edge: float, tolerance: float = 0.25
) -> dict[Cell, Observed]:
    """The block resting in each cell (centre within `tolerance` edges on every axis), if any."""
    blocks = scene_blocks(scene)
    if not blocks:
        return {}
    pos = np.array([b.position for b in blocks])
    out: dict[Cell, Observed] = {}
    for c in cells:
        want = np.array(start) + np.array(c, dtype=float) * edge
        gap = np.abs(pos - want).max(axis=1)
        i = int(gap.argmin())
        if gap[i] < tolerance * edge:
            b = blocks[i]
            out[c] = Observed(b.id, b.color, b.shape)
    return out


def _plus(a: Cell, b: Cell) -> Cell:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _value(o: Observed, attribute: str) -> str:
    return o.color if attribute == "color" else o.shape


def _is(o: Observed, kind: Kind) -> bool:
    return kind.matches(o.color, o.shape)


def _evaluate(
    c: Constraint, cells: Sequence[Cell], seen: Mapping[Cell, Observed], context: _Context
) -> tuple[bool, str]:
    """Whether the observed structure satisfies one constraint, and the first counter-example."""
    order = [seen[c_] for c_ in cells if c_ in seen]
    if isinstance(c, SameAsNeighbour):
        for cell, o in seen.items():
            other = seen.get(_plus(cell, OFFSETS[c.direction]))
            if other is not None and (_value(o, c.attribute) == _value(other, c.attribute)) != c.same:
                return False, f"blocks {o.id} and {other.id}"
        return True, ""
    if isinstance(c, AdjacentDiffer):
        for cell, o in seen.items():
            for off in FACE_OFFSETS:
                other = seen.get(_plus(cell, off))
                if other is not None and _value(o, c.attribute) == _value(other, c.attribute):
                    return False, f"blocks {o.id} and {other.id}"
        return True, ""
    if isinstance(c, NeighbourImplies):
        for cell, o in seen.items():
            ref = seen.get(_plus(cell, c.reference_offset))
            if ref is not None and _is(ref, c.condition) and not _is(o, c.consequence):
                return False, f"block {o.id} is {o.color} {o.shape}, next to block {ref.id}"
        return True, ""
    if isinstance(c, NotNear):
        for cell, o in seen.items():
            for off in FACE_OFFSETS:
                other = seen.get(_plus(cell, off))
                if other is not None and _is(o, c.subject) and any(_is(other, k) for k in c.others):
                    return False, f"blocks {o.id} and {other.id} share a face"
        return True, ""
    if isinstance(c, Alternating):
        if not c.values:
            bad = [
                (a.id, b.id)
                for a, b in zip(order, order[1:])
                if _value(a, c.attribute) == _value(b, c.attribute)
            ]
            return (not bad), (f"blocks {bad[0][0]} and {bad[0][1]}" if bad else "")
        m = len(c.values)
        for phase in range(m):
            if all(_is(o, c.values[(i + phase) % m]) for i, o in enumerate(order)):
                return True, ""
        return False, "the sequence " + ", ".join(f"{o.color} {o.shape}" for o in order)
    if isinstance(c, CountOf):
        n = sum(_is(o, c.subject) for o in order)
        return c.holds(n), f"{n} found"
    if isinstance(c, Only):
        bad_ids = [o.id for o in order if not _is(o, c.subject)]
        return (not bad_ids), (f"block {bad_ids[0]}" if bad_ids else "")
    if isinstance(c, NoneOf):
        bad_ids = [o.id for o in order if _is(o, c.subject)]
        return (not bad_ids), (f"block {bad_ids[0]}" if bad_ids else "")
    if isinstance(c, Rest):
        bad_ids = [o.id for o in order if not any(_is(o, k) for k in (*c.others, c.subject))]
        return (not bad_ids), (f"block {bad_ids[0]}" if bad_ids else "")
    if isinstance(c, Total):
        return len(order) == c.n, f"{len(order)} blocks"
    if isinstance(c, BaseWidth):
        width = base_width_of(cells)
        return width == c.n, f"the bottom layer is {width} blocks wide"
    if isinstance(c, Position):
        for i in place_indices(c.place, cells):
            there = seen.get(cells[i])
            if there is None:
                return False, f"block {i + 1} (build order) is missing"
            if not _is(there, c.subject):
                return False, f"block {there.id} there is {there.color} {there.shape}"
        return True, ""
    if isinstance(c, (AllSame, AllDifferent)):
        first: dict[str, Observed] = {}
        for o in order:
            v = _value(o, c.attribute)
            if isinstance(c, AllSame) and first and v not in first:
                other = next(iter(first.values()))
                return False, f"block {o.id} is {v}, block {other.id} is {_value(other, c.attribute)}"
            if isinstance(c, AllDifferent) and v in first:
                return False, f"blocks {first[v].id} and {o.id} are both {v}"
            first.setdefault(v, o)
        return True, ""
    if isinstance(c, Near):
        for cell, o in seen.items():
            if not _is(o, c.subject):
                continue
            around = [seen.get(_plus(cell, off)) for off in FACE_OFFSETS]
            if not any(a is not None and any(_is(a, k) for k in c.others) for a in around):
                return False, f"block {o.id} ({o.color} {o.shape}) touches no {c.others[0].text()}"
        return True, ""
    if isinstance(c, SameSizeAs):
        found = find_size(
            context.concepts,
            c.concept,
            c.subject,
            context.blocks,
            context.edge,
            exclude=frozenset(o.id for o in order),
        )
        size = found.size if found else 0
        return size == context.size, f"the existing one has size {size}, the new one {context.size}"
    raise TypeError(f"no check for {c!r}")


@dataclass(frozen=True)
class _Context:
    concepts: Mapping[str, ConceptDef]
    blocks: tuple[SceneBlock, ...]
    edge: float
    size: int


def check_scene(
    final: Scene,
    concepts: Mapping[str, ConceptDef],
    concept: str,
    sizes: tuple[int, ...],
    start: Vec3,
    edge: float,
    filter_kind: Kind,
    constraints: Sequence[Constraint],
    structure_text: str,
) -> tuple[Check, ...]:
    """The structure and every constraint, checked on the final scene (first entry: the structure).

    final: the simulator's final scene; concept/sizes/start: what was to be built and where (m);
    edge: block edge (m); filter_kind: the build part's filter; structure_text: it in words.
    """
    cells = [s.cell for s in concept_slots(concepts, concept, sizes, edge)]
    seen = observe_cells(final, cells, start, edge)
    missing = [c for c in cells if c not in seen]
    wrong = [o.id for o in seen.values() if not _is(o, filter_kind)]
    detail = (f"{len(missing)} of {len(cells)} cells empty" if missing else "") + (
        f"; blocks {wrong} do not match the filter" if wrong else ""
    )
    checks = [Check(f"the structure: {structure_text}", not missing and not wrong, detail.strip("; "))]
    ctx = _Context(concepts, tuple(scene_blocks(final)), edge, sizes[0] if sizes else 0)
    for c in constraints:
        ok, why = _evaluate(c, cells, seen, ctx)
        checks.append(Check(c.text(), ok, "" if ok else why))
    return tuple(checks)

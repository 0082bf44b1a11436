"""Macro-action footprints: the cell offsets Make_<concept>(size) fills, computed once per size.

A concept's program is executed by the interpreter on `LatticeBuilder.unlimited`; the cells it
fills, in order and relative to the head, are cached — in the table and, by the concept's
content, in a `FootprintStore` shared across tables, demonstrations and (saved beside the
library) runs (spg.plan.footprints). The planner translates them to the head cell, so the
interpreter never runs in the search's hot loop.
"""

from __future__ import annotations

from collections import Counter
from typing import Mapping

from spg.core.types import MakeConcept
from spg.lang import ConceptDef, ExecutionError, Interpreter, InterpreterConfig, ObjSet
from spg.plan.footprints import SHARED_FOOTPRINTS, FootprintStore, Offsets, Sizes, concept_keys
from spg.world.lattice import LatticeBuilder

__all__ = ["MacroTable", "Offsets", "Sizes", "make_action"]


def make_action(name: str, sizes: Sizes) -> MakeConcept:
    """The macro action name(sizes...) (several sizes only for a concept with several)."""
    return MakeConcept(name, sizes[0], tuple(sizes) if len(sizes) > 1 else ())


class MacroTable:
    """Cached footprints of library concepts; reusable across demonstrations with the same edge."""

    def __init__(
        self,
        concepts: Mapping[str, ConceptDef],
        edge: float,
        max_steps: int = 50_000,
        store: FootprintStore | None = None,
    ) -> None:
        self._concepts = dict(concepts)
        self._edge = edge
        self._max_steps = max_steps
        self._cache: dict[tuple[str, Sizes], Offsets | int | bool] = {}
        self._store = SHARED_FOOTPRINTS if store is None else store
        self._keys: dict[str, str] | None = None
        self._reuse: dict[str, int] | None = None
        self._names: tuple[str, ...] | None = None
        self.memo: dict[object, object] = {}  # derived tables (spg.plan.library_index), per table

    def key(self, name: str) -> str:
        """The concept's content key (its source and its callees'), see spg.plan.footprints."""
        if self._keys is None:
            self._keys = concept_keys(self._concepts)
        return self._keys[name]

    def reuse(self, name: str) -> int:
        """How many other concepts of the table call this one (the library's building blocks score high)."""
        if self._reuse is None:
            self._reuse = dict(Counter(n for c in self._concepts.values() for n in c.calls() if n != c.name))
        return self._reuse.get(name, 0)

    @property
    def names(self) -> tuple[str, ...]:
        """Concepts usable as macros (one or more size parameters), in library order."""
        if self._names is None:
            self._names = tuple(n for n, c in self._concepts.items() if len(c.size_params) >= 1)
        return self._names

    def arity(self, name: str) -> int:
        """How many size arguments a macro takes."""
        return len(self._concepts[name].size_params)

    def serves(self, concepts: Mapping[str, ConceptDef], edge: float) -> bool:
        """True when this table was built for exactly these concepts (same sources) and edge."""
        if edge != self._edge or len(concepts) != len(self._concepts):
            return False
        mine = self._concepts
        return all(
            (m := mine.get(n)) is not None and (m is c or m.source == c.source) for n, c in concepts.items()
        )

    @property
    def store(self) -> FootprintStore:
        """The content-addressed footprint store this table reads and fills."""
        return self._store

    @property
    def edge(self) -> float:
        """Block edge the footprints were computed for."""
        return self._edge

    def offsets(self, name: str, size: int | Sizes, max_blocks: int) -> Offsets | None:
        """Cells filled by name(size...) relative to the head, or None if it fails or needs > max_blocks."""
        key = (name, (size,) if isinstance(size, int) else tuple(size))
        hit = self._cache.get(key)
        if hit is None:
            hit = self._store.get(self._edge, self.key(name), key[1])
        if hit is None or (type(hit) is int and hit < max_blocks):
            hit = self._run(name, key[1], max_blocks)
            self._store.put(self._edge, self.key(name), key[1], hit)
        self._cache[key] = hit
        if isinstance(hit, tuple):
            return hit if len(hit) <= max_blocks else None
        return None

    def sized(self, name: str, max_blocks: int) -> tuple[tuple[int, Offsets], ...]:
        """(size, offsets) for sizes 1..max_blocks whose footprint is non-empty and fits the count.

        Sizes are tried upwards and the scan stops after two consecutive sizes that need more
        than max_blocks blocks (footprints grow with the size for every sensible concept).
        """
        return tuple((z[0], o) for z, o in self._line(name, (), max_blocks))

    def _line(self, name: str, prefix: Sizes, max_blocks: int) -> list[tuple[Sizes, Offsets]]:
        """(prefix + (size,), offsets) for the last size 1..max_blocks (same stopping rule)."""
        out, too_big = [], 0
        for size in range(1, max_blocks + 1):
            sizes = prefix + (size,)
            offs = self.offsets(name, sizes, max_blocks)
            too_big = too_big + 1 if offs is None and self._needs_more(name, sizes, max_blocks) else 0
            if too_big >= 2:
                break
            if offs:
                out.append((sizes, offs))
        return out

    def sized_grid(self, name: str, max_blocks: int) -> tuple[tuple[Sizes, Offsets], ...]:
        """(sizes, offsets) over every size argument (1..max_blocks each) whose footprint fits.

        One-size concepts give the same list as `sized`. For two or more sizes, the leading
        sizes are scanned upwards until two consecutive ones need too many blocks even with
        every later size at 1.
        """
        arity = self.arity(name)
        if arity == 1:
            return tuple(self._line(name, (), max_blocks))
        out: list[tuple[Sizes, Offsets]] = []
        prefixes: list[Sizes] = [()]
        for _ in range(arity - 1):
            nxt: list[Sizes] = []
            for pre in prefixes:
                too_big = 0
                for size in range(1, max_blocks + 1):
                    ones = pre + (size,) + (1,) * (arity - len(pre) - 1)
                    if self.offsets(name, ones, max_blocks) is None and self._needs_more(
                        name, ones, max_blocks
                    ):
                        too_big += 1
                        if too_big >= 2:
                            break
                        continue
                    too_big = 0
                    nxt.append(pre + (size,))
            prefixes = nxt
        for pre in prefixes:
            out.extend(self._line(name, pre, max_blocks))
        return tuple(out)

    def needs_more(self, name: str, size: Sizes, max_blocks: int) -> bool:
        """True when name(size...) is known to need more than max_blocks blocks."""
        return self._needs_more(name, size, max_blocks)

    def _needs_more(self, name: str, size: Sizes, max_blocks: int) -> bool:
        """True when name(size...) is known to need more than max_blocks blocks."""
        hit = self._cache.get((name, size))
        if hit is None:
            hit = self._store.get(self._edge, self.key(name), size)
        return (type(hit) is int and hit >= max_blocks) or (isinstance(hit, tuple) and len(hit) > max_blocks)

    def _run(self, name: str, sizes: Sizes, max_blocks: int) -> Offsets | int | bool:
        """Run name(sizes...) with max_blocks + 1 blocks: offsets, max_blocks if it needs more, False if broken."""
        builder = LatticeBuilder.unlimited(self._edge, count=max_blocks + 1)
        interp = Interpreter(self._concepts, builder, InterpreterConfig(max_steps=self._max_steps))
        try:
            interp.call_concept(name, [*sizes, ObjSet([o.id for o in builder.objects()])])
        except ExecutionError as err:
            return max_blocks if "object set is empty" in str(err) else False
        if len(builder.order) > max_blocks:
            return max_blocks
        return tuple(builder.order)

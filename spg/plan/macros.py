"""Macro-action footprints: the cell offsets Make_<concept>(size) fills, computed once per size.

A concept's program is executed by the interpreter on `LatticeBuilder.unlimited`; the cells it
fills, in order and relative to the head, are cached. The planner translates them to the head
cell, so the interpreter never runs in the search's hot loop.
"""

from __future__ import annotations

from typing import Mapping

from spg.core.types import MakeConcept
from spg.lang import ConceptDef, ExecutionError, Interpreter, InterpreterConfig, ObjSet
from spg.world.lattice import Cell, LatticeBuilder

Offsets = tuple[Cell, ...]
Sizes = tuple[int, ...]


def make_action(name: str, sizes: Sizes) -> MakeConcept:
    """The macro action name(sizes...) (several sizes only for a concept with several)."""
    return MakeConcept(name, sizes[0], tuple(sizes) if len(sizes) > 1 else ())


class MacroTable:
    """Cached footprints of library concepts; reusable across demonstrations with the same edge."""

    def __init__(self, concepts: Mapping[str, ConceptDef], edge: float, max_steps: int = 50_000) -> None:
        self._concepts = dict(concepts)
        self._edge = edge
        self._max_steps = max_steps
        self._cache: dict[tuple[str, Sizes], Offsets | int | bool] = {}

    @property
    def names(self) -> tuple[str, ...]:
        """Concepts usable as macros (one or more size parameters), in library order."""
        return tuple(n for n, c in self._concepts.items() if len(c.size_params) >= 1)

    def arity(self, name: str) -> int:
        """How many size arguments a macro takes."""
        return len(self._concepts[name].size_params)

    def serves(self, concepts: Mapping[str, ConceptDef], edge: float) -> bool:
        """True when this table was built for exactly these concepts (same sources) and edge."""
        return edge == self._edge and {n: c.source for n, c in concepts.items()} == {
            n: c.source for n, c in self._concepts.items()
        }

    @property
    def edge(self) -> float:
        """Block edge the footprints were computed for."""
        return self._edge

    def offsets(self, name: str, size: int | Sizes, max_blocks: int) -> Offsets | None:
        """Cells filled by name(size...) relative to the head, or None if it fails or needs > max_blocks."""
        key = (name, (size,) if isinstance(size, int) else tuple(size))
        hit = self._cache.get(key)
        if hit is None or (type(hit) is int and hit < max_blocks):
            hit = self._run(name, key[1], max_blocks)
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

    def _needs_more(self, name: str, size: Sizes, max_blocks: int) -> bool:
        """True when name(size...) is known to need more than max_blocks blocks."""
        hit = self._cache.get((name, size))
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

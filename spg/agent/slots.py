"""The slots of a structure: the cells its concept's program fills, in build order, on the lattice."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from spg.core.errors import CannotBeDoneError
from spg.demos.synthetic import footprint
from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, ExecutionError

Cell = tuple[int, int, int]


@dataclass(frozen=True)
class Slot:
    """One block of the structure: its build-order index and lattice cell relative to the head start."""

    index: int
    cell: Cell


def concept_slots(
    concepts: Mapping[str, ConceptDef], concept: str, sizes: tuple[int, ...], edge: float
) -> tuple[Slot, ...]:
    """Execute the concept's program on an unlimited lattice; its placements are the slots.

    concept: program name; sizes: its size argument(s); edge: block edge (m).
    """
    try:
        cells = footprint(concepts, TaskSpec(concept, sizes, "any", "any"), edge)
    except ExecutionError as err:
        raise CannotBeDoneError(f"{concept}({', '.join(map(str, sizes))}) cannot be built: {err}") from None
    if len(set(cells)) != len(cells):
        raise CannotBeDoneError(f"{concept}({', '.join(map(str, sizes))}) puts two blocks in one cell")
    return tuple(Slot(i, c) for i, c in enumerate(cells))


def size_for_total(
    concepts: Mapping[str, ConceptDef], concept: str, total: int, edge: float, max_size: int = 60
) -> int:
    """The size at which the concept has exactly `total` blocks (CannotBeDoneError if none)."""
    counts: list[int] = []
    for size in range(1, max_size + 1):
        try:
            n = len(footprint(concepts, TaskSpec(concept, (size,), "any", "any"), edge))
        except ExecutionError as err:
            raise CannotBeDoneError(f"a total number of blocks needs a one-size concept: {err}") from None
        if n == total:
            return size
        counts.append(n)
        if n > total:
            break
    shown = ", ".join(f"{n} (size {i + 1})" for i, n in enumerate(counts))
    raise CannotBeDoneError(
        f"no {concept.replace('_', ' ')} has exactly {total} blocks: sizes give {shown}"
        + _nearest(counts, total, "blocks")
    )


def size_for_base_width(
    concepts: Mapping[str, ConceptDef], concept: str, width: int, edge: float, max_size: int = 60
) -> int:
    """The size at which the concept's bottom layer is `width` blocks wide (CannotBeDoneError if none)."""
    from spg.agent.constraints import base_width_of

    widths: list[int] = []
    for size in range(1, max_size + 1):
        try:
            w = base_width_of(footprint(concepts, TaskSpec(concept, (size,), "any", "any"), edge))
        except ExecutionError as err:
            raise CannotBeDoneError(f"a base width needs a one-size concept: {err}") from None
        if w == width:
            return size
        widths.append(w)
        if w > width:
            break
    raise CannotBeDoneError(
        f"no {concept.replace('_', ' ')} is exactly {width} blocks wide at the bottom: "
        + ", ".join(f"{w} (size {i + 1})" for i, w in enumerate(widths))
        + _nearest(widths, width, "blocks wide")
    )


def _nearest(values: list[int], want: int, unit: str) -> str:
    """'; did you mean 6 or 10 blocks?' from the values the sizes give."""
    below = [v for v in values if v < want]
    above = [v for v in values if v > want]
    near = ([str(max(below))] if below else []) + ([str(min(above))] if above else [])
    return f"; did you mean {' or '.join(near)} {unit}?" if near else ""

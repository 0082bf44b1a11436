"""Which library macros can matter for one demonstration (so a large library does not slow the search).

A macro Make_c(size) earns reward only for blocks it lays on the demonstration's cells. Before a
search, each concept is probed at small sizes: it is kept when, at one of them, its whole
footprint fits on the demonstration's target cells for some anchoring (one probe is enough, so
a demonstration with a wrong or a missing block keeps its macros), and never lays two
blocks in one cell (a footprint that does is invalid at that size and, footprints growing with
the size, at the larger ones too). Probing runs the
concept's program at two sizes instead of at every size up to the demonstration's block count,
so a library of 1 000 concepts costs about 2 000 small lattice executions per table (cached by
MacroTable across demonstrations), and the search then only offers the few that fit.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from spg.plan.macros import MacroTable, Offsets
from spg.world.lattice import Cell

PROBE_SIZES: tuple[int, ...] = (2, 3)


def fits(offsets: Offsets, targets: frozenset[Cell]) -> bool:
    """Whether the footprint, translated so that its first cell lies on some target cell, is all on targets."""
    o0 = offsets[0]
    rel = [(o[0] - o0[0], o[1] - o0[1], o[2] - o0[2]) for o in offsets]
    return any(all((a[0] + r[0], a[1] + r[1], a[2] + r[2]) in targets for r in rel) for a in targets)


def relevant_macros(
    table: MacroTable,
    names: Iterable[str],
    target_cells: Sequence[Cell],
    max_blocks: int,
    probe_sizes: Sequence[int] = PROBE_SIZES,
) -> tuple[str, ...]:
    """The names (in order) whose footprint at a probe size fits the target cells.

    A concept that places a single block at every probe size (or none) is kept: the test
    cannot tell it apart, and it is cheap to offer.
    """
    targets = frozenset(target_cells)
    keep = []
    for name in names:
        probed = [table.offsets(name, s, max_blocks) for s in probe_sizes if s <= max_blocks]
        multi = [o for o in probed if o and len(o) >= 2]
        if any(len(set(o)) < len(o) for o in multi):
            continue
        if not multi or any(fits(o, targets) for o in multi):
            keep.append(name)
    return tuple(keep)

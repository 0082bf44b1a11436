"""Which library macros can matter for one demonstration (so a large library does not slow the search).

A macro Make_c(size) earns reward only for blocks it lays on the demonstration's cells. Each
concept is probed at small sizes (spg.plan.library_index: a precomputed table, so this is a
lookup, not an execution per concept): it is kept when, at probe size 2 or 3, its whole
footprint fits on the demonstration's target cells for some anchoring (one probe is enough, so
a demonstration with a wrong or a missing block keeps its macros), and never lays two blocks in
one cell at those sizes (a footprint that does is invalid there and, footprints growing with
the size, at the larger ones too). A concept too big for the demonstration at both probe sizes
is kept when its size-1 footprint fits. Only the concepts whose count and bounding box can fit
are compared cell by cell.

How many of them the search is offered is bounded (`MacroChoice.budget`), so that the search
costs the same beside 15 concepts or 10 000: when more fit, the choice follows a family
(`FAMILIES`): "library" ranks the library's building blocks (concepts other concepts call)
first, then by how many demonstrated blocks one call explains, then by age; "vocabulary" keeps
the building blocks and then the oldest concepts, whatever they explain. The learner searches
again with the second family when the first one's plans cannot be generalised (a large library
must never make a learnable concept unlearnable; spg.library.learner).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from spg.plan.library_index import PROBE_CAP, LibraryIndex
from spg.plan.macros import MacroTable, Offsets
from spg.world.lattice import Cell

PROBE_SIZES: tuple[int, ...] = (2, 3)
FAMILIES: tuple[str, ...] = ("library", "vocabulary")
MACRO_BUDGET = 16


@dataclass(frozen=True)
class Fitting:
    """A relevant macro: its name, library position, callers, and the most blocks one probe explains."""

    name: str
    order: int
    reuse: int
    coverage: int


def fits(offsets: Offsets, targets: frozenset[Cell], memo: dict[Offsets, bool] | None = None) -> bool:
    """Whether the footprint, translated so that its first cell lies on some target cell, is all on targets.

    `memo` remembers the answer per shape (the footprint relative to its first cell) for one set
    of targets: many concepts of a large library share their small footprints.
    """
    o0 = offsets[0]
    rel = tuple((o[0] - o0[0], o[1] - o0[1], o[2] - o0[2]) for o in offsets)
    if memo is not None and rel in memo:
        return memo[rel]
    ok = any(all((a[0] + r[0], a[1] + r[1], a[2] + r[2]) in targets for r in rel) for a in targets)
    if memo is not None:
        memo[rel] = ok
    return ok


def fitting_macros(
    table: MacroTable,
    names: Iterable[str],
    target_cells: Sequence[Cell],
    max_blocks: int,
    probe_sizes: Sequence[int] = PROBE_SIZES,
) -> list[Fitting]:
    """The macros among `names` (in library order) that may lie on the target cells."""
    index = LibraryIndex.of(table, (1, *probe_sizes))
    wanted = set(names)
    rows = np.array([i for i, n in enumerate(index.names) if n in wanted], dtype=np.int64)
    if not len(rows):
        return []
    targets = frozenset(target_cells)
    cols = [index.column(s) for s in probe_sizes]
    arity = index.arity[rows]
    count = index.count[rows][:, cols]
    probed = np.stack([np.asarray(s) ** arity <= max_blocks for s in probe_sizes], axis=1)
    multi = probed & (count >= 2) & (count <= max_blocks)
    broken = np.any(multi & index.overlap[rows][:, cols], axis=1)
    cand = (
        np.stack([index.candidates(target_cells, max_blocks, s)[rows] for s in probe_sizes], axis=1) & multi
    )
    c1 = index.column(1)
    count1 = index.count[rows, c1]
    one = index.candidates(target_cells, max_blocks, 1)[rows]
    is_multi = multi.any(axis=1)
    # rows worth a look: never two blocks in one cell, and a probe that may fit (or none to probe)
    look = ~broken & np.where(is_multi, cand.any(axis=1), (count1 <= 1) | (count1 > PROBE_CAP) | one)
    out: list[Fitting] = []
    memo: dict[Offsets, bool] = {}
    for k in np.flatnonzero(look).tolist():
        i = int(rows[k])
        best = 0
        if is_multi[k]:
            for jj, s in enumerate(probe_sizes):
                if cand[k, jj]:
                    offs = index.footprint(i, s)
                    if offs and len(offs) > best and fits(offs, targets, memo):
                        best = len(offs)
            if not best:
                continue
        elif 1 < count1[k] <= PROBE_CAP:  # too big at every probe size: its size-1 footprint decides
            offs = index.footprint(i, 1)
            if not (offs and fits(offs, targets, memo)):
                continue
            best = len(offs)
        else:
            best = int(count1[k]) if count1[k] <= PROBE_CAP else 0
        out.append(Fitting(index.names[i], i, int(index.reuse[i]), best))
    return out


@dataclass(frozen=True)
class MacroChoice:
    """Which relevant macros the search is offered: at most `budget`, chosen as `family` says."""

    family: str = FAMILIES[0]
    budget: int = MACRO_BUDGET


def choose(found: Sequence[Fitting], choice: MacroChoice) -> tuple[tuple[str, ...], bool]:
    """The names offered (library order) and whether the budget cut some (then a family mattered)."""
    if len(found) <= choice.budget:
        return tuple(f.name for f in found), False
    if choice.family == "library":
        ranked = sorted(found, key=lambda f: (f.reuse == 0, -f.coverage, -f.reuse, f.order))
    elif choice.family == "vocabulary":
        ranked = sorted(found, key=lambda f: (f.reuse == 0, f.order))
    else:
        raise ValueError(f"unknown macro family {choice.family!r} (choose {', '.join(FAMILIES)})")
    keep = {f.name for f in ranked[: choice.budget]}
    return tuple(f.name for f in found if f.name in keep), True


def relevant_macros(
    table: MacroTable,
    names: Iterable[str],
    target_cells: Sequence[Cell],
    max_blocks: int,
    probe_sizes: Sequence[int] = PROBE_SIZES,
) -> tuple[str, ...]:
    """The names (in order) whose footprint at a probe size fits the target cells (no budget)."""
    return tuple(f.name for f in fitting_macros(table, names, target_cells, max_blocks, probe_sizes))

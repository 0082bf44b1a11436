"""The library as a table: each macro's footprint at the probe sizes, block count and bounding box.

`LibraryIndex.of(table)` runs every concept once per probe size (1, 2, 3; footprints from the
table's content-addressed cache, so a saved library's index costs no execution) and keeps, per
concept and probe size, the block count, the bounding-box extent along each axis, whether the
footprint lays two blocks in one cell, and the parameter count, as numpy columns. Which macros
may fit a demonstration is then a vectorised comparison against the demonstration's block count
and bounding box (`candidates`); only the few that pass are checked cell by cell
(spg.plan.relevance). The index is built once per table and kept on it (`MacroTable.memo`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from spg.plan.footprints import collector_paused
from spg.plan.macros import MacroTable, Offsets
from spg.world.lattice import Cell

PROBE_SIZES: tuple[int, ...] = (1, 2, 3)
PROBE_CAP = 64  # probes are run with this many blocks at most (a larger footprint counts as too big)
TOO_BIG = PROBE_CAP + 1


def _row(table: MacroTable, name: str, probes: tuple[int, ...]) -> tuple[int, ...]:
    """One macro's row: arity, then per probe size the count, then the extents, then the overlaps."""
    arity = table.arity(name)
    counts, boxes, overlaps = [], [], []
    for s in probes:
        sizes = (s,) * arity
        offs = table.offsets(name, sizes, PROBE_CAP)
        if not offs:
            counts.append(TOO_BIG if offs is None and table.needs_more(name, sizes, PROBE_CAP) else 0)
            boxes.append((0, 0, 0))
            overlaps.append(0)
            continue
        xs, ys, zs = zip(*offs)
        counts.append(len(offs))
        boxes.append((max(xs) - min(xs) + 1, max(ys) - min(ys) + 1, max(zs) - min(zs) + 1))
        overlaps.append(int(len(set(offs)) < len(offs)))
    return (arity, *counts, *(v for b in boxes for v in b), *overlaps)


@dataclass(frozen=True)
class LibraryIndex:
    """Per macro (rows, in `names` order) and probe size (columns): count, extents, overlap."""

    names: tuple[str, ...]
    probe_sizes: tuple[int, ...]
    arity: np.ndarray  # (n,) size parameters
    reuse: np.ndarray  # (n,) concepts calling it
    count: np.ndarray  # (n, p) blocks laid (0: fails or lays none; TOO_BIG: more than PROBE_CAP)
    extent: np.ndarray  # (n, p, 3) bounding-box size in cells along x, y, z
    overlap: np.ndarray  # (n, p) lays two blocks in one cell
    table: MacroTable  # where the footprints themselves are (`footprint`)

    @staticmethod
    def of(table: MacroTable, probe_sizes: Sequence[int] = PROBE_SIZES) -> LibraryIndex:
        """The index of a table's macros (cached on the table; rows kept in its footprint store)."""
        memo_key = ("library-index", tuple(probe_sizes))
        hit = table.memo.get(memo_key)
        if isinstance(hit, LibraryIndex):
            return hit
        names, probes, edge, rows = table.names, tuple(probe_sizes), table.edge, table.store.rows
        with collector_paused():
            got = [rows.get((edge, table.key(n), probes)) for n in names]
            for i, row in enumerate(got):
                if row is None:
                    got[i] = rows[(edge, table.key(names[i]), probes)] = _row(table, names[i], probes)
            p = len(probes)
            a = np.array(got, dtype=np.int32).reshape(len(names), 1 + 5 * p)
            reuse = np.array([table.reuse(m) for m in names], dtype=np.int32)
        index = LibraryIndex(
            names,
            probes,
            a[:, 0],
            reuse,
            a[:, 1 : 1 + p],
            a[:, 1 + p : 1 + 4 * p].reshape(len(names), p, 3),
            a[:, 1 + 4 * p :].astype(bool),
            table,
        )
        table.memo[memo_key] = index
        return index

    def footprint(self, row: int, size: int) -> Offsets | None:
        """The footprint of a row's macro at a probe size (from the table's cache)."""
        name = self.names[row]
        return self.table.offsets(name, (size,) * int(self.arity[row]), PROBE_CAP)

    def column(self, size: int) -> int:
        """The column of a probe size."""
        return self.probe_sizes.index(size)

    def candidates(self, target_cells: Sequence[Cell], max_blocks: int, size: int) -> np.ndarray:
        """A mask over the rows whose footprint at `size` may lie on the targets: few enough
        blocks, a bounding box that fits, no cell used twice.

        Necessary, not sufficient (the cells themselves are checked by spg.plan.relevance.fits).
        """
        j = self.column(size)
        a = np.asarray(target_cells, dtype=np.int32).reshape(-1, 3)
        box = a.max(axis=0) - a.min(axis=0) + 1 if len(a) else np.zeros(3, dtype=np.int32)
        n = len({tuple(c) for c in a.tolist()})
        ok = (self.count[:, j] >= 1) & (self.count[:, j] <= min(max_blocks, n))
        ok &= np.all(self.extent[:, j] <= box, axis=1) & ~self.overlap[:, j]
        return ok

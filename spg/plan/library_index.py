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


def _features(offs: Offsets) -> tuple[int, tuple[int, int, int], bool]:
    """Block count, bounding-box extent (cells along x, y, z) and overlap of one footprint."""
    xs, ys, zs = zip(*offs)
    box = (max(xs) - min(xs) + 1, max(ys) - min(ys) + 1, max(zs) - min(zs) + 1)
    return len(offs), box, len(set(offs)) < len(offs)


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
    offsets: tuple[tuple[Offsets | None, ...], ...]  # the footprints themselves

    @staticmethod
    def of(table: MacroTable, probe_sizes: Sequence[int] = PROBE_SIZES) -> LibraryIndex:
        """The index of a table's macros (cached on the table)."""
        memo_key = ("library-index", tuple(probe_sizes))
        hit = table.memo.get(memo_key)
        if isinstance(hit, LibraryIndex):
            return hit
        names = table.names
        n, p = len(names), len(probe_sizes)
        count = np.zeros((n, p), dtype=np.int32)
        extent = np.zeros((n, p, 3), dtype=np.int32)
        overlap = np.zeros((n, p), dtype=bool)
        arity = np.array([table.arity(m) for m in names], dtype=np.int32)
        offsets: list[tuple[Offsets | None, ...]] = []
        with collector_paused():
            index = LibraryIndex._rows(table, names, probe_sizes, arity, count, extent, overlap, offsets)
        table.memo[memo_key] = index
        return index

    @staticmethod
    def _rows(
        table: MacroTable,
        names: tuple[str, ...],
        probe_sizes: Sequence[int],
        arity: np.ndarray,
        count: np.ndarray,
        extent: np.ndarray,
        overlap: np.ndarray,
        offsets: list[tuple[Offsets | None, ...]],
    ) -> LibraryIndex:
        """Fill the columns row by row (the footprints come from the table's cache or its runs)."""
        reuse = np.array([table.reuse(m) for m in names], dtype=np.int32)
        for i, name in enumerate(names):
            row: list[Offsets | None] = []
            for j, s in enumerate(probe_sizes):
                sizes = (s,) * int(arity[i])
                offs = table.offsets(name, sizes, PROBE_CAP)
                row.append(offs)
                if offs is None:
                    count[i, j] = TOO_BIG if table.needs_more(name, sizes, PROBE_CAP) else 0
                elif offs:
                    count[i, j], extent[i, j], overlap[i, j] = _features(offs)
            offsets.append(tuple(row))
        return LibraryIndex(names, tuple(probe_sizes), arity, reuse, count, extent, overlap, tuple(offsets))

    def column(self, size: int) -> int:
        """The column of a probe size."""
        return self.probe_sizes.index(size)

    def candidates(self, target_cells: Sequence[Cell], max_blocks: int, size: int) -> np.ndarray:
        """Rows whose footprint at `size` may lie on the targets: few enough blocks, a box that fits.

        Necessary, not sufficient (the cells themselves are checked by spg.plan.relevance.fits).
        """
        j = self.column(size)
        a = np.asarray(target_cells, dtype=np.int32).reshape(-1, 3)
        box = a.max(axis=0) - a.min(axis=0) + 1 if len(a) else np.zeros(3, dtype=np.int32)
        ok = (self.count[:, j] >= 1) & (self.count[:, j] <= min(max_blocks, len(set(map(tuple, a)))))
        ok &= np.all(self.extent[:, j] <= box, axis=1) & ~self.overlap[:, j]
        return np.flatnonzero(ok)

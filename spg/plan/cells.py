"""The planner's lattice: cells relative to the demonstration's head start, their boxes and scores.

A cell's box is the camera projection of a block standing there (the same numbers as
`Camera.box_of_block`, batched with numpy and cached); similarities with the demonstration's
boxes are cached per (cell, placement index). Static checks (on the table, not inside a block
that lies on the table) are cached per cell.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from spg.core.types import Box, Vec3, box_similarity
from spg.plan.targets import DemoTargets
from spg.world.config import WorldConfig
from spg.world.geometry import Camera
from spg.world.lattice import Cell

_CORNERS = np.array([[sx, sy, sz] for sx in (-0.5, 0.5) for sy in (-0.5, 0.5) for sz in (-0.5, 0.5)])


class CellSpace:
    """Geometry of one demonstration's lattice: boxes, similarities, static validity, head region."""

    def __init__(self, targets: DemoTargets, world: WorldConfig, head_margin: int) -> None:
        self.targets, self.world = targets, world
        self.edge = targets.edge
        self.camera = Camera(world.camera)
        self.ground = round((self.edge / 2.0 - targets.start[2]) / self.edge)
        self._boxes: dict[Cell, Box] = {}
        self._sims: dict[tuple[Cell, int], float] = {}
        self._static: dict[Cell, bool] = {}
        self.obstacles = self._obstacle_cells()
        self.target_cells = tuple(self.cell_of(self.camera.backproject(g[0])) for g in targets.groups)
        self.region = self._head_region(head_margin)
        self._boxes.update(self._project(self._region_cells()))

    def cell_of(self, p: Vec3) -> Cell:
        """The lattice cell nearest a world position."""
        s, e = self.targets.start, self.edge
        return (round((p[0] - s[0]) / e), round((p[1] - s[1]) / e), round((p[2] - s[2]) / e))

    def position_of(self, c: Cell) -> Vec3:
        """World position of a cell's centre."""
        s, e = self.targets.start, self.edge
        return (s[0] + c[0] * e, s[1] + c[1] * e, s[2] + c[2] * e)

    def has_box(self, c: Cell) -> bool:
        """True when the cell's box is already cached."""
        return c in self._boxes

    def cell_box(self, c: Cell) -> Box:
        """Box of a block in cell c (cached)."""
        box = self._boxes.get(c)
        if box is None:
            self.ensure_boxes((c,))
            box = self._boxes[c]
        return box

    def ensure_boxes(self, cells: Sequence[Cell]) -> None:
        """Project, in one batch, the boxes of those cells not seen yet."""
        missing = list(dict.fromkeys(c for c in cells if c not in self._boxes))
        if missing:
            self._boxes.update(self._project(missing))

    def similarity(self, c: Cell, index: int) -> float:
        """Depth-aware IoU of a block in c with the demonstration's box(es) at placement `index`."""
        key = (c, index)
        sim = self._sims.get(key)
        if sim is None:
            box = self.cell_box(c)
            sim = self._sims[key] = max(box_similarity(box, t, self.edge) for t in self.targets.groups[index])
        return sim

    def statically_free(self, c: Cell) -> bool:
        """On or above the table top, on the table, not inside a table block (cached)."""
        ok = self._static.get(c)
        if ok is None:
            e, w = self.edge, self.world
            p = self.position_of(c)
            ok = (
                c[2] >= self.ground
                and abs(p[0]) <= w.table_half_x - e / 2 + 1e-9
                and abs(p[1]) <= w.table_half_y - e / 2 + 1e-9
                and c not in self.obstacles
            )
            self._static[c] = ok
        return ok

    def in_region(self, c: Cell) -> bool:
        """True when the head may visit c."""
        lo, hi = self.region
        return lo[0] <= c[0] <= hi[0] and lo[1] <= c[1] <= hi[1] and lo[2] <= c[2] <= hi[2]

    @property
    def region_span(self) -> int:
        """Manhattan diameter of the head region (bounds useful runs of head moves)."""
        lo, hi = self.region
        return sum(h - low for low, h in zip(lo, hi))

    def _obstacle_cells(self) -> frozenset[Cell]:
        """Cells a block lying on the table (never moved by the demonstration) makes unusable."""
        e, reach = self.edge, 1.2 * self.edge
        out = set()
        for p in self.targets.obstacles:
            cx, cy, cz = self.cell_of(p)
            for dx in (-2, -1, 0, 1, 2):
                for dy in (-2, -1, 0, 1, 2):
                    for dz in (-1, 0, 1):
                        q = self.position_of((cx + dx, cy + dy, cz + dz))
                        if (
                            abs(q[0] - p[0]) < reach
                            and abs(q[1] - p[1]) < reach
                            and abs(q[2] - p[2]) < 0.99 * e
                        ):
                            out.add((cx + dx, cy + dy, cz + dz))
        return frozenset(out)

    def _head_region(self, margin: int) -> tuple[Cell, Cell]:
        """Bounding cells (lo, hi) the head may visit: the demonstration's cells plus a margin."""
        cells = list(self.target_cells) + [(0, 0, 0)]
        lo = (min(c[0] for c in cells) - margin, min(c[1] for c in cells) - margin, self.ground)
        hi = (
            max(c[0] for c in cells) + margin,
            max(c[1] for c in cells) + margin,
            max(c[2] for c in cells) + margin,
        )
        return lo, hi

    def _region_cells(self) -> list[Cell]:
        """Every cell of the head region (their boxes are projected up front in one batch)."""
        (x0, y0, z0), (x1, y1, z1) = self.region
        if (x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > 20_000:
            return []
        return [(x, y, z) for x in range(x0, x1 + 1) for y in range(y0, y1 + 1) for z in range(z0, z1 + 1)]

    def _project(self, cells: Sequence[Cell]) -> dict[Cell, Box]:
        """Boxes of blocks in `cells` (same numbers as Camera.box_of_block, batched)."""
        if not cells:
            return {}
        e, s = self.edge, self.targets.start
        centers = np.asarray(cells, float) * e + np.asarray(s, float)
        corners = (centers[:, None, :] + _CORNERS[None, :, :] * e).reshape(-1, 3)
        uv, _ = self.camera.project(corners)
        _, depth = self.camera.project(centers)
        uv = uv.reshape(len(cells), 8, 2)
        lo, hi = uv.min(axis=1), uv.max(axis=1)
        return {
            c: Box(float(lo[i, 0]), float(lo[i, 1]), float(hi[i, 0]), float(hi[i, 1]), float(depth[i]))
            for i, c in enumerate(cells)
        }

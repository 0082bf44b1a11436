"""find_size (paper, App. "Details for Inference on Novel Tasks"): the size of an existing structure.

For every block of the given kind as the anchor, the concept's program is executed on the lattice
at sizes 1, 2, ...; a size is found while every block it would place is matched by a block of that
kind in the scene (centres within `tolerance` edges on every axis). The answer is the largest size
over all anchors, with the blocks that make it up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from spg.agent.constraints import Kind
from spg.demos.synthetic import footprint
from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, ExecutionError
from spg.lang.program import program_name


@dataclass(frozen=True)
class SceneBlock:
    """What find_size, the solver and the checker see of a block: id, attributes, centre (m)."""

    id: int
    color: str
    shape: str
    position: tuple[float, float, float]


@dataclass(frozen=True)
class FoundStructure:
    """A structure recognised in the scene: its size and the ids of its blocks (build order)."""

    concept: str
    size: int
    block_ids: tuple[int, ...]


def find_size(
    concepts: Mapping[str, ConceptDef],
    concept: str,
    kind: Kind,
    blocks: Sequence[SceneBlock],
    edge: float,
    tolerance: float = 0.3,
    exclude: frozenset[int] = frozenset(),
) -> FoundStructure | None:
    """The largest instance of `concept` built from blocks of `kind` (None if there is none).

    blocks: the scene; edge: block edge (m); tolerance: match distance in edges per axis;
    exclude: ids that cannot belong to it (e.g. the structure just built).
    """
    name = program_name(concept)
    cands = [b for b in blocks if kind.matches(b.color, b.shape) and b.id not in exclude]
    if not cands:
        return None
    pos = np.array([b.position for b in cands])
    best: FoundStructure | None = None
    cells_of: dict[int, np.ndarray] = {}
    for anchor in range(len(cands)):
        size, ids = 0, ()
        for k in range(1, len(cands) + 1):
            if k not in cells_of:
                try:
                    fp = footprint(concepts, TaskSpec(name, (k,), "any", "any"), edge)
                except ExecutionError:
                    fp = []
                cells_of[k] = np.array(fp, dtype=float).reshape(-1, 3)
            cells = cells_of[k]
            if len(cells) == 0 or len(cells) > len(cands):
                break
            want = pos[anchor] + cells * edge
            gap = np.abs(want[:, None, :] - pos[None, :, :]).max(axis=2)
            hit = gap.argmin(axis=1)
            if not np.all(gap[np.arange(len(want)), hit] < tolerance * edge) or len(set(hit)) < len(hit):
                break
            size, ids = k, tuple(cands[i].id for i in hit)
        if size and (best is None or size > best.size):
            best = FoundStructure(name, size, ids)
    return best

"""A seeded random scene for an instruction (no --scene): the blocks it needs, spares, distractors.

The kinds of the needed blocks come from solving the constraints over a small palette (Z3, with
plenty of each kind); a structure the instruction refers to ("the existing tower of white dice")
is built in the scene at a random size.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from spg.agent.constraints import BaseWidth, SameSizeAs, Total, kinds_of
from spg.agent.find_size import SceneBlock
from spg.agent.reading import Reading
from spg.agent.slot_assignment import structure_text
from spg.agent.slots import concept_slots, size_for_base_width, size_for_total
from spg.agent.solver import solve
from spg.core.types import BlockSpec, Vec3
from spg.demos.episode import Region, loose_region
from spg.lang import ConceptDef
from spg.lang.program import program_name
from spg.world.config import COLORS, SHAPES, WorldConfig
from spg.world.scenes import SceneError, choose_start_within, distractor_kinds, scatter_blocks


@dataclass(frozen=True)
class GeneratedScene:
    """The blocks of a generated scene and the free head start kept for the structure (m)."""

    blocks: tuple[BlockSpec, ...]
    start: Vec3


def _palette(reading: Reading, rng: np.random.Generator) -> tuple[list[str], list[str]]:
    """Colours and shapes to draw the needed blocks from: those mentioned, plus a few random ones."""
    kinds = [k for c in reading.constraints if not isinstance(c, SameSizeAs) for k in kinds_of(c)]
    kinds.append(reading.filter_kind)
    colours = list(dict.fromkeys(k.color for k in kinds if k.color))
    shapes = list(dict.fromkeys(k.shape for k in kinds if k.shape))
    if reading.filter_kind.color is None:
        colours += [c for c in rng.permutation(COLORS).tolist() if c not in colours][:3]
    if reading.filter_kind.shape is None:
        shapes += [s for s in rng.permutation(SHAPES).tolist() if s not in shapes]
    return colours, shapes


def random_scene(
    reading: Reading,
    concepts: Mapping[str, ConceptDef],
    seed: int,
    world: WorldConfig = WorldConfig(),
    n_distractors: int = 6,
    spare: int = 2,
    region: Region | None = None,
) -> GeneratedScene:
    """A scene holding what the instruction needs; CannotBeDoneError if the constraints conflict.

    seed: the random seed; n_distractors: other blocks; spare: extra blocks of the needed kinds;
    region: where blocks may lie (e.g. where a robot arm reaches; default: the whole table).
    """
    rng = np.random.default_rng(seed)
    e = world.edge
    refs = [c for c in reading.constraints if isinstance(c, SameSizeAs)]
    ref_size = int(rng.integers(2, 5))
    sizes = reading.sketch.sizes
    if not sizes and refs:
        sizes = (ref_size,)
    for c in reading.constraints:
        if isinstance(c, Total) and not sizes:
            sizes = (size_for_total(concepts, reading.concept, c.n, e),)
        if isinstance(c, BaseWidth) and not sizes:
            sizes = (size_for_base_width(concepts, reading.concept, c.n, e),)
    slots = concept_slots(concepts, reading.concept, sizes, e)
    colours, shapes = _palette(reading, rng)
    pool = [
        SceneBlock(i * 1000 + j, c, s, (0.0, 0.0, 0.0))
        for i, (c, s) in enumerate((c, s) for c in colours for s in shapes)
        for j in range(len(slots))
        if reading.filter_kind.matches(c, s)
    ]
    constraints = [c for c in reading.constraints if not isinstance(c, SameSizeAs)]
    what = structure_text(reading, sizes)
    kinds = list(solve(slots, constraints, pool, what).kinds)
    kinds += [kinds[int(rng.integers(len(kinds)))] for _ in range(spare)]
    cells = [s.cell for s in slots]
    start = choose_start_within(rng, world, cells, region)
    keep: list[Vec3] = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in cells]
    blocks: list[BlockSpec] = []
    for ref in refs:
        ref_cells = [s.cell for s in concept_slots(concepts, program_name(ref.concept), (ref_size,), e)]
        colour = ref.subject.color or str(rng.choice(COLORS))
        shape = ref.subject.shape or str(rng.choice(SHAPES))
        for _ in range(200):
            at = choose_start_within(rng, world, ref_cells, region)
            pts = [(at[0] + c[0] * e, at[1] + c[1] * e, at[2] + c[2] * e) for c in ref_cells]
            gaps = [max(abs(p[0] - k[0]), abs(p[1] - k[1])) for p in pts for k in keep]
            if min(gaps) > 2.5 * e and (min(gaps) < 8 * e or _ > 150):
                break
        else:
            raise SceneError("no room on the table for the structure referred to")
        for p in pts:
            blocks.append(BlockSpec(len(blocks), colour, shape, p, 0.0))
        keep += [(p[0], p[1], 0.0) for p in pts]
    kinds += distractor_kinds(rng, n_distractors, kinds[0])
    order = rng.permutation(len(kinds))
    built = [(start[0] + c[0] * e, start[1] + c[1] * e, start[2] + c[2] * e) for c in cells]
    built += [b.position for b in blocks]
    where = loose_region(region, built)
    loose = scatter_blocks(rng, world, [kinds[i] for i in order], keep, first_id=len(blocks), where=where)
    return GeneratedScene(tuple(blocks) + loose, start)

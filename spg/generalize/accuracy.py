"""Program accuracy: a learned program and the reference build the same structure.

docs/design.md, "Measuring"; paper "Q1: Concept Learning Accuracy".

Both programs run on the same fresh lattice scenes for every size; a size matches when the
multisets of placed cells (with their support flags) are identical for every seed.
"""

from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

import numpy as np

from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, parse_call
from spg.lang.builder import ObjectInfo
from spg.world.config import COLORS, SHAPES, WorldConfig
from spg.world.lattice import Cell, LatticeBuilder
from spg.world.scenes import SceneError, choose_start, distractor_kinds, scatter_blocks

Sizes = tuple[int, ...]


@dataclass(frozen=True)
class SizeCheck:
    """The comparison at one size (all seeds)."""

    sizes: Sizes
    match: bool
    learned_blocks: int
    reference_blocks: int
    missing: tuple[Cell, ...] = ()
    extra: tuple[Cell, ...] = ()
    error: str = ""


@dataclass(frozen=True)
class AccuracyReport:
    """Fraction of sizes where the structures agree, with per-size detail."""

    accuracy: float
    per_size: tuple[SizeCheck, ...]

    @property
    def failed_sizes(self) -> tuple[Sizes, ...]:
        """The sizes where the programs disagree."""
        return tuple(c.sizes for c in self.per_size if not c.match)


@dataclass(frozen=True)
class _Scene:
    """A fresh scene: the kind of block asked for, the objects and the head start."""

    color: str
    shape: str
    objects: tuple[ObjectInfo, ...]
    positions: tuple[tuple[int, tuple[float, float, float]], ...]
    start: tuple[float, float, float]


def _cells(
    concepts: Mapping[str, ConceptDef], call: str, scene: _Scene | None, world: WorldConfig
) -> tuple[list[tuple[Cell, bool]], str]:
    """Cells (with support flags) a call fills on a scene; an unlimited one when scene is None."""
    if scene is None:
        builder = LatticeBuilder.unlimited(world.edge)
    else:
        builder = LatticeBuilder(
            list(scene.objects),
            dict(scene.positions),
            scene.start,
            world.edge,
            (world.table_half_x, world.table_half_y),
        )
    interp = Interpreter(concepts, builder)
    try:
        trace = interp.run(parse_call(call, concepts))
        records, error = trace.placements, ""
    except ExecutionError as err:
        records, error = tuple(interp.placements), str(err)
    return [(builder.cell_of(r.final), r.supported) for r in records], error


def _fresh_scene(rng: np.random.Generator, footprint: Sequence[Cell], world: WorldConfig) -> _Scene:
    """Random kind and start; plenty of matching blocks off the table, distractors on it."""
    color = str(rng.choice(COLORS))
    shape = str(rng.choice(SHAPES))
    try:
        start = choose_start(rng, world, footprint)
    except SceneError:
        start = (0.0, 0.0, world.block_z)
    e = world.edge
    keep_out = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in footprint]
    try:
        distractors = scatter_blocks(rng, world, distractor_kinds(rng, 6, (color, shape)), keep_out)
    except SceneError:
        distractors = ()
    objects = [ObjectInfo(b.id, b.color, b.shape) for b in distractors]
    positions = [(b.id, b.position) for b in distractors]
    count = 2 * len(footprint) + 16
    order = rng.permutation(count)
    for k in range(count):
        oid = 1000 + int(order[k])
        objects.append(ObjectInfo(oid, color, shape))
        positions.append((oid, (world.table_half_x + 1.0 + (k % 20) * 2 * e, (k // 20) * 2 * e, e / 2)))
    return _Scene(color, shape, tuple(objects), tuple(positions), start)


def _size_grid(sizes: Iterable[int | Sizes], arity: int) -> list[Sizes]:
    """Size tuples to test: ints become the full grid over all size parameters."""
    items = list(sizes)
    ints = [s for s in items if isinstance(s, int)]
    if len(ints) == len(items):
        return list(itertools.product(ints, repeat=arity))
    return [tuple(s) if not isinstance(s, int) else (s,) * arity for s in items]


def program_accuracy(
    learned: ConceptDef,
    learned_library: Mapping[str, ConceptDef],
    reference: ConceptDef,
    reference_library: Mapping[str, ConceptDef],
    sizes: Iterable[int | Sizes] = range(1, 11),
    seeds: Sequence[int] = (0, 1),
    world: WorldConfig = WorldConfig(),
) -> AccuracyReport:
    """Fraction of sizes (each size over all seeds) where both programs place the same cells."""
    ref_concepts = {**reference_library, reference.name: reference}
    learned_concepts = {**learned_library, learned.name: learned}
    checks = []
    for sz in _size_grid(sizes, len(reference.size_params)):
        ref_call = TaskSpec(reference.name, sz, "any", "any").call_text()
        footprint, ref_error = _cells(ref_concepts, ref_call, None, world)
        match, n_learned, n_ref, error = True, 0, len(footprint), ref_error
        missing: tuple[Cell, ...] = ()
        extra: tuple[Cell, ...] = ()
        for seed in seeds:
            scene = _fresh_scene(np.random.default_rng([seed, *sz]), [c for c, _ in footprint], world)
            ref, ref_err = _cells(
                ref_concepts, TaskSpec(reference.name, sz, scene.color, scene.shape).call_text(), scene, world
            )
            got, got_err = _cells(
                learned_concepts,
                TaskSpec(learned.name, sz, scene.color, scene.shape).call_text(),
                scene,
                world,
            )
            if Counter(ref) != Counter(got) or bool(ref_err) != bool(got_err):
                match = False
                n_learned, n_ref = len(got), len(ref)
                missing = tuple(sorted((Counter(c for c, _ in ref) - Counter(c for c, _ in got)).elements()))
                extra = tuple(sorted((Counter(c for c, _ in got) - Counter(c for c, _ in ref)).elements()))
                error = got_err or ref_err
                break
            n_learned = len(got)
        checks.append(SizeCheck(sz, match, n_learned, n_ref, missing, extra, error))
    accuracy = sum(c.match for c in checks) / len(checks) if checks else 0.0
    return AccuracyReport(accuracy, tuple(checks))

"""Fixtures for generaliser tests: exact lattice demos, oracle plans, and ways to spoil them."""

from __future__ import annotations

import dataclasses
from typing import Mapping, Sequence

import numpy as np

from spg.concepts import CURRICULUM, paper_concepts
from spg.core.types import Box, MoveHead, Plan, Scene
from spg.demos.synthetic import lattice_demo
from spg.generalize import GeneralizeResult, cells_plan, generalize, macro_plan, placed_cells
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef, parse_program


def gt() -> dict[str, ConceptDef]:
    """The paper's ground-truth concepts."""
    return paper_concepts()


def with_program(concepts: Mapping[str, ConceptDef], source: str) -> dict[str, ConceptDef]:
    """The concepts plus the definitions in `source`."""
    defs = parse_program(source, known_concepts=concepts)
    return {**concepts, **{d.name: d for d in defs}}


def make_demos(
    concepts: Mapping[str, ConceptDef],
    name: str,
    sizes: Sequence[tuple[int, ...]],
    seed: int = 0,
    color: str = "red",
    shape: str = "cube",
) -> tuple[list[Demonstration], list[TaskSpec]]:
    """Exact lattice demonstrations of `name` at the given sizes."""
    rng = np.random.default_rng(seed)
    tasks = [TaskSpec(name, tuple(s), color, shape) for s in sizes]
    return [lattice_demo(concepts, t, rng) for t in tasks], tasks


def library_before(name: str) -> tuple[str, ...]:
    """The curriculum concepts learned before `name`."""
    return CURRICULUM[: CURRICULUM.index(name)]


def oracle_plans(
    concepts: Mapping[str, ConceptDef], name: str, sizes: tuple[int, ...], macros: Sequence[str]
) -> list[Plan]:
    """Top-k-like plans: the modular macro trace, the store/reset primitive trace, a head-moves-only trace."""
    plans = [macro_plan(concepts, name, sizes, macros), macro_plan(concepts, name, sizes, ())]
    flat = cells_plan(placed_cells(concepts, name, sizes))
    if flat is not None:
        plans.append(flat)
    return list(dict.fromkeys(plans))


def shuffle_moves(plan: Plan, rng: np.random.Generator) -> Plan:
    """The same plan with every run of consecutive head moves in a random order."""
    out, run = [], []
    for a in plan.actions + (None,):
        if isinstance(a, MoveHead):
            run.append(a)
            continue
        out.extend(run[i] for i in rng.permutation(len(run)))
        run = []
        if a is not None:
            out.append(a)
    return dataclasses.replace(plan, actions=tuple(out))


def drop_trailing_moves(plan: Plan) -> Plan:
    """The plan without the head moves after its last placement."""
    actions = list(plan.actions)
    while actions and isinstance(actions[-1], MoveHead):
        actions.pop()
    return dataclasses.replace(plan, actions=tuple(actions))


def _jitter_box(box: Box, rng: np.random.Generator, frac: float, edge: float) -> Box:
    w, h = box.x2 - box.x1, box.y2 - box.y1
    dx, dy = rng.uniform(-frac, frac) * w, rng.uniform(-frac, frac) * h
    return Box(box.x1 + dx, box.y1 + dy, box.x2 + dx, box.y2 + dy, box.d + rng.uniform(-frac, frac) * edge)


def jitter_demo(demo: Demonstration, rng: np.random.Generator, frac: float = 0.1) -> Demonstration:
    """Every box of every keyframe shifted by up to `frac` of its size (depth: of the edge)."""
    frames = tuple(
        Scene(tuple(dataclasses.replace(o, box=_jitter_box(o.box, rng, frac, demo.edge)) for o in f.objects))
        for f in demo.keyframes
    )
    return dataclasses.replace(demo, keyframes=frames)


def learn(
    name: str,
    demos: Sequence[Demonstration],
    tasks: Sequence[TaskSpec],
    plans: Sequence[Sequence[Plan]],
    library: Mapping[str, ConceptDef],
    params: Sequence[str] = ("n",),
) -> GeneralizeResult:
    """generalize() with the defaults, asserting it found something."""
    result = generalize(name, demos, plans, library, tasks, size_params=params)
    assert result.best is not None, result.reason
    return result

"""Shared fixtures for the plan tests: the paper's concepts, per-library macro tables, demo makers."""

from __future__ import annotations

from typing import Callable

import numpy as np
import pytest

from spg.concepts import CURRICULUM, paper_concepts
from spg.core.types import MakeConcept, Plan
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef
from spg.plan import AbstractModel, DemoTargets, MacroTable


@pytest.fixture(scope="session")
def concepts() -> dict[str, ConceptDef]:
    """The paper's 15 ground-truth concepts."""
    return paper_concepts()


@pytest.fixture(scope="session")
def library(concepts) -> Callable[[str], tuple[dict[str, ConceptDef], MacroTable]]:
    """The library before a concept in the curriculum, with a shared macro table."""
    tables: dict[str, tuple[dict[str, ConceptDef], MacroTable]] = {}

    def get(concept: str) -> tuple[dict[str, ConceptDef], MacroTable]:
        if concept not in tables:
            lib = {n: concepts[n] for n in CURRICULUM[: CURRICULUM.index(concept)]}
            tables[concept] = (lib, MacroTable(lib, 0.05))
        return tables[concept]

    return get


@pytest.fixture(scope="session")
def make_demo(concepts) -> Callable[..., Demonstration]:
    """A lattice demonstration of concept(size) with distractors."""

    def make(
        concept: str,
        size: int,
        seed: int = 0,
        color: str = "red",
        shape: str = "cube",
        instruction: str | None = None,
        n_distractors: int = 6,
    ) -> Demonstration:
        task = TaskSpec(concept, (size,), color, shape)
        return lattice_demo(
            concepts, task, np.random.default_rng(seed), n_distractors=n_distractors, instruction=instruction
        )

    return make


def rebuild_sims(demo: Demonstration, lib: dict[str, ConceptDef], plan: Plan) -> list[float] | None:
    """Execute a plan on the abstract model: the similarity of every placement, or None if invalid."""
    model = AbstractModel(DemoTargets.from_demo(demo), MacroTable(lib, demo.edge))
    outs = model.replay(plan.actions)
    return None if outs is None else [s for o in outs for s in o.sims]


def macros_of(plan: Plan) -> list[tuple[str, int]]:
    """(concept, size) of every macro in a plan, in order."""
    return [(a.concept, a.size) for a in plan.actions if isinstance(a, MakeConcept)]

"""store_head/reset_head in plans: a staircase from primitives only."""

from __future__ import annotations

import numpy as np

from spg.concepts import paper_concepts
from spg.core.types import ResetHead, StoreHead
from spg.demos.synthetic import lattice_demo
from spg.generalize import program_accuracy
from spg.ground.demonstration import TaskSpec
from spg.library.learner import LearnConfig, learn_concept
from spg.library.store import Library
from spg.plan.api import PlanConfig, plan_demonstration


def test_the_planner_stores_and_resets_the_head_to_come_back_down() -> None:
    truth = paper_concepts()
    demo = lattice_demo(truth, TaskSpec("staircase", (4,), "red", "cube"), np.random.default_rng(3))
    result = plan_demonstration(demo, {}, PlanConfig(expansions=3000))
    assert result.explained, result.verdict
    acts = result.best.actions
    assert StoreHead() in acts and ResetHead() in acts


def test_staircases_are_learned_from_primitives_only() -> None:
    truth = paper_concepts()
    rng = np.random.default_rng(4)
    for name in ("staircase", "inverted_staircase"):
        demos = [lattice_demo(truth, TaskSpec(name, (n,), "red", "cube"), rng) for n in (3, 4, 5)]
        out = learn_concept(demos, Library(), LearnConfig(plan=PlanConfig(expansions=3000)))
        src = out.entry.concept.source
        assert "store_head()" in src and "reset_head()" in src and not out.entry.concept.calls(), src
        acc = program_accuracy(out.entry.concept, {}, truth[name], truth, seeds=(0,))
        assert acc.accuracy == 1.0, src

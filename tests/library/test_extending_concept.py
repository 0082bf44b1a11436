"""docs/extending.md, "A concept": a concept of one's own, written as a program and added to a
library, then learned from three demonstrations of it and the learned program building a size
never shown."""

from __future__ import annotations

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.demos.episode import layout_for, run_lattice_episode
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import TaskSpec
from spg.lang import parse_call
from spg.library import Library
from spg.library.learner import LearnConfig, learn_concept
from spg.library.store import add_program
from spg.plan.api import PlanConfig

FENCE = """
def fence(n, objects):
    for i in range(n):
        tower(2, objects)
        move_head('right')
        move_head('right')
"""


def _built(concepts, call):
    layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(1))
    run = run_lattice_episode(concepts, call, layout)
    assert run.error == ""
    return sorted((round(p.final[0], 3), round(p.final[2], 3)) for p in run.trace.placements)


def test_a_written_concept_and_the_same_concept_learned():
    paper = paper_concepts()
    written = add_program(Library(), paper_concepts_text(paper, "tower") + FENCE, "fence.spg")
    call = "fence(6, filter('red', 'cube'))"
    shown = _built(written.concepts(), call)
    assert len(shown) == 12  # six towers of two, one cell apart

    gold = written.concepts()
    demos = [
        lattice_demo(
            gold, TaskSpec("fence", (n,), "red", "cube"), np.random.default_rng([3, n]), program="fence"
        )
        for n in (2, 3, 4)
    ]
    library = add_program(Library(), paper_concepts_text(paper, "tower"), "tower.spg")
    outcome = learn_concept(demos, library, LearnConfig(PlanConfig(expansions=1000)))
    assert outcome.score == pytest.approx(1.0, abs=0.01)
    learned = {**library.concepts(), "fence": outcome.entry.concept}
    assert _built(learned, call) == shown


def paper_concepts_text(paper, name):
    """The source text of one paper concept."""
    return paper[name].source

"""Every registered proposer learns `tower` from three exact demonstrations, and the program builds
a taller tower than any shown (the LLM proposers answered by the STUB server, as a model would).

A proposer registered in spg.generalize.proposer.PROPOSERS is run here without a test of its own.
"""

from __future__ import annotations

import numpy as np
import pytest

import spg.llm.registry  # noqa: F401  (registers the LLM proposers)
from spg.demos.episode import layout_for, run_lattice_episode
from spg.demos.schema import load_demonstration
from spg.generalize.proposer import PROPOSERS, ProposerOptions
from spg.lang import parse_call
from spg.library import Library
from spg.library.learner import LearnConfig, find_demo_files, learn_concept
from spg.plan.api import PlanConfig
from tests.llm.conftest import stub_llm, tower_demos  # noqa: F401  (the STUB server, the demonstrations)

TOWER = """```python
def tower(n, objects):
    for i in range(n):
        keep_at_head(obj=objects)
        move_head(dir='top')
```"""


@pytest.mark.parametrize("name", PROPOSERS.names())
def test_every_proposer_learns_the_tower(name, stub_llm, tower_demos):  # noqa: F811
    stub_llm.answers += [TOWER] * 4
    options = ProposerOptions(llm_url=stub_llm.url, llm_model="stub-model")
    proposer = PROPOSERS.get(name)(options)
    demos = [load_demonstration(f) for f in find_demo_files([tower_demos])]
    outcome = learn_concept(demos, Library(), LearnConfig(PlanConfig(expansions=300), proposer=proposer))
    assert outcome.score >= 0.99
    concepts = {"tower": outcome.entry.concept}
    call = "tower(7, filter('red', 'cube'))"
    layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(1))
    run = run_lattice_episode(concepts, call, layout)
    zs = sorted(p.final[2] for p in run.trace.placements)
    assert len(zs) == 7 and zs[-1] - zs[0] == pytest.approx(6 * 0.05)

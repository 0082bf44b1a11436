"""Learning a concept from images-only demonstrations: perception rebuilds the scenes, the program runs."""

from __future__ import annotations

import numpy as np

from spg.concepts import paper_concepts
from spg.demos.episode import layout_for, run_lattice_episode
from spg.demos.generate import write_demo_set
from spg.lang import parse_call
from spg.library import Library
from spg.library.learner import LearnConfig, learn_concept
from spg.perception.demos import demo_loader
from spg.plan.api import PlanConfig
from spg.world.config import WorldConfig


def test_tower_learned_from_images_only_demonstrations(tiny_grounder, tmp_path):
    model, _ = tiny_grounder
    # distractors of every colour and shape; the tiny network knows red, blue, green and dice only
    paths = write_demo_set(
        "tower", None, None, [2, 3], 1, 3, tmp_path, observations="images", color="red", shape="dice"
    )
    load = demo_loader(lambda: model)
    demos = [load(p) for p in paths]
    assert [len(d.keyframes) for d in demos] == [3, 4]
    assert all(d.initial.objects for d in demos)
    outcome = learn_concept(demos, Library(), LearnConfig(plan=PlanConfig()))
    assert outcome.entry.name == "tower"
    learned = {**paper_concepts(), "tower": outcome.entry.concept}
    call = "tower(6, filter('blue', 'cube'))"
    layout = layout_for(learned, parse_call(call, learned), np.random.default_rng(5), WorldConfig())
    got = run_lattice_episode(learned, call, layout)
    assert not got.error and len(got.trace.placements) == 6
    xs = {round(p.final[0], 4) for p in got.trace.placements}
    zs = sorted(round(p.final[2] / WorldConfig().edge - 0.5) for p in got.trace.placements)
    assert len(xs) == 1 and zs == list(range(6))

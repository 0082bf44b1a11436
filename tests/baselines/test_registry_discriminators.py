"""Every registered SD+G discriminator ranks four diffusion samples of a training scene: one score
per sample, in [0, 1], the prediction keeping the best-ranked one.

A discriminator registered in spg.baselines.predict.DISCRIMINATORS is run here without a test of its own.
"""

from __future__ import annotations

import numpy as np
import pytest

from spg.baselines.features import demo_example
from spg.baselines.predict import DISCRIMINATORS, Query, predict_many
from spg.baselines.train import load_demos


@pytest.mark.parametrize("name", DISCRIMINATORS.names())
def test_every_discriminator_ranks_samples(name, tiny_model, tiny_data):
    demo = load_demos([tiny_data / "I"])[0][0]
    ex = demo_example(demo)
    table_z = (demo.edge / 2 - demo.start_head[2]) / demo.edge
    moved = frozenset(i for i, m in zip(ex.ids, ex.moved) if m)
    draws = np.stack([ex.targets + 0.1 * k for k in range(4)])
    scores = DISCRIMINATORS.get(name)(tiny_model, ex.positions, ex.moved, draws, table_z)
    assert scores.shape == (4,) and np.all((scores >= 0) & (scores <= 1))
    p = predict_many(tiny_model, [Query(ex, table_z, moved, 4, 0)], discriminator=name)[0]
    assert p.samples == 4 and 0.0 <= p.plausibility <= 1.0 and set(p.moved_ids) == moved

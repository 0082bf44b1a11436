"""Every registered grounding (goal planning's will-not-be-floating check and place-random) answers
for a handful of positions and draws table positions (the neural one from the small pre-trained
checkpoints).

A grounding registered in spg.goal.free_cells.GROUNDINGS is run here without a test of its own.
"""

from __future__ import annotations

import numpy as np
import pytest

from spg.goal.free_cells import GROUNDINGS, make_grounding
from spg.world.config import WorldConfig

W = WorldConfig()


@pytest.mark.parametrize("name", GROUNDINGS.names())
def test_every_grounding_checks_and_samples_table_positions(name, small_run):
    grounding = make_grounding(name, W, small_run[0])
    assert grounding.name == name
    resting = np.array([[0.0, 0.1, W.block_z], [0.1, 0.15, W.block_z]])
    floating = resting + [0.0, 0.0, 3 * W.edge]
    answer = grounding.on_table(np.concatenate([resting, floating]))
    assert answer.shape == (4,) and answer.dtype == bool and not answer[2:].any()
    samples = grounding.sample_table(5, np.random.default_rng(0))
    assert samples.shape == (5, 3) and np.isfinite(samples).all()
    assert samples[:, 2] == pytest.approx(W.block_z)

"""Colour and shape through a demonstration's keyframes (tracking) against the final keyframe alone."""

from __future__ import annotations

import numpy as np

from spg.demos.generate import write_demo_set
from spg.perception.grounding_data import CropSet
from spg.perception.grounding_train import shape_targets
from spg.perception.tracking_eval import tracking_accuracy


def test_covered_cubes_and_bricks_train_towards_cube_or_lego():
    data = CropSet(
        np.zeros((4, 5, 16, 16), np.float32),
        ("red",) * 4,
        ("cube", "lego", "lego", "dice"),
        np.full(4, 30),
        np.array([True, True, False, True]),
    )
    t = shape_targets(data, ("cube", "dice", "lego")).numpy()
    assert np.allclose(t, [[0.5, 0, 0.5], [0.5, 0, 0.5], [0, 0, 1], [0, 1, 0]])


def test_tracking_reads_every_block_of_a_tower_on_its_final_keyframe(tiny_grounder, tmp_path):
    model, _ = tiny_grounder
    paths = write_demo_set(
        "tower", None, None, [3], 1, 4, tmp_path, n_distractors=2, color="red", shape="dice"
    )
    rep = tracking_accuracy(paths, model)
    assert rep.demos == 1 and rep.blocks >= 5 and rep.matched == rep.blocks
    assert rep.covered == 2  # the two lower blocks of the tower
    # the tiny network knows red, blue, green and dice: the covered ones are the tower's red dice
    assert rep.shape_tracked_covered == 1.0 and rep.shape_frame_covered == 1.0
    assert rep.color_tracked >= rep.color_frame >= 3 / rep.blocks

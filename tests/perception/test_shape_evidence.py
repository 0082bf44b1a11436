"""Whether a block's shape shows: the scene rendered with the block drawn as another shape."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from spg.core.types import BlockSpec
from spg.perception.grounding_data import CropSet
from spg.perception.grounding_net import GrounderConfig
from spg.perception.grounding_train import accuracy_table, shape_targets
from spg.perception.shape_evidence import block_window, differing_pixels, shape_evidence
from spg.world.config import SHAPES, WorldConfig
from spg.world.tabletop import TabletopEnv

CONFIG = WorldConfig()
E = CONFIG.edge


def test_a_covered_lego_brick_looks_like_a_cube_and_an_uncovered_one_does_not():
    blocks = (
        BlockSpec(0, "red", "lego", (0.1, 0.0, E / 2)),
        BlockSpec(1, "green", "cube", (0.1, 0.0, 1.5 * E)),  # on block 0: hides its studs
        BlockSpec(2, "blue", "lego", (-0.1, 0.0, E / 2)),
        BlockSpec(3, "yellow", "dice", (-0.1, 0.1, E / 2)),
    )
    with TabletopEnv(CONFIG) as env:
        env.reset(0, blocks)
        changed = shape_evidence(env, [0, 2, 3])
        full_rgb, full_depth, _ = env.render()
        with env.shape_swapped(3, "cube"):  # the windowed count equals the full image's
            rgb_c, depth_c, _ = env.render()
        assert block_window(env, 3) is not None
    assert changed[0]["cube"] == 0 and changed[0]["dice"] > 0
    assert min(changed[2].values()) > 0
    assert changed[3]["cube"] == differing_pixels(full_rgb, full_depth, rgb_c, depth_c) > 0
    assert set(changed[3]) == set(SHAPES) - {"dice"}


def test_a_block_whose_shape_does_not_show_is_trained_towards_the_shapes_it_looks_like():
    # crop 0: a lego brick that renders like a cube; crop 1: a die that shows its pips
    change = np.array([[0, 7, -1], [5, -1, 9]], np.int64)
    assert SHAPES == ("cube", "dice", "lego")
    data = CropSet(
        np.zeros((2, 5, 16, 16), np.float32),
        ("red", "red"),
        ("lego", "dice"),
        np.array([10, 10]),
        np.array([True, False]),
        shape_change=change,
    )
    assert list(data.evidence) == [0, 5] and data.alike(0) == ("cube",) and data.alike(1) == ()
    targets = shape_targets(data, SHAPES)
    assert torch.allclose(targets, torch.tensor([[0.5, 0.0, 0.5], [0.0, 1.0, 0.0]]))


class _AlwaysCube(torch.nn.Module):
    """A stand-in grounder that reads every crop as a red cube."""

    config = GrounderConfig(("red", "blue"), SHAPES)

    def forward(self, crops: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        n = len(crops)
        return torch.tensor([[5.0, -5.0]]).repeat(n, 1), torch.tensor([[5.0, -5.0, -5.0]]).repeat(n, 1)


def test_shape_accuracy_is_scored_over_the_blocks_whose_shape_shows():
    # a covered lego brick (looks like a cube), a die showing 2 pixels of pips, a cube, a lego brick
    data = CropSet(
        np.zeros((4, 5, 16, 16), np.float32),
        ("red",) * 4,
        ("lego", "dice", "cube", "lego"),
        np.array([10, 10, 30, 30]),
        np.array([True, False, False, False]),
        shape_change=np.array([[0, 4, -1], [2, -1, 2], [-1, 12, 15], [9, 20, -1]], np.int64),
    )
    shape = accuracy_table(_AlwaysCube(), data)["shape"]  # type: ignore[arg-type]
    assert shape["shows"] == 3 and shape["accuracy_shows"] == pytest.approx(1 / 3)
    assert shape["accuracy"] == pytest.approx(1 / 4)
    assert shape["accuracy_by_evidence"] == [[1, pytest.approx(1 / 3), 3], [3, 0.5, 2], [10, 1.0, 1]]
    assert np.array(shape["confusion_shows"]).sum() == 3
    assert shape["confusion_shows"][shape["rows"].index("lego")] == [1, 0, 0]

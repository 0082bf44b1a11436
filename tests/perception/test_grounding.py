"""The grounding network: disentangled colour/shape probabilities, filter as a probability mask, selection."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from spg.core.types import BlockSpec
from spg.lang.builder import ObjectInfo
from spg.perception.crops import CHANNELS, crops_of
from spg.perception.detect import detect_blocks
from spg.perception.grounding_data import render_crops
from spg.perception.grounding_net import attributes, filter_mask, masked_gumbel_select
from spg.perception.grounding_train import (
    GroundingCheckpointError,
    accuracy_table,
    load_grounder,
    save_grounder,
)
from spg.perception.selector import GroundedSelector
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

from .conftest import TINY_RECIPE

CONFIG = WorldConfig()
E = CONFIG.edge
SCENE = [
    BlockSpec(0, "red", "dice", (-0.3, 0.0, E / 2)),
    BlockSpec(1, "blue", "dice", (-0.1, 0.1, E / 2)),
    BlockSpec(2, "green", "dice", (0.1, 0.0, E / 2)),
    BlockSpec(3, "red", "dice", (0.3, 0.1, E / 2)),
    BlockSpec(4, "blue", "dice", (0.3, 0.1, 1.5 * E)),
]


def test_tiny_model_learns_colours_on_held_out_crops(tiny_grounder):
    model, _ = tiny_grounder
    table = accuracy_table(model, render_crops(range(500, 505), recipe=TINY_RECIPE))
    assert table["n"] > 40
    assert table["color"]["accuracy"] >= 0.9
    assert np.array(table["color"]["confusion"]).sum() == table["n"]


def test_filter_is_a_probability_mask_over_the_scene(tiny_grounder):
    model, _ = tiny_grounder
    with TabletopEnv(CONFIG) as env:
        truth = env.reset(0, SCENE)
        rgb, depth, _ = env.render()
    dets = detect_blocks(depth, CONFIG.camera, E)
    assert len(dets) == len(SCENE)
    crops = crops_of(rgb, depth, CONFIG.camera, E, dets)
    assert crops.shape == (len(SCENE), CHANNELS, 16, 16)
    attrs = attributes(model, torch.from_numpy(crops))
    ids = [min(truth.objects, key=lambda o: math.dist(o.pose.position, d.position)).id for d in dets]
    red = filter_mask(attrs, "red", "any")
    assert all(0.0 <= m <= 1.0 for m in red)
    reds = [m for m, i in zip(red, ids) if SCENE[i].color == "red"]
    others = [m for m, i in zip(red, ids) if SCENE[i].color != "red"]
    assert min(reds) > 0.5 > max(others)
    assert filter_mask(attrs, "any", "any") == [1.0] * len(SCENE)
    assert filter_mask(attrs, "chocolate", "any") == [0.0] * len(SCENE)  # a word it does not know
    both = filter_mask(attrs, "red", "dice")
    assert all(b <= r + 1e-9 for b, r in zip(both, red))  # product of the two probabilities


def test_grounded_selector_picks_the_perceived_blocks(tiny_grounder):
    model, _ = tiny_grounder
    with TabletopEnv(CONFIG) as env:
        env.reset(0, SCENE)
        sel = GroundedSelector(env, model)
        objs = [ObjectInfo(b.id, b.color, b.shape) for b in SCENE]
        blue = sel(objs, "blue", "any")
        assert blue == [1, 4]
        masks = {o.object_id: o.mask for o in sel.calls[0].objects}
        assert all(masks[b] >= 0.5 for b in blue)  # sure ones, in scene order
        assert sel(objs[:4], "blue", "any") == [1]  # only the available ones
    assert sel.to_json()[0]["filter"] == ["blue", "any"]
    assert len(sel.to_json()[0]["objects"]) == len(SCENE)


def test_masked_gumbel_select_respects_the_mask_and_passes_gradients():
    logits = torch.tensor([2.0, 0.5, 1.0], requires_grad=True)
    avail = torch.tensor([False, True, True])
    gen = torch.Generator().manual_seed(0)
    picks = [int(masked_gumbel_select(logits, avail, 0.5, gen).argmax()) for _ in range(50)]
    assert 0 not in picks and set(picks) <= {1, 2}
    out = masked_gumbel_select(logits, avail, 0.5, gen)
    assert float(out.detach().sum()) == pytest.approx(1.0)
    out[2].backward()
    assert logits.grad is not None and float(logits.grad.abs().sum()) > 0
    assert float(logits.grad[0]) == 0.0


def test_checkpoint_round_trip_and_errors(tiny_grounder, tmp_path):
    model, report = tiny_grounder
    path = save_grounder(model, tmp_path, report)
    again = load_grounder(path)
    x = torch.rand(3, CHANNELS, 16, 16)
    with torch.no_grad():
        assert torch.allclose(model(x)[0], again(x)[0])
    path.write_bytes(b"not a checkpoint")
    with pytest.raises(GroundingCheckpointError, match="unusable grounding checkpoint"):
        load_grounder(path)
    with pytest.raises(GroundingCheckpointError, match="missing"):
        load_grounder(tmp_path / "none.pt")

"""Detection from RGB-D renders: one-colour towers split by height, rows split, yawed blocks, accuracy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.core.types import BlockSpec
from spg.perception.detect import DetectorConfig, detect_blocks
from spg.perception.evaluate import match_detections
from spg.perception.pointcloud import point_cloud
from spg.perception.scenes import SceneRecipe, random_scene, visible_pixels
from spg.perception.support import missing_supports
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

CONFIG = WorldConfig()
E = CONFIG.edge


@pytest.fixture(scope="module")
def env():
    with TabletopEnv(CONFIG) as e:
        yield e


def _detect(env, blocks):
    truth = env.reset(0, blocks)
    _rgb, depth, mask = env.render()
    dets = detect_blocks(depth, CONFIG.camera, E)
    return truth, dets, match_detections(truth, dets, E, visible_pixels(mask, truth.ids))


def test_one_colour_tower_splits_into_its_cubes(env):
    tower = [BlockSpec(i, "red", "cube", (0.1, 0.05, E * (i + 0.5))) for i in range(5)]
    truth, dets, score = _detect(env, tower)
    assert len(dets) == 5
    assert score.false_positives == 0
    assert all(m.detection is not None and m.error < 0.003 for m in score.matches)
    heights = sorted(d.position[2] for d in dets)
    assert np.allclose(heights, [E * (k + 0.5) for k in range(5)], atol=0.002)


def test_row_of_one_colour_and_a_yawed_block(env):
    row = [BlockSpec(i, "green", "lego", (-0.2 + i * E, 0.2, E / 2)) for i in range(3)]
    loose = [BlockSpec(3, "green", "lego", (0.3, -0.2, E / 2), yaw=0.5)]
    _truth, dets, score = _detect(env, row + loose)
    assert len(dets) == 4 and score.false_positives == 0
    assert all(m.detection is not None and m.error < 0.005 for m in score.matches)
    yawed = min(dets, key=lambda d: math.dist(d.position, (0.3, -0.2, E / 2)))
    assert abs(yawed.yaw - 0.5) < 0.1


def test_boxes_agree_with_the_simulator(env):
    blocks = [
        BlockSpec(0, "blue", "dice", (0.0, 0.0, E / 2)),
        BlockSpec(1, "white", "cube", (0.0, 0.0, 1.5 * E)),
    ]
    truth, dets, score = _detect(env, blocks)
    for m in score.matches:
        assert m.detection is not None
        assert truth.by_id(m.object_id).box.iou(dets[m.detection].box) > 0.9


def test_random_cluttered_scenes_with_occlusion(env):
    recipe = SceneRecipe(min_blocks=10, max_blocks=20)
    found = total = fp = 0
    for seed in range(3):
        blocks = random_scene(np.random.default_rng([seed, 5]), CONFIG, recipe)
        _truth, _dets, score = _detect(env, blocks)
        seen = [m for m in score.matches if m.visible_pixels >= 20]
        found += sum(m.detection is not None for m in seen)
        total += len(seen)
        fp += score.false_positives
    assert total >= 20
    assert found / total >= 0.95
    assert fp <= 1


def test_hidden_tower_blocks_found_under_the_block_on_top(env):
    """A tower behind a lower one: only its top shows; the blocks it stands on are added."""
    front = [BlockSpec(i, "red", "cube", (0.0, -0.05, E * (i + 0.5))) for i in range(3)]
    back = [BlockSpec(3 + i, "blue", "cube", (0.0, -0.05 + E, E * (i + 0.5))) for i in range(4)]
    _truth, dets, score = _detect(env, front + back)
    hidden = [m for m in score.matches if m.visible_pixels == 0]
    assert hidden  # the camera sees none of these
    assert all(m.detection is not None and m.error < 0.005 for m in score.matches)
    assert score.false_positives == 0
    assert all(dets[m.detection].votes == 0 for m in hidden if m.detection is not None)
    off = detect_blocks(env.render()[1], CONFIG.camera, E, DetectorConfig(support=False, residual=False))
    assert len(off) < len(dets)  # without the support rule they are missed


def test_no_support_where_the_camera_sees_the_table(env):
    """A block claimed above empty table: the camera sees through the space below it, so no support."""
    env.reset(0, [BlockSpec(0, "red", "cube", (0.3, 0.1, E / 2))])
    _rgb, depth, _mask = env.render()
    pc = point_cloud(depth, CONFIG.camera, 0.4 * E, 0.06 * E)
    floating = [((-0.2, 0.0, 2.5 * E), 0.0, np.zeros(0, np.int64))]
    assert missing_supports(floating, pc, depth, CONFIG.camera, E, 0.5 * E, 0.15 * E, 2) == []
    standing = [((0.3, 0.1, 1.5 * E), 0.0, np.zeros(0, np.int64))]  # as if stacked on the real block
    (support,) = missing_supports(standing, pc, depth, CONFIG.camera, E, 0.5 * E, 0.15 * E, 2)
    assert support[0] == (0.3, 0.1, E / 2) and len(support[2]) > 20  # the real block, its pixels
    lone = [((0.3, 0.1, 2.5 * E), 0.0, np.zeros(0, np.int64))]  # the level-1 space is seen through
    assert missing_supports(lone, pc, depth, CONFIG.camera, E, 0.5 * E, 0.15 * E, 2) == []


def test_slivers_become_blocks(env):
    """Cluttered scenes: blocks showing only a few pixels are found; precision stays."""
    recipe = SceneRecipe(min_blocks=20, max_blocks=30)
    base = DetectorConfig(support=False, residual=False)
    found = {True: 0, False: 0}
    total = fp = 0
    for seed in range(3):
        blocks = random_scene(np.random.default_rng([seed, 7]), CONFIG, recipe)
        truth = env.reset(0, blocks)
        _rgb, depth, mask = env.render()
        vis = visible_pixels(mask, truth.ids)
        for full in (True, False):
            dets = detect_blocks(depth, CONFIG.camera, E, DetectorConfig() if full else base)
            score = match_detections(truth, dets, E, vis)
            seen = [m for m in score.matches if m.visible_pixels >= 1]
            found[full] += sum(m.detection is not None for m in seen)
            if full:
                total += len(seen)
                fp += score.false_positives
    assert found[True] > found[False]
    assert found[True] / total >= 0.97
    assert fp <= 2


def test_a_stray_cell_between_diagonal_neighbours_is_dropped(env):
    """Blocks touching at a corner share a lattice; a few stray votes in the empty cell beside them
    make a cell the camera sees through, which is no block."""
    diagonal = [BlockSpec(i, "gray", "lego", (-0.825 + i * E, -0.425 + i * E, E / 2)) for i in range(3)]
    truth = env.reset(0, diagonal)
    depth = env.render()[1]
    kept = detect_blocks(depth, CONFIG.camera, E)
    every = detect_blocks(depth, CONFIG.camera, E, DetectorConfig(weak_votes=0))
    assert len(every) == 4  # the stray cell
    assert len(kept) == 3
    assert all(min(math.dist(d.position, o.pose.position) for o in truth.objects) < 0.005 for d in kept)


def test_a_row_going_away_at_the_back_of_the_table_is_every_block(env):
    """Far from the camera a lego brick's top is all studs (no trustworthy normal), and the front
    brick hides the faces of those behind it: they show only their tops, one strip of pixels,
    which is split into a brick per cell."""
    row = [BlockSpec(i, "orange", "lego", (15.5 * E, (6.5 + i) * E, E / 2)) for i in range(4)]
    _truth, dets, score = _detect(env, row)
    assert all(m.visible_pixels > 0 for m in score.matches)
    assert len(dets) == 4 and score.false_positives == 0
    assert all(m.detection is not None and m.error < 0.005 for m in score.matches)

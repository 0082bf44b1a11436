"""Pixel ownership: a pixel shows the block on whose surface its point lies, not the one it voted for."""

from __future__ import annotations

import math

import numpy as np

from spg.core.types import BlockSpec
from spg.lang.builder import ObjectInfo
from spg.perception.detect import DetectorConfig, detect_blocks
from spg.perception.evaluate import match_detections
from spg.perception.ownership import reassign_pixels, surface_distance
from spg.perception.pointcloud import PointCloud
from spg.perception.scenes import random_scene, visible_pixels
from spg.perception.sight_builder import SightAgent
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

CONFIG = WorldConfig()
E = CONFIG.edge


def _cloud(points: list[tuple[float, float, float]]) -> PointCloud:
    n = len(points)
    flat = np.arange(n, dtype=np.int64)
    ones = np.ones((1, n), bool)
    return PointCloud((1, n), ones, flat, np.asarray(points, float), np.zeros((n, 3)), ones[0], ones)


def test_surface_distance_is_zero_on_the_faces_and_grows_off_them():
    pts = np.array([[0.0, 0.0, E / 2], [E / 2, 0.01, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, E]])
    d = surface_distance(pts, (0.0, 0.0, 0.0), 0.3, E)
    assert d[0] < 1e-9 and abs(d[2] - E / 2) < 1e-9 and abs(d[3] - E / 2) < 1e-9
    assert d[1] > 0.001  # on the unrotated face, not on the block turned by 0.3 rad


def test_a_pixel_on_its_neighbours_top_goes_to_that_neighbour():
    a, b = (0.0, 0.0, E / 2), (0.0, E, E / 2)  # side by side along y
    # on b's top face 1 mm inside its edge (voted for a), on a's top face, on a's side
    cloud = _cloud([(0.01, E / 2 + 0.001, E), (0.0, 0.01, E), (E / 2, 0.0, E / 4)])
    owned = reassign_pixels([(a, 0.0, np.array([0, 1, 2])), (b, 0.0, np.array([], np.int64))], cloud, E, 0.0)
    assert owned[0].tolist() == [1, 2] and owned[1].tolist() == [0]
    # with a slack larger than the 1 mm the pixel stays with the block it voted for
    kept = reassign_pixels([(a, 0.0, np.array([0, 1, 2])), (b, 0.0, np.array([], np.int64))], cloud, E, 0.002)
    assert kept[0].tolist() == [0, 1, 2]


def test_blocks_that_show_no_pixel_get_no_pixel():
    """Held-out scenes where, before, a hidden block owned a few pixels of the block beside it."""
    wrong = {True: 0, False: 0}
    with TabletopEnv(CONFIG) as env:
        for seed in (200_000, 200_011, 200_027):
            truth = env.reset(seed, random_scene(np.random.default_rng([seed, 23]), CONFIG))
            _rgb, depth, mask = env.render()
            for reown in (True, False):
                dets = detect_blocks(
                    depth, CONFIG.camera, E, DetectorConfig(reown_slack=0.0 if reown else -1.0)
                )
                score = match_detections(truth, dets, E, visible_pixels(mask, truth.ids))
                for m in score.matches:
                    if m.detection is None or dets[m.detection].votes == 0:
                        continue
                    wrong[reown] += int(
                        (mask.reshape(-1)[dets[m.detection].pixels] == m.object_id).sum() == 0
                    )
    assert wrong[False] >= 3  # voters alone: hidden blocks read their neighbours' pixels
    # one edge pixel with no trustworthy normal lies within 0.1 mm as near the hidden block's
    # open side as its own block's top: geometry cannot tell that one
    assert wrong[True] <= 1


def test_a_block_that_shows_no_pixel_is_never_selected(tiny_grounder):
    """filter('any', 'any') over a tower behind a lower one: the blocks under its top are inferred, not seen."""
    model, _ = tiny_grounder
    front = [BlockSpec(i, "red", "cube", (0.0, -0.05, E * (i + 0.5))) for i in range(3)]
    back = [BlockSpec(3 + i, "blue", "cube", (0.0, -0.05 + E, E * (i + 0.5))) for i in range(4)]
    with TabletopEnv(CONFIG) as env:
        truth = env.reset(0, front + back)
        mask = env.render()[2]
        agent = SightAgent(env, model)
    seen = agent.world.state
    chosen = agent([ObjectInfo(p.id, p.color, p.shape) for p in seen], "any", "any")
    hidden = {i for i, n in visible_pixels(mask, truth.ids).items() if n == 0}
    # which true block each perceived one is, by position (the test's knowledge, not the agent's)
    true_of = {
        p.id: min(truth.objects, key=lambda o: math.dist(o.pose.position, p.position)).id for p in seen
    }
    assert hidden and not hidden & {true_of[i] for i in chosen}
    assert set(true_of.values()) >= hidden  # they are detected, just not read
    assert {true_of[i] for i in chosen} == set(truth.ids) - hidden

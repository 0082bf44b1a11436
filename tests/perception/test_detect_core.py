"""The detector's votes alone, with every inference after them off (no supports, no residual blocks,
no empty-space check, no level snapping): a tower splits into its blocks by height, a lego brick's
studs make no block, a turned block's centre and yaw come from its faces.

With those stages on (tests/perception/test_detect.py) a vote gone wrong is often repaired by a
later stage (a block missed under another comes back as a support); here nothing repairs it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.core.types import BlockSpec
from spg.perception.detect import DetectorConfig, detect_blocks
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

WORLD = WorldConfig()
E = WORLD.edge
CORE = DetectorConfig(support=False, residual=False, weak_votes=0, level_snap=0.0)


@pytest.fixture(scope="module")
def env():
    with TabletopEnv(WORLD) as e:
        yield e


def _seen(env, specs, cfg=CORE):
    env.reset(0, specs)
    _rgb, depth, _mask = env.render()
    return detect_blocks(depth, WORLD.camera, E, cfg), [env.position(s.id) for s in specs]


def _matched(found, truth, tol):
    """Every true block has one detection within `tol` edges, and there is no other detection."""
    assert len(found) == len(truth), [d.position for d in found]
    for t in truth:
        assert min(math.dist(d.position, t) for d in found) < tol * E, (t, [d.position for d in found])


def test_a_tower_of_identical_cubes_splits_by_height(env):
    specs = [BlockSpec(i, "red", "cube", (0.05, 0.05, E * (i + 0.5))) for i in range(3)]
    found, truth = _seen(env, specs)
    _matched(found, truth, 0.01)
    assert all(d.votes >= CORE.min_votes for d in found)


def test_lego_studs_make_no_block_of_their_own(env):
    found, truth = _seen(env, [BlockSpec(0, "blue", "lego", (0.0, 0.0, E / 2))])
    _matched(found, truth, 0.01)
    found, truth = _seen(env, [BlockSpec(i, "blue", "lego", (0.0, 0.0, E * (i + 0.5))) for i in range(2)])
    _matched(found, truth, 0.01)


def test_a_turned_block_s_centre_and_yaw_come_from_its_faces(env):
    found, truth = _seen(env, [BlockSpec(0, "red", "cube", (0.1, 0.0, E / 2), 0.3)])
    _matched(found, truth, 0.005)
    assert found[0].yaw == pytest.approx(0.3, abs=0.02)
    assert found[0].orientation == pytest.approx(
        (0.0, 0.0, math.sin(found[0].yaw / 2), math.cos(found[0].yaw / 2))
    )


def test_blocks_apart_are_found_each_once(env):
    specs = [
        BlockSpec(0, "red", "cube", (-0.15, 0.0, E / 2)),
        BlockSpec(1, "blue", "cube", (0.0, 0.1, E / 2), 0.5),
        BlockSpec(2, "green", "dice", (0.2, -0.05, E / 2)),
    ]
    found, truth = _seen(env, specs)
    _matched(found, truth, 0.1)  # a lone block's hidden faces leave its centre a few mm off
    assert [d.position for d in found] == sorted(d.position for d in found)  # ordered by position


CLUSTER = [
    BlockSpec(0, "red", "dice", (0.0, 0.0, E / 2)),
    BlockSpec(1, "blue", "dice", (0.0, 0.0, 1.5 * E)),
    BlockSpec(2, "green", "dice", (E, 0.0, E / 2)),
    BlockSpec(3, "red", "cube", (-0.15, 0.05, E / 2), 0.4),
]


def _ownership(env, cfg):
    """Per true block: (pixels of its detection, the fraction that are its own, its visible pixels)."""
    env.reset(0, CLUSTER)
    _rgb, depth, mask = env.render()  # the instance mask, here only to check the detector's answer
    flat = mask.reshape(-1)
    out = {}
    for d in detect_blocks(depth, WORLD.camera, E, cfg):
        sid = min(CLUSTER, key=lambda s: math.dist(env.position(s.id), d.position)).id
        assert sid not in out
        out[sid] = (len(d.pixels), float((flat[d.pixels] == sid).mean()), int((flat == sid).sum()))
        assert d.votes == len(d.pixels)
    assert sorted(out) == [0, 1, 2, 3]
    return out


def test_every_pixel_goes_to_its_own_block_and_the_outline_is_claimed(env):
    """Voters first (pixels with a trustworthy normal), then the pixels near a block's open faces
    (its outline, a die's pips: `claim_reach`): all of each block's pixels, none of another's."""
    claimed = _ownership(env, DetectorConfig())
    voters = _ownership(env, DetectorConfig(claim_reach=-1.0))
    voters_only = _ownership(env, DetectorConfig(reown_slack=-1.0))
    for sid, (n, pure, visible) in claimed.items():
        assert pure == 1.0 and n >= 0.9 * visible, (sid, n, visible)
        n_voters, pure_voters, _ = voters[sid]
        assert pure_voters == 1.0 and n_voters < 0.75 * n, (sid, n_voters, n)
        assert voters_only[sid] == voters[sid]  # reowning moves no voter here; without it no claim either
    assert _ownership(env, DetectorConfig(claim_reach=40.0)) == claimed  # nothing farther to claim


def test_a_turned_block_s_box_is_the_turned_cube_s(env):
    from spg.world.geometry import Camera

    found, _truth = _seen(env, [BlockSpec(0, "red", "cube", (0.1, 0.0, E / 2), 0.7)], DetectorConfig())
    (d,) = found
    true_box = env.observe().objects[0].box
    got = (d.box.x1, d.box.y1, d.box.x2, d.box.y2)
    assert got == pytest.approx((true_box.x1, true_box.y1, true_box.x2, true_box.y2), abs=0.001)
    square = Camera(WORLD.camera).box_of_block(d.position, E, (0.0, 0.0, 0.0, 1.0))  # not turned
    assert max(abs(a - b) for a, b in zip(got, (square.x1, square.y1, square.x2, square.y2))) > 0.003


def test_own_margin_adds_the_points_inside_the_block(env):
    """own_margin > 0: a detection's pixels are its voters and every foreground point inside its
    block grown by the margin; still only its own block's pixels."""
    env.reset(0, CLUSTER)
    _rgb, depth, mask = env.render()
    flat = mask.reshape(-1)
    base = DetectorConfig(reown_slack=-1.0)  # voters only, so that the margin's pixels show
    voters = detect_blocks(depth, WORLD.camera, E, base)
    grown = detect_blocks(depth, WORLD.camera, E, DetectorConfig(reown_slack=-1.0, own_margin=0.05))
    assert len(voters) == len(grown) == 4
    for v, g in zip(voters, grown):
        assert v.position == g.position and v.votes == g.votes == len(v.pixels)
        assert set(v.pixels.tolist()) < set(g.pixels.tolist())  # more than its voters
        sid = int(np.bincount(flat[v.pixels]).argmax())
        assert (flat[g.pixels] == sid).mean() > 0.85  # the grown block reaches a little into its neighbours
        assert list(g.pixels) == sorted(g.pixels)

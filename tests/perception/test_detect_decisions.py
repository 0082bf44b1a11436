"""The detector's decisions on hand-made inputs: duplicates are merged, heights snap to a level.

`_merge` and `_snap` decide what one block seen twice becomes and where a block's centre sits;
the renders of tests/perception/test_detect.py exercise them only through whole scenes.
"""

from __future__ import annotations

import numpy as np
import pytest

from spg.core.types import BlockSpec
from spg.perception.detect import DetectorConfig, _merge, _snap, detect_blocks
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

E = 0.05
CFG = DetectorConfig()  # merge_distance 0.5 edge, level_snap 0.2 edge


def found(x: float, yaw: float, pixels: range):
    return ((x, 0.0, E / 2), yaw, np.array(list(pixels)))


def test_duplicates_are_merged_into_the_strongest():
    weak = found(0.0, 0.1, range(0, 3))
    strong = found(0.3 * E, 0.2, range(10, 20))
    other = found(2 * E, 0.3, range(30, 35))
    kept = _merge([weak, other, strong], E, CFG)
    assert len(kept) == 2
    (pos, yaw, pix), (pos2, yaw2, pix2) = kept
    assert (pos, yaw) == (strong[0], strong[1])  # the strongest keeps its centre and yaw
    assert sorted(pix.tolist()) == list(range(0, 3)) + list(range(10, 20))  # and gets every pixel
    assert (pos2, yaw2, pix2.tolist()) == (other[0], other[1], list(range(30, 35)))


@pytest.mark.parametrize("gap, merged", [(0.49, True), (0.51, False), (0.0, True)])
def test_merge_distance_is_the_config_s(gap, merged):
    a, b = found(0.0, 0.0, range(5)), found(gap * E, 0.0, range(5, 8))
    assert len(_merge([a, b], E, CFG)) == (1 if merged else 2)
    assert len(_merge([a, b], E, DetectorConfig(merge_distance=0.1))) == (1 if gap < 0.1 else 2)


@pytest.mark.parametrize(
    "z_edges, snapped_edges",
    [
        (0.5, 0.5),
        (0.62, 0.5),  # a lego brick's top read high by its studs: back on the table
        (0.31, 0.5),
        (1.69, 1.5),
        (1.32, 1.5),  # 0.18 edge below the level: snapped
        (1.25, 1.25),  # a quarter edge off: left as measured
        (0.95, 0.95),
        (2.74, 2.74),
    ],
)
def test_heights_snap_to_the_nearest_level_within_reach(z_edges, snapped_edges):
    assert _snap(z_edges * E, E, 0.2) == pytest.approx(snapped_edges * E, abs=1e-12)


def test_snap_reach_is_the_argument():
    assert _snap(1.25 * E, E, 0.3) == pytest.approx(1.5 * E, abs=1e-12)
    assert _snap(1.4 * E, E, 0.05) == pytest.approx(1.4 * E, abs=1e-12)


def test_a_rendered_tower_s_heights_are_on_the_levels():
    world = WorldConfig()
    e = world.edge
    tower = [BlockSpec(i, "blue", "lego", (0.1, 0.05, e * (i + 0.5))) for i in range(3)]
    with TabletopEnv(world) as env:
        env.reset(0, tower)
        _rgb, depth, _mask = env.render()
    snapped = sorted(d.position[2] for d in detect_blocks(depth, world.camera, e))
    assert snapped == pytest.approx([e * (k + 0.5) for k in range(3)], abs=1e-9)
    raw = sorted(d.position[2] for d in detect_blocks(depth, world.camera, e, DetectorConfig(level_snap=0.0)))
    assert len(raw) == 3 and max(abs(z - e * (k + 0.5)) for k, z in enumerate(raw)) > 1e-6


def test_the_bounds_are_inclusive_for_snapping_and_exclusive_for_merging():
    """Dyadic lengths (edge 0.5 m) put a height exactly on the snap reach and two detections exactly
    the merge distance apart."""
    e = 0.5
    assert _snap(0.375, e, 0.25) == 0.25  # a quarter edge off the level, reach a quarter edge: snapped
    assert _snap(0.375, e, 0.125) == 0.375
    a = ((0.0, 0.0, 0.25), 0.0, np.arange(5))
    b = ((0.25, 0.0, 0.25), 0.0, np.arange(5, 8))  # exactly half an edge apart: two blocks
    assert len(_merge([a, b], e, CFG)) == 2
    c = ((0.2499, 0.0, 0.25), 0.0, np.arange(5, 8))
    assert len(_merge([a, c], e, CFG)) == 1

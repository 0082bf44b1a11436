"""Every registered block detector finds a tower of two and a loose block in a render: three
detections, each within 5 mm of its block, none extra, through `perceive_frame` too.

A detector registered in spg.perception.models.DETECTORS is run here without a test of its own.
"""

from __future__ import annotations

import pytest

from spg.core.types import BlockSpec
from spg.perception.demos import perceive_frame
from spg.perception.detect import DetectorConfig
from spg.perception.evaluate import match_detections
from spg.perception.models import DETECTORS
from spg.perception.scenes import visible_pixels
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

CONFIG = WorldConfig()
E = CONFIG.edge
BLOCKS = [
    BlockSpec(0, "red", "dice", (0.05, 0.05, E / 2)),
    BlockSpec(1, "blue", "dice", (0.05, 0.05, 1.5 * E)),
    BlockSpec(2, "green", "dice", (-0.2, 0.15, E / 2)),
]


@pytest.mark.parametrize("name", DETECTORS.names())
def test_every_detector_finds_the_blocks(name, tiny_grounder):
    with TabletopEnv(CONFIG) as env:
        truth = env.reset(0, BLOCKS)
        rgb, depth, mask = env.render()
    dets = DETECTORS.get(name)(depth, CONFIG.camera, E, DetectorConfig())
    score = match_detections(truth, dets, E, visible_pixels(mask, truth.ids))
    assert len(dets) == 3 and score.false_positives == 0
    assert all(m.detection is not None and m.error < 0.005 for m in score.matches)
    frame = perceive_frame(
        rgb, depth, CONFIG.camera, E, tiny_grounder[0], DetectorConfig(), detector_name=name
    )
    assert len(frame.detections) == 3 and frame.color_probs.shape[0] == 3

"""The reward's box similarity tells apart cells that look alike in 2-D from this camera."""

from spg.core.types import box_iou, box_similarity
from spg.world.config import WorldConfig
from spg.world.geometry import Camera


def test_on_top_and_behind_differ_although_their_2d_boxes_overlap():
    world = WorldConfig()
    cam, e = Camera(world.camera), world.edge
    z = world.block_z
    top = cam.box_of_block((0.0, 0.0, z + e), e)
    behind = cam.box_of_block((0.0, e, z), e)
    assert box_iou(top.as_tuple(), behind.as_tuple()) > 0.5  # 2-D IoU alone would confuse them
    assert box_similarity(top, behind, e) == 0.0
    assert box_similarity(top, top, e) == 1.0


def test_neighbours_score_low_and_small_jitter_scores_high():
    world = WorldConfig()
    cam, e = Camera(world.camera), world.edge
    z = world.block_z
    here = cam.box_of_block((0.3, -0.2, z), e)
    right = cam.box_of_block((0.3 + e, -0.2, z), e)
    nudged = cam.box_of_block((0.3 + 0.1 * e, -0.2, z), e)
    assert box_similarity(here, right, e) < 0.2
    assert box_similarity(here, nudged, e) > 0.7

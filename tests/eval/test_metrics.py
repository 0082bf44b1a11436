"""Scores on crafted scenes: a perfect copy, one block one cell off, nothing built."""

from __future__ import annotations

import pytest

from spg.core.types import BlockSpec, box_iou
from spg.demos.synthetic import observe
from spg.eval.metrics import mean_se, relative_decrease, score_state
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

E = WorldConfig().edge
CAM = Camera(WorldConfig().camera)
BLOCKS = tuple(BlockSpec(i, "red", "cube", (0.3 + 0.1 * i, 0.4, E / 2)) for i in range(4))
TOWER = {i: (0.0, 0.0, E / 2 + i * E) for i in range(4)}


def scene(positions):
    """A scene of BLOCKS at the given positions (others where they started)."""
    pos = {b.id: b.position for b in BLOCKS} | positions
    return observe(BLOCKS, pos, {}, CAM, E)


def test_perfect_copy_scores_one_and_zero():
    initial, gold = scene({}), scene(TOWER)
    s = score_state(initial, scene(TOWER), gold, E)
    assert s.iou == pytest.approx(1.0) and s.mse_e3 == pytest.approx(0.0) and s.n_objects == 4


def test_one_block_one_cell_off_lowers_iou_by_its_share():
    initial, gold = scene({}), scene(TOWER)
    off = dict(TOWER)
    off[3] = (E, 0.0, E / 2 + 3 * E)  # top block one cell to the right
    final = scene(off)
    s = score_state(initial, final, gold, E)
    one = box_iou(final.by_id(3).box.as_tuple(), gold.by_id(3).box.as_tuple())
    assert one < 0.1  # a full edge off: the two boxes barely touch
    assert s.iou == pytest.approx((3 + one) / 4)
    assert s.iou == pytest.approx(0.75, abs=0.03)
    sq = sum((a - b) ** 2 for a, b in zip(final.by_id(3).box.as_tuple(), gold.by_id(3).box.as_tuple())) / 5
    assert s.mse_e3 == pytest.approx(1e3 * sq / 4) and s.mse_e3 > 0


def test_nothing_built_scores_zero_iou():
    initial, gold = scene({}), scene(TOWER)
    assert score_state(initial, initial, gold, E).iou == pytest.approx(0.0, abs=1e-6)


def test_mean_se_and_relative_decrease():
    m = mean_se([1.0, 0.0, 1.0, 0.0])
    assert m.mean == 0.5 and m.se == pytest.approx(0.2886751, rel=1e-6) and m.n == 4
    assert relative_decrease(0.96, 0.89) == pytest.approx(7.2917, rel=1e-3)


def test_interchangeable_blocks_are_paired_by_place_within_their_kind():
    from spg.eval.metrics import score_state_interchangeable

    blocks = (
        *BLOCKS[:3],
        BlockSpec(3, "blue", "cube", (0.6, 0.4, E / 2)),
        BlockSpec(4, "red", "cube", (0.7, 0.4, E / 2)),
    )

    def at(positions):  # type: ignore[no-untyped-def]
        return observe(blocks, {b.id: b.position for b in blocks} | positions, {}, CAM, E)

    initial = at({})
    gold = at({0: TOWER[0], 1: TOWER[1], 2: TOWER[2]})
    other_reds = at({4: TOWER[0], 1: TOWER[1], 2: TOWER[2]})  # another red cube at the bottom
    assert score_state(initial, other_reds, gold, E).iou < 0.7  # object by object: two blocks wrong
    assert score_state_interchangeable(initial, other_reds, gold, E).iou == pytest.approx(1.0)
    blue_bottom = at({3: TOWER[0], 1: TOWER[1], 2: TOWER[2]})  # a blue cube is not a red one
    s = score_state_interchangeable(initial, blue_bottom, gold, E)
    assert s.iou == pytest.approx(2 / 4, abs=0.02) and s.n_objects == 4
    same = score_state_interchangeable(initial, gold, gold, E)
    assert same == score_state(initial, gold, gold, E)

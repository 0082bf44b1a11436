"""Verification block for block: cells decide, the box similarity is only a diagnostic."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spg.core.types import Box, box_similarity
from spg.demos.synthetic import lattice_demo
from spg.generalize import verify
from spg.generalize.verify import (
    DemoCells,
    DemoScore,
    VerifyConfig,
    box_cell,
    compare_cells,
    demo_cells,
    run_on_demo,
)
from spg.ground.demonstration import TaskSpec
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

from .helpers import gt, jitter_demo, make_demos, with_program

GAP_ROW = """
def gap_row(n, objects):
    for _ in range(n - 1):
        keep_at_head(obj=objects)
        move_head('right')
    move_head('right')
    keep_at_head(obj=objects)
"""

BOX = Box(0.0, 0.0, 1.0, 1.0, 1.0)
ROW3 = DemoCells((((0, 0, 0),), ((1, 0, 0),), ((2, 0, 0),)), ((0, 0, 0), (1, 0, 0), (2, 0, 0)), (BOX,) * 3)


def _placed(*cells, ok=True):
    return [(c, BOX, ok) for c in cells]


def test_the_demonstrated_cells_in_the_demonstrated_order_are_reproduced() -> None:
    d = compare_cells(_placed((0, 0, 0), (1, 0, 0), (2, 0, 0)), ROW3, 0.05, 0.5)
    assert d.reproduced and d.in_order and d.score == 1.0
    assert (d.placed, d.expected, d.missing, d.extra, d.unsupported) == (3, 3, (), (), 0)


def test_one_block_in_the_wrong_cell_is_not_reproduced_and_says_which() -> None:
    d = compare_cells(_placed((0, 0, 0), (1, 0, 0), (3, 0, 0)), ROW3, 0.05, 0.5)
    assert not d.reproduced and d.missing == ((2, 0, 0),) and d.extra == ((3, 0, 0),)
    assert d.describe() == "2 of 3 blocks in the demonstration's cells; missing (2, 0, 0); extra (3, 0, 0)"


def test_an_extra_block_is_not_reproduced_even_when_every_shown_cell_is_filled() -> None:
    d = compare_cells(_placed((0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)), ROW3, 0.05, 0.5)
    assert not d.reproduced and d.missing == () and d.extra == ((3, 0, 0),) and not d.in_order
    assert d.placed == 4 and d.expected == 3 and "4 placed" in d.describe()


def test_a_missing_block_is_not_reproduced() -> None:
    d = compare_cells(_placed((0, 0, 0), (1, 0, 0)), ROW3, 0.05, 0.5)
    assert not d.reproduced and d.missing == ((2, 0, 0),) and d.extra == () and not d.in_order
    assert d.score == 2 / 3


def test_a_block_that_does_not_stand_or_a_failed_run_is_not_reproduced() -> None:
    floating = compare_cells(_placed((0, 0, 0), (1, 0, 0)) + _placed((2, 0, 0), ok=False), ROW3, 0.05, 0.5)
    assert not floating.reproduced and floating.unsupported == 1 and "1 not standing" in floating.describe()
    assert floating.score == 2 / 3
    failed = compare_cells(_placed((0, 0, 0), (1, 0, 0), (2, 0, 0)), ROW3, 0.05, 0.5, error="boom")
    assert not failed.reproduced and not failed.in_order and "then: boom" in failed.describe()
    assert failed.score == 3 / 4  # the failed step counts as one more block


def test_another_order_reproduces_the_final_structure_and_is_reported() -> None:
    d = compare_cells(_placed((2, 0, 0), (1, 0, 0), (0, 0, 0)), ROW3, 0.05, 0.5)
    assert d.reproduced and not d.in_order


def test_two_blocks_of_one_step_may_come_in_either_order() -> None:
    shown = DemoCells((((0, 0, 0),), ((2, 0, 0), (1, 0, 0))), ((0, 0, 0), (1, 0, 0), (2, 0, 0)), (BOX,) * 3)
    assert compare_cells(_placed((0, 0, 0), (1, 0, 0), (2, 0, 0)), shown, 0.05, 0.5).in_order
    assert not compare_cells(_placed((1, 0, 0), (0, 0, 0), (2, 0, 0)), shown, 0.05, 0.5).in_order


def test_a_gap_before_the_last_block_fails_although_its_similarity_reaches_0_9() -> None:
    truth = with_program(gt(), GAP_ROW)
    demo = lattice_demo(
        truth, TaskSpec("row", (10,), "red", "cube"), np.random.default_rng(0), program="gap_row"
    )
    d = run_on_demo(truth, "row", TaskSpec("row", (10,), "red", "cube"), demo, VerifyConfig())
    assert d.score >= 0.9 and not d.reproduced, d
    assert d.missing == ((10, 0, 0),) and d.extra == ((9, 0, 0),)


def test_the_demonstrated_cells_survive_box_jitter() -> None:
    truth = gt()
    demos, _ = make_demos(truth, "pyramid", [(3,)], seed=7)
    exact = demo_cells(demos[0], WorldConfig())
    noisy = demo_cells(jitter_demo(demos[0], np.random.default_rng(7), 0.2), WorldConfig())
    assert noisy.final == exact.final and noisy.steps == exact.steps
    assert len(exact.final) == 9 and exact.final[0] == (0, 0, 0)


def test_the_cells_are_read_off_the_boxes_not_the_poses() -> None:
    truth = gt()
    demos, _ = make_demos(truth, "tower", [(3,)], seed=8)
    demo = demos[0]
    camera = Camera(WorldConfig().camera)
    last = demo.keyframes[-1]
    top = max(last.objects, key=lambda o: o.pose.position[2])
    moved = camera.box_of_block(
        (top.pose.position[0] + demo.edge, top.pose.position[1], top.pose.position[2]), demo.edge
    )
    frames = demo.keyframes[:-1] + (
        dataclasses.replace(
            last, objects=tuple(dataclasses.replace(o, box=moved) if o is top else o for o in last.objects)
        ),
    )
    cells = demo_cells(dataclasses.replace(demo, keyframes=frames), WorldConfig())
    assert (1, 0, 2) in cells.final and (0, 0, 2) not in cells.final


def test_verify_counts_a_demonstration_as_failing_only_by_its_cells() -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "tower", [(3,), (4,)], seed=9)
    right = verify(truth["tower"], {}, demos, tasks)
    assert right.failing == () and right.explains and all(isinstance(d, DemoScore) for d in right.details)
    tall = with_program(
        {},
        "def tower(n, objects):\n    for _ in range(n + 1):\n        keep_at_head(obj=objects)\n        move_head('top')\n",
    )
    wrong = verify(tall["tower"], {}, demos, tasks)
    assert wrong.failing == (0, 1) and not wrong.explains
    # every shown cell is filled, then the extra block finds no matching object: still a failure
    assert all(d.placed == d.expected and not d.missing and d.error for d in wrong.details)


def test_describe_lists_at_most_four_cells_then_counts_the_rest() -> None:
    five = DemoScore(0.0, 0, 5, missing=((0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0), (4, 0, 0)))
    assert five.describe() == (
        "0 of 5 blocks in the demonstration's cells, 0 placed; "
        "missing (0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0) and 1 more"
    )
    four = DemoScore(0.0, 0, 4, missing=((0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)))
    assert four.describe().endswith("missing (0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0)")
    both = DemoScore(0.0, 4, 3, "boom", extra=((5, 0, 0),), unsupported=1)
    assert both.describe() == (
        "3 of 3 blocks in the demonstration's cells, 4 placed; extra (5, 0, 0); 1 not standing; then: boom"
    )


def test_box_cell_reads_every_axis() -> None:
    world = WorldConfig()
    camera = Camera(world.camera)
    start, e = (0.1, -0.05, world.edge / 2), world.edge
    for cell in ((2, -3, 1), (-1, 4, 0), (0, 0, 3)):
        centre = tuple(s + c * e for s, c in zip(start, cell))
        assert box_cell(camera.box_of_block(centre, e), camera, start, e) == cell


def test_the_similarity_diagnostic_gives_partial_credit_below_full_credit() -> None:
    world = WorldConfig()
    camera = Camera(world.camera)
    e = world.edge
    shown_box = camera.box_of_block((0.0, 0.0, e / 2), e)
    off = camera.box_of_block((0.4 * e, 0.0, e / 2), e)  # same cell, box 0.4 of an edge away
    shown = DemoCells((((0, 0, 0),),), ((0, 0, 0),), (shown_box,))
    sim = box_similarity(off, shown_box, e)
    assert 0.0 < sim < 0.5
    assert compare_cells([((0, 0, 0), off, True)], shown, e, 0.5).score == pytest.approx(sim / 0.5)
    assert compare_cells([((0, 0, 0), off, True)], shown, e, 0.0).score == 1.0  # no floor: full credit
    assert compare_cells([((0, 0, 0), shown_box, True)], shown, e, 0.5).score == 1.0


def test_without_a_credit_floor_a_missing_block_still_lowers_the_similarity() -> None:
    d = compare_cells(_placed((0, 0, 0), (1, 0, 0)), ROW3, 0.05, 0.0)
    assert d.score == 2 / 3 and not d.reproduced


def test_nothing_shown_and_nothing_placed_is_reproduced() -> None:
    d = compare_cells([], DemoCells((), ()), 0.05, 0.5)
    assert d.reproduced and d.score == 1.0 and d.in_order


def test_the_run_uses_the_name_given_and_reports_errors_and_the_table() -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "tower", [(3,)], seed=10)
    tall = with_program(
        truth,
        "def tall(n, objects):\n    for _ in range(n + 1):\n        keep_at_head(obj=objects)\n        move_head('top')\n",
    )
    ok = run_on_demo(truth, "tower", tasks[0], demos[0], VerifyConfig())
    assert ok.reproduced and ok.error == "" and ok.placed == 3
    wrong = run_on_demo(tall, "tall", tasks[0], demos[0], VerifyConfig())  # the task says tower, run tall
    assert wrong.placed == 3 and "object set is empty" in wrong.error and not wrong.reproduced
    limited = run_on_demo(truth, "tower", tasks[0], demos[0], VerifyConfig(max_steps=5))
    assert "step limit of 5" in limited.error and not limited.reproduced
    away = with_program(
        truth,
        "def away(n, objects):\n    for _ in range(60):\n        move_head('left')\n    tower(n, objects)\n",
    )
    off = run_on_demo(away, "away", tasks[0], demos[0], VerifyConfig())
    assert off.unsupported == 3 and not off.reproduced  # off the table: nothing holds them up

"""The abstract model: validity (support, overlap, table), macro footprints, greedy sizes, caches."""

from __future__ import annotations

import dataclasses

import pytest

from spg.core.types import Direction, KeepAtHead, MakeConcept, MoveHead, Pose, ResetHead, StoreHead
from spg.plan import AbstractModel, DemoTargets, State
from spg.plan.abstract_model import ModelLimits
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

UP, RIGHT, LEFT = MoveHead(Direction.TOP), MoveHead(Direction.RIGHT), MoveHead(Direction.LEFT)


@pytest.fixture()
def stair(make_demo, library):
    demo = make_demo("staircase", 3, seed=0)
    lib, table = library("staircase")
    return demo, AbstractModel(DemoTargets.from_demo(demo), table)


def test_targets_read_off_keyframes(stair):
    demo, model = stair
    assert model.n_expected == 6
    assert model.cells.target_cells == ((0, 0, 0), (1, 0, 0), (1, 0, 1), (2, 0, 0), (2, 0, 1), (2, 0, 2))
    assert len(model.targets.obstacles) == len(demo.initial.objects) - 6


def test_cell_boxes_are_camera_projections(stair):
    _, model = stair
    cam = Camera(WorldConfig().camera)
    for cell in [(0, 0, 0), (3, -1, 2), (40, 30, 0)]:
        want = cam.box_of_block(model.cells.position_of(cell), model.edge)
        got = model.cell_box(cell)
        assert max(abs(a - b) for a, b in zip(want.as_tuple(), got.as_tuple())) < 1e-12


def test_keep_rewards_similarity_and_floating_is_invalid(stair):
    _, model = stair
    s0 = model.initial()
    first = model.keep(s0)
    assert first.reward == pytest.approx(1.0) and first.state.count == 1
    assert model.keep(first.state) is None  # overlaps the block just placed
    up = model.move(s0, UP)
    assert model.keep(up.state) is None  # floating: nothing below
    assert model.keep(model.move(first.state, UP).state) is not None  # supported by the first block


def test_reset_needs_a_stack_and_restores_the_head(stair):
    _, model = stair
    s0 = model.initial()
    assert model.reset(s0) is None
    s = model.store(s0).state
    s = model.move(s, RIGHT).state
    back = model.reset(s).state
    assert back.head == (0, 0, 0) and back.stack == ()


def test_table_blocks_and_table_edge_block_placements(make_demo, library):
    demo = make_demo("row", 3, seed=0)
    targets = DemoTargets.from_demo(demo)
    p = targets.obstacles[0]
    model = AbstractModel(targets, None)
    cell = model.cells.cell_of(p)
    assert model.keep(State((cell[0], cell[1], 0), (), frozenset(), 0)) is None
    far = model.cells.cell_of((WorldConfig().table_half_x + 0.1, 0.0, 0.025))
    assert not model.cells.statically_free((far[0], 0, 0))


def test_macro_footprints_and_head_restored(stair):
    _, model = stair
    out = model.make(model.initial(), "tower", 3)
    assert out.cells == ((0, 0, 0), (0, 0, 1), (0, 0, 2)) and out.state.head == (0, 0, 0)
    assert model.make(model.initial(), "inverted_row", 7) is None  # needs more blocks than the demo placed


def test_greedy_size_scores_matched_minus_mismatched(stair):
    _, model = stair
    s0 = model.initial()
    # staircase(3) demo: (0,0,0), (1,0,0), (1,0,1) ... -> row(2) matches two, row(3) would mismatch.
    assert model.choose_size(s0, "row")[0] == 2
    assert model.choose_size(s0, "tower")[0] == 1
    s = model.move(model.keep(s0).state, RIGHT).state
    assert model.choose_size(s, "tower")[0] == 2


def test_equal_footprints_share_one_state(stair, library):
    demo, _ = stair
    _, table = library("staircase")
    model = AbstractModel(DemoTargets.from_demo(demo), table, limits=ModelLimits(prune_macros=False))
    outs = model.macros(model.initial())
    size_one = [o for o in outs if len(o.cells) == 1]
    assert len({id(o.state) for o in size_one}) == 1 and len(size_one) >= 5


def test_replay_rejects_impossible_plans(stair):
    _, model = stair
    assert model.replay([UP, KeepAtHead()]) is None
    assert model.replay([KeepAtHead(), StoreHead(), RIGHT, ResetHead(), MakeConcept("tower", 1)]) is None
    ok = model.replay([MakeConcept("tower", 1), RIGHT, MakeConcept("tower", 2)])
    assert ok is not None and sum(o.reward for o in ok) == pytest.approx(3.0)


def test_off_lattice_boxes_still_match(make_demo, library):
    """Physics leaves blocks a few mm off the lattice: similarities drop a little, not to zero."""
    demo = make_demo("tower", 3, seed=2)
    frames = []
    for scene in demo.keyframes:
        objs = []
        for o in scene.objects:
            b = o.box
            dx, dd = 0.004 * ((o.id % 3) - 1), 0.002 * ((o.id % 2) * 2 - 1)
            box = dataclasses.replace(b, x1=b.x1 + dx, x2=b.x2 + dx, d=b.d + dd)
            objs.append(dataclasses.replace(o, box=box, pose=Pose(o.pose.position, o.pose.orientation)))
        frames.append(dataclasses.replace(scene, objects=tuple(objs)))
    jittered = dataclasses.replace(demo, keyframes=tuple(frames))
    model = AbstractModel(DemoTargets.from_demo(jittered), None)
    assert model.cells.target_cells == ((0, 0, 0), (0, 0, 1), (0, 0, 2))
    assert 0.5 < model.keep(model.initial()).reward < 1.0


def test_macros_that_cannot_fit_the_demo_are_not_offered(stair, library):
    demo, pruned = stair
    _, table = library("staircase")
    full = AbstractModel(DemoTargets.from_demo(demo), table, limits=ModelLimits(prune_macros=False))
    # a staircase stands in one vertical plane: rows and towers fit its cells, diagonals and columns do not
    assert {"row", "tower"} <= set(pruned.macro_names)
    assert {"diagonal_45", "column"} <= set(full.macro_names) - set(pruned.macro_names)

"""The PyBullet tabletop: falling blocks, occupied cells, rendering, boxes, cameras, assets."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from spg.core.types import BlockSpec, Direction, box_iou
from spg.world.assets import COLLISION_SHRINK, atlas_image, ensure_assets
from spg.world.config import SHAPES, WorldConfig
from spg.world.geometry import Camera
from spg.world.sim_builder import SimBuilder
from spg.world.tabletop import TabletopEnv, closeup_camera

E = WorldConfig().edge


def _loose(n: int, shapes=SHAPES, colors=("red", "green", "blue", "yellow")) -> list[BlockSpec]:
    """n blocks spread out on the table, cycling through shapes and colours."""
    return [
        BlockSpec(
            i, colors[i % len(colors)], shapes[i % len(shapes)], (-0.45 + 0.15 * i, -0.25, E / 2), 0.2 * i
        )
        for i in range(n)
    ]


def test_unsupported_placement_falls(env: TabletopEnv) -> None:
    """A block placed three levels up over nothing falls, is reported unsupported, and rests on the table."""
    env.reset(0, _loose(3))
    out = env.place(0, (0.3, 0.2, E / 2 + 3 * E))
    assert not out.supported and "fell" in out.reason
    assert abs(out.final[2] - E / 2) < 0.1 * E


def test_supported_stack_and_occupied_cell(env: TabletopEnv) -> None:
    """Blocks stacked on each other are supported; a target already taken is refused, nothing moves."""
    env.reset(0, _loose(4))
    assert env.place(0, (0.2, 0.2, E / 2)).supported
    assert env.place(1, (0.2, 0.2, 1.5 * E)).supported
    before = env.position(2)
    out = env.place(2, (0.2, 0.2, E / 2))
    assert not out.supported and "occupied" in out.reason
    assert env.position(2) == before
    assert env.placed == (0, 1, 2)


def test_observe_reports_actual_poses(env: TabletopEnv) -> None:
    """observe() gives every object in scene order, with the box of its actual pose."""
    blocks = _loose(5)
    scene = env.reset(3, blocks)
    assert scene.ids == tuple(b.id for b in blocks)
    cam = Camera(env.config.camera)
    for obj in scene.objects:
        assert obj.box == cam.box_of_block(obj.pose.position, E, obj.pose.orientation)
        assert abs(obj.pose.position[2] - E / 2) < 0.05 * E


def test_render_sizes_and_mask(env: TabletopEnv) -> None:
    """render() returns rgb/depth/mask of the asked size; the placed blocks' ids show in the mask."""
    env.reset(0, _loose(5))
    env.place(0, (0.0, 0.1, E / 2))
    env.place(1, (0.0, 0.1, 1.5 * E))
    rgb, depth, mask = env.render(160, 120)
    assert rgb.shape == (120, 160, 3) and rgb.dtype == np.uint8
    assert depth.shape == (120, 160) and depth.dtype == np.float32
    assert mask.shape == (120, 160)
    assert {0, 1} <= set(np.unique(mask).tolist())
    assert set(np.unique(mask).tolist()) <= {-1, 0, 1, 2, 3, 4}
    rgb2, _, _ = env.render()
    assert rgb2.shape == (env.config.camera.height, env.config.camera.width, 3)


def test_boxes_agree_with_mask_and_depth(env: TabletopEnv) -> None:
    """Each block's observed box roughly covers its mask pixels; the depth at its centre matches."""
    scene = env.reset(0, _loose(6))
    cfg = env.config.camera
    _, depth, mask = env.render(640, 480)
    for obj in scene.objects:
        ys, xs = np.nonzero(mask == obj.id)
        assert len(xs) > 20
        seen = (xs.min() / 640, ys.min() / 480, (xs.max() + 1) / 640, (ys.max() + 1) / 480)
        assert box_iou(obj.box.as_tuple(), seen) > 0.6, (obj.shape, obj.box, seen)
        cy, cx = int(np.median(ys)), int(np.median(xs))
        assert abs(float(depth[cy, cx]) - obj.box.d) < E
    assert cfg.width == 320


def test_closeup_camera_frames_its_centre() -> None:
    """closeup_camera looks at the given centre, closer than the default camera."""
    cfg = closeup_camera((0.1, 0.2, 0.05), 0.4, width=400, height=300)
    uv, d = Camera(cfg).project(np.array([[0.1, 0.2, 0.05]]))
    assert np.allclose(uv[0], [0.5, 0.5], atol=1e-6)
    assert (cfg.width, cfg.height) == (400, 300)
    assert d[0] < np.linalg.norm(np.subtract(WorldConfig().camera.eye, WorldConfig().camera.target))


def test_sim_builder_protocol(env: TabletopEnv) -> None:
    """SimBuilder: unplaced objects in scene order, one-edge head steps, callback after each placement."""
    env.reset(0, _loose(4))
    calls = []
    b = SimBuilder(env, (0.0, 0.2, E / 2), on_place=lambda i, out: calls.append((i, out.supported)))
    assert b.edge == E and b.start_head() == (0.0, 0.2, E / 2)
    assert b.move_head((0.0, 0.0, E / 2), Direction.FRONT) == pytest.approx((0.0, -E, E / 2))
    assert b.move_head((0.0, 0.0, E / 2), Direction.TOP) == pytest.approx((0.0, 0.0, 1.5 * E))
    b.place(2, b.start_head())
    assert [o.id for o in b.objects()] == [0, 1, 3]
    assert calls == [(2, True)]
    assert b.object_position(2) == pytest.approx(b.start_head(), abs=0.1 * E)


def test_block_types_share_collision_but_differ_in_looks(env: TabletopEnv) -> None:
    """cube, dice and lego collide as the same box; lego has 4 extra stud visuals; dice/cube textures differ."""
    env.reset(0, _loose(3))
    dims = {pb.getCollisionShapeData(env.body_of(i), -1, physicsClientId=env.client)[0][3] for i in range(3)}
    assert len(dims) == 1
    assert np.allclose(next(iter(dims)), (E * COLLISION_SHRINK, E * COLLISION_SHRINK, E))
    visuals = [len(pb.getVisualShapeData(env.body_of(i), physicsClientId=env.client)) for i in range(3)]
    assert visuals == [1, 1, 5]
    assert np.asarray(atlas_image(True)).mean() < np.asarray(atlas_image(False)).mean()


def test_assets_are_generated_deterministically(tmp_path) -> None:
    """Generating assets twice gives the same files (content-named) in the cache folder."""
    a, b = ensure_assets(tmp_path), ensure_assets(tmp_path)
    assert a == b and a.cube_mesh.is_file() and a.dice_texture.is_file()
    assert len(list(tmp_path.iterdir())) == 3


def test_errors(env: TabletopEnv) -> None:
    """Duplicate ids, unknown colours or shapes, and a closed environment give clear errors."""
    with pytest.raises(ValueError, match="unique"):
        env.reset(
            0, [BlockSpec(0, "red", "cube", (0, 0, E / 2)), BlockSpec(0, "red", "cube", (0.2, 0, E / 2))]
        )
    with pytest.raises(ValueError, match="colour"):
        env.reset(0, [BlockSpec(0, "nocolour", "cube", (0, 0, E / 2))])
    with pytest.raises(ValueError, match="shape"):
        env.reset(0, [BlockSpec(0, "red", "pyramid", (0, 0, E / 2))])
    other = TabletopEnv()
    other.close()
    other.close()
    with pytest.raises(RuntimeError, match="closed"):
        other.reset(0, [])


def test_a_window_render_holds_the_full_renders_pixels():
    with TabletopEnv(WorldConfig()) as env:
        env.reset(0, _loose(6) + [BlockSpec(6, "cyan", "lego", (-0.45, -0.25, 1.5 * E))])
        rgb, depth, mask = env.render()
        for window in ((0, 0, 40, 30), (101, 77, 137, 120), (290, 200, 320, 240), (40, 120, 200, 200)):
            c0, r0, c1, r1 = window
            rgb_w, depth_w, mask_w = env.render(window=window)
            assert rgb_w.shape == (r1 - r0, c1 - c0, 3)
            assert (rgb_w == rgb[r0:r1, c0:c1]).all()
            assert (mask_w == mask[r0:r1, c0:c1]).all()
            assert np.abs(depth_w - depth[r0:r1, c0:c1]).max() < 1e-4


def test_swapping_a_shape_changes_the_image_and_leaves_the_scene_as_it_was():
    with TabletopEnv(WorldConfig()) as env:
        before = env.reset(0, (BlockSpec(0, "red", "dice", (0.1, 0.0, E / 2)),))
        rgb, depth, mask = env.render()
        with env.shape_swapped(0, "lego"):
            rgb_l, depth_l, _ = env.render()
        assert (
            int(((rgb != rgb_l).any(axis=-1) | (np.abs(depth - depth_l) > 1e-4)).sum()) > 20
        )  # the studs, the pips
        after_rgb, after_depth, after_mask = env.render()
        assert (after_rgb == rgb).all() and (after_depth == depth).all() and (after_mask == mask).all()
        assert np.allclose(env.position(0), before.objects[0].pose.position, atol=1e-12)
        with pytest.raises(ValueError, match="unknown block shape 'ball'"):
            with env.shape_swapped(0, "ball"):
                pass

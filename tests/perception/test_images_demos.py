"""Images-only demonstrations: written without ground truth, validated, rebuilt by perception."""

from __future__ import annotations

import json
import math

import pytest

from spg.demos.generate import GenerationError, write_demo_set
from spg.demos.images_schema import load_images_demonstration, read_demonstration_file
from spg.demos.schema import DemoFileError, load_demonstration
from spg.ground.demonstration import ImagesDemonstration
from spg.perception.demos import head_start
from spg.world.config import WorldConfig


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """The same tower demonstration written twice: images-only and with the simulator's scenes."""
    root = tmp_path_factory.mktemp("images_demos")
    images = write_demo_set(
        "tower", None, None, [3], 1, 7, root / "img", observations="images", color="chocolate"
    )
    truth = write_demo_set("tower", None, None, [3], 1, 7, root / "gt", color="chocolate")
    return images[0], truth[0]


def test_images_only_file_holds_no_ground_truth(pair):
    path, _ = pair
    data = json.loads(path.read_text())
    assert data["observations"] == "images"
    assert set(data) >= {"instruction", "camera", "start_head_box", "keyframes", "edge"}
    assert "start_head" not in data
    assert all(set(k) == {"images"} for k in data["keyframes"])
    assert data["generator"]["placements"] == []
    assert "chocolate" in data["instruction"]
    demo = read_demonstration_file(path)
    assert isinstance(demo, ImagesDemonstration)
    assert demo.camera == WorldConfig().camera
    assert len(demo.images) == 4


def test_head_start_from_its_image_box(pair):
    path, truth_path = pair
    demo = load_images_demonstration(path)
    truth = load_demonstration(truth_path)
    got = head_start(demo.start_head_box, demo.camera, demo.edge)
    assert math.dist(got, truth.start_head) < 1e-4


def _rewrite(path, tmp_path, change):
    data = json.loads(path.read_text())
    change(data)
    out = tmp_path / "demo.json"
    out.write_text(json.dumps(data))
    for png in path.parent.glob("*.png"):
        (tmp_path / png.name).write_bytes(png.read_bytes())
    return out


def test_ground_truth_in_an_images_only_file_is_an_error(pair, tmp_path):
    path, _ = pair
    bad = _rewrite(path, tmp_path, lambda d: d["keyframes"][1].update(objects=[]))
    with pytest.raises(DemoFileError, match=r"keyframes\.1\.objects: not allowed in an images-only"):
        load_images_demonstration(bad)


def test_camera_field_errors_name_the_field(pair, tmp_path):
    path, _ = pair
    bad = _rewrite(path, tmp_path, lambda d: d["camera"].update(width=-3))
    with pytest.raises(DemoFileError, match=r"camera\.width: must be greater than 0"):
        load_images_demonstration(bad)
    missing = _rewrite(path, tmp_path, lambda d: d["camera"].pop("eye"))
    with pytest.raises(DemoFileError, match=r"camera\.eye: missing field"):
        load_images_demonstration(missing)


def test_missing_image_is_named(pair, tmp_path):
    path, _ = pair
    bad = _rewrite(path, tmp_path, lambda d: None)
    (tmp_path / "keyframe_02_depth.png").unlink()
    with pytest.raises(
        DemoFileError, match=r"keyframes\.2\.images\.depth: image file 'keyframe_02_depth.png' not found"
    ):
        load_images_demonstration(bad)


def test_scene_reader_refuses_images_only_files(pair):
    path, _ = pair
    with pytest.raises(DemoFileError, match="observations: an images-only demonstration"):
        load_demonstration(path)


def test_bad_generation_options(tmp_path):
    with pytest.raises(GenerationError, match="unknown colour 'mauve'"):
        write_demo_set("tower", None, None, [3], 1, 0, tmp_path, color="mauve")
    with pytest.raises(GenerationError, match="need rendered keyframes"):
        write_demo_set("tower", None, None, [3], 1, 0, tmp_path, observations="images", render=False)

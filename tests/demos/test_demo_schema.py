"""The demonstration file format: round trip, images, and clear errors on malformed files."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from spg.demos.schema import DemoFileError, load_demonstration, load_keyframe_images, save_demonstration


def _close(a, b, tol: float = 2e-6) -> bool:
    """Whether two demonstrations agree up to the file's rounding."""
    if (a.instruction, a.seed, a.images, len(a.keyframes)) != (
        b.instruction,
        b.seed,
        b.images,
        len(b.keyframes),
    ):
        return False
    for sa, sb in zip(a.keyframes, b.keyframes):
        for oa, ob in zip(sa.objects, sb.objects):
            if (oa.id, oa.color, oa.shape) != (ob.id, ob.color, ob.shape):
                return False
            if not np.allclose(oa.box.as_tuple(), ob.box.as_tuple(), atol=tol):
                return False
            if not np.allclose(
                oa.pose.position + oa.pose.orientation, ob.pose.position + ob.pose.orientation, atol=tol
            ):
                return False
    return np.allclose(a.start_head, b.start_head, atol=tol) and abs(a.edge - b.edge) < tol


def test_round_trip(rendered_demo, tmp_path: Path) -> None:
    """save -> load gives the same demonstration (to 1e-6); saving again gives the same bytes."""
    demo, folder = rendered_demo
    path = save_demonstration(demo, folder / "demo.json")
    back = load_demonstration(path)
    assert _close(demo, back)
    assert back.generator is not None and back.generator.call == demo.generator.call
    assert len(back.generator.placements) == len(demo.keyframes) - 1
    again = save_demonstration(back, tmp_path / "again.json")
    assert again.read_text() == path.read_text()
    assert not [p for p in folder.iterdir() if p.name.endswith(".tmp")]


def test_images_beside_the_json(rendered_demo) -> None:
    """One RGB and one 16-bit depth PNG per keyframe; depth in millimetres reads back as metres."""
    demo, folder = rendered_demo
    assert len(demo.images) == len(demo.keyframes)
    assert demo.images[0].rgb == "keyframe_00_rgb.png" and demo.images[0].depth == "keyframe_00_depth.png"
    rgb, depth = load_keyframe_images(folder / "demo.json", demo.images[-1])
    assert rgb.shape == (240, 320, 3) and rgb.dtype == np.uint8
    assert depth.shape == (240, 320) and 0.5 < float(np.median(depth)) < 5.0
    obj = demo.keyframes[-1].objects[0]
    u, v = (obj.box.x1 + obj.box.x2) / 2, (obj.box.y1 + obj.box.y2) / 2
    assert abs(float(depth[int(v * 240), int(u * 320)]) - obj.box.d) < 0.05


@pytest.fixture()
def good(rendered_demo, tmp_path: Path) -> dict:
    """The demonstration's JSON content, with its images copied beside a scratch file."""
    demo, folder = rendered_demo
    path = save_demonstration(demo, tmp_path / "src.json")
    for img in demo.images:
        for name in (img.rgb, img.depth):
            (tmp_path / name).write_bytes((folder / name).read_bytes())
    return json.loads(path.read_text())


def _write(tmp_path: Path, data) -> Path:
    """Write JSON (or raw text) to demo.json in tmp_path."""
    path = tmp_path / "demo.json"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def _error(path: Path) -> str:
    """The DemoFileError message of loading path."""
    with pytest.raises(DemoFileError) as info:
        load_demonstration(path)
    message = str(info.value)
    assert message.startswith(str(path) + ": ")
    return message


def test_missing_field(good: dict, tmp_path: Path) -> None:
    """A missing field is named."""
    del good["instruction"]
    assert _error(_write(tmp_path, good)).endswith("instruction: missing field")


def test_wrong_type(good: dict, tmp_path: Path) -> None:
    """A field of the wrong type is named, with what was expected."""
    good["edge"] = "five centimetres"
    assert "edge: expected a number" in _error(_write(tmp_path, good))
    good["edge"] = 0.05
    good["keyframes"][1]["objects"][0]["id"] = "3"
    assert "keyframes.1.objects.0.id: expected an integer" in _error(_write(tmp_path, good))


def test_bad_box_length(good: dict, tmp_path: Path) -> None:
    """A box with four numbers: the path to it and 'expected 5 numbers'."""
    good["keyframes"][2]["objects"][0]["box"] = [0.1, 0.2, 0.3, 0.4]
    assert _error(_write(tmp_path, good)).endswith("keyframes.2.objects.0.box: expected 5 numbers")
    good["keyframes"][2]["objects"][0]["box"] = [0.1, 0.2, 0.3, 0.4, "deep"]
    assert "keyframes.2.objects.0.box: expected 5 numbers" in _error(_write(tmp_path, good))


def test_not_json(tmp_path: Path) -> None:
    """Text that is not JSON, an empty file, a JSON list: one clear message each."""
    assert "not valid JSON" in _error(_write(tmp_path, "{ this is not json"))
    assert "not valid JSON" in _error(_write(tmp_path, ""))
    assert "expected a JSON object" in _error(_write(tmp_path, "[1, 2]"))


def test_missing_file_image_and_version(good: dict, tmp_path: Path) -> None:
    """A missing file, a missing image, an unknown format version."""
    assert "cannot read" in _error(tmp_path / "absent.json")
    (tmp_path / good["keyframes"][1]["images"]["rgb"]).unlink()
    assert "keyframes.1.images.rgb: image file" in _error(_write(tmp_path, good))
    good["format_version"] = 99
    assert "format_version: unsupported format version 99" in _error(_write(tmp_path, good))


def test_loaded_without_images(good: dict, tmp_path: Path) -> None:
    """Images are optional, but all or none; duplicate ids are refused."""
    for k in good["keyframes"]:
        k["images"] = None
    assert load_demonstration(_write(tmp_path, good)).images == ()
    good["keyframes"][0]["images"] = {"rgb": "a.png", "depth": "b.png"}
    assert "every keyframe" in _error(_write(tmp_path, good))
    good["keyframes"][0]["images"] = None
    objs = good["keyframes"][0]["objects"]
    objs[1]["id"] = objs[0]["id"]
    assert "keyframes.0.objects: object ids must be unique" in _error(_write(tmp_path, good))


def test_empty_keyframes_and_bad_edge(good: dict, tmp_path: Path) -> None:
    """No keyframes at all, or a non-positive edge."""
    good["edge"] = 0
    assert "edge: must be greater than 0" in _error(_write(tmp_path, good))
    good["edge"], good["keyframes"] = 0.05, []
    assert "keyframes: expected at least 1 item(s), got 0" in _error(_write(tmp_path, good))

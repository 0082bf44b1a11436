"""`spg demos record --observations images`: a hand-made demonstration written images-only."""

from __future__ import annotations

import json
import math
from pathlib import Path

from spg.demos.cells_file import parse_cells
from spg.demos.images_schema import load_images_demonstration, read_demonstration_file
from spg.demos.record import write_hand_demo
from spg.demos.schema import load_demonstration
from spg.ground.demonstration import ImagesDemonstration
from spg.perception.demos import head_start
from spg.world.config import WorldConfig
from tests.demos.test_demo_record_cli import spg

GROUND_TRUTH_KEYS = {"objects", "start_head", "pose", "poses", "box", "boxes", "placements"}


def _keys(value: object) -> set[str]:
    """Every key anywhere in a JSON value."""
    if isinstance(value, dict):
        return set(value) | {k for v in value.values() for k in _keys(v)}
    if isinstance(value, list):
        return {k for v in value for k in _keys(v)}
    return set()


def test_recorded_images_only_demo_holds_no_ground_truth_and_loads_as_images(tmp_path: Path) -> None:
    cells = tmp_path / "CELLS.json"
    cells.write_text(json.dumps([[0, 0, z] for z in range(2)]))
    out = tmp_path / "img"
    args = ("--instruction", "build a tower of size 2 using blue dice", "--cells", cells, "--seed", 3)
    r = spg("demos", "record", *args, "--observations", "images", "--out", out)
    assert r.returncode == 0, r.stdout + r.stderr
    data = json.loads((out / "demo.json").read_text())
    assert data["observations"] == "images"
    assert not _keys(data) & (GROUND_TRUTH_KEYS - {"placements"})
    assert all(set(k) == {"images"} for k in data["keyframes"])
    assert data["generator"]["placements"] == []
    demo = read_demonstration_file(out / "demo.json")
    assert isinstance(demo, ImagesDemonstration)
    assert len(demo.images) == 3 and demo.camera == WorldConfig().camera
    assert all((out / i.rgb).is_file() and (out / i.depth).is_file() for i in demo.images)
    # the same recording with the simulator's scenes: the head start seen in the image box matches it
    truth = write_hand_demo(
        "build a tower of size 2 using blue dice",
        parse_cells([[0, 0, z] for z in range(2)]),
        tmp_path / "gt",
        seed=3,
        render=False,
    )
    got = head_start(load_images_demonstration(out / "demo.json").start_head_box, demo.camera, demo.edge)
    assert math.dist(got, load_demonstration(truth).start_head) < 1e-4

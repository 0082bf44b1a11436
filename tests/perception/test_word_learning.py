"""New words in the normal flow: `spg learn` learns an unknown colour word first, then the concept."""

from __future__ import annotations

import json
import math

import pytest

from spg.core.types import BlockSpec
from spg.demos.generate import write_demo_set
from spg.demos.scene_file import scene_to_json
from spg.perception.grounding_train import CHECKPOINT_FILE, load_grounder, save_grounder
from spg.world.config import WorldConfig


@pytest.fixture
def chocolate(tmp_path, tiny_grounder):  # type: ignore[no-untyped-def]
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)
    demos = tmp_path / "choc"
    write_demo_set(
        "tower", None, None, [2, 3], 1, 11, demos, observations="images", color="chocolate", shape="dice"
    )
    return demos, tmp_path / "neural"


def test_spg_learn_learns_the_colour_word_then_the_concept(tmp_path, chocolate, spg) -> None:
    demos, neural = chocolate
    lib = tmp_path / "lib.json"
    args = ("--library", lib, "--neural-dir", neural, "--analytic")
    proc = spg("learn", demos, *args, check=True)
    assert "new colour word 'chocolate': learned first from 2" in proc.stdout
    assert "learned tower" in proc.stdout.replace("[bold]", "")
    assert "chocolate" in load_grounder(neural / CHECKPOINT_FILE).config.colors
    # the word is known now: learning again learns only the concept
    again = spg("learn", demos, *args, "--json", check=True)
    assert json.loads(again.stdout)["new_words"] == []
    # and the agent builds from chocolate blocks among red and blue ones, by what it sees
    e = WorldConfig().edge
    kinds = ["chocolate", "red", "blue"] * 3
    blocks = tuple(
        BlockSpec(i, c, "dice", (-0.15 + (i % 5) * 3 * e, -0.12 - (i // 5) * 3 * e, e / 2))
        for i, c in enumerate(kinds)
    )
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(scene_to_json(e, blocks)))
    out = tmp_path / "RESULT.json"
    spg(
        "do",
        "build a tower of size 3 using chocolate dice",
        "--library",
        lib,
        "--scene",
        scene,
        "--out",
        out,
        "--neural-dir",
        neural,
        "--perception",
        check=True,
    )
    data = json.loads(out.read_text())
    built = [
        o["color"]
        for p in data["placements"]
        for o in data["final_scene"]
        if math.dist(o["position"], p["target"]) < 0.01
    ]
    assert built == ["chocolate"] * 3


def test_an_unknown_shape_word_is_exit_2_naming_the_file(tmp_path, tiny_grounder, spg) -> None:
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)  # the tiny network knows only dice
    demos = tmp_path / "cubes"
    write_demo_set("tower", None, None, [2], 1, 3, demos, observations="images", color="red", shape="cube")
    proc = spg(
        "learn", demos, "--library", tmp_path / "lib.json", "--neural-dir", tmp_path / "neural", "--analytic"
    )
    assert proc.returncode == 2
    assert "demo.json: instruction: the shape word 'cube' is new" in proc.stderr
    assert "Traceback" not in proc.stderr

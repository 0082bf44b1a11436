"""New words in the normal flow: `spg learn` learns an unknown colour or shape word first, then the concept."""

from __future__ import annotations

import json
import math

import pytest
import torch

from spg.core.types import BlockSpec
from spg.demos.generate import write_demo_set
from spg.demos.scene_file import scene_to_json
from spg.perception.demos import perceive_frame
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Grounder
from spg.perception.grounding_train import CHECKPOINT_FILE, GroundingReport, load_grounder, save_grounder
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv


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


@pytest.fixture
def red_cubes(tmp_path, tiny_grounder):  # type: ignore[no-untyped-def]
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)  # the tiny network knows only dice
    demos = tmp_path / "cubes"
    write_demo_set("tower", None, None, [2, 3], 1, 3, demos, observations="images", color="red", shape="cube")
    return demos, tmp_path / "neural"


def _mean_p(grounder: Grounder, blocks: tuple[BlockSpec, ...], word: str) -> dict[tuple[str, str], float]:
    """Mean P(shape word) over each kind of block of one render of `blocks` (detected, grounded)."""
    world = WorldConfig()
    with TabletopEnv(world) as env:
        env.reset(seed=0, blocks=blocks)
        rgb, depth, _ = env.render()
    frame = perceive_frame(rgb, depth, world.camera, world.edge, grounder, DetectorConfig())
    k = grounder.config.shapes.index(word)
    out: dict[tuple[str, str], list[float]] = {}
    for d, p in zip(frame.detections, frame.shape_probs[:, k]):
        b = min(blocks, key=lambda b: math.dist(b.position, d.position))  # the test's own layout
        out.setdefault((b.color, b.shape), []).append(float(p))
    return {kind: sum(v) / len(v) for kind, v in out.items()}


def test_spg_learn_learns_the_shape_word_then_the_concept(tmp_path, red_cubes, spg) -> None:
    demos, neural = red_cubes
    lib = tmp_path / "lib.json"
    args = ("--library", lib, "--neural-dir", neural, "--analytic")
    proc = spg("learn", demos, *args, check=True)
    assert "new shape word 'cube': learned first from 2" in proc.stdout
    assert "learned tower" in proc.stdout.replace("[bold]", "")
    grounder = load_grounder(neural / CHECKPOINT_FILE)
    assert grounder.config.shapes == ("dice", "cube") and grounder.config.colors == ("red", "blue", "green")
    again = spg("learn", demos, *args, "--json", check=True)
    assert json.loads(again.stdout)["new_words"] == []
    # the word reads the shape, not only the demonstrations' colour: red cubes above red dice
    e = WorldConfig().edge
    kinds = [("red", "cube"), ("red", "dice")] * 3
    blocks = tuple(
        BlockSpec(i, c, s, (-0.15 + (i % 3) * 3 * e, -0.1 - (i // 3) * 3 * e, e / 2))
        for i, (c, s) in enumerate(kinds)
    )
    p = _mean_p(grounder, blocks, "cube")
    assert p[("red", "cube")] > p[("red", "dice")] + 0.05


def test_a_shape_word_the_network_cannot_tell_apart_is_exit_2_naming_the_file(
    tmp_path, red_cubes, spg
) -> None:
    demos, neural = red_cubes
    blind = load_grounder(neural / CHECKPOINT_FILE)
    with torch.no_grad():  # every crop lands on the die's embedding: no shape feature is left
        blind.shape_proj.weight.zero_()
        blind.shape_proj.bias.copy_(blind.shape_emb[0])
    save_grounder(blind, neural, GroundingReport(0, 0.0, float("nan"), float("nan")), CHECKPOINT_FILE)
    proc = spg("learn", demos, "--library", tmp_path / "lib.json", "--neural-dir", neural, "--analytic")
    assert proc.returncode == 2
    assert "demo.json: instruction: cannot learn the shape word 'cube'" in proc.stderr
    assert "do not tell 'cube' apart" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert load_grounder(neural / CHECKPOINT_FILE).config.shapes == ("dice",)  # nothing saved
    assert not (tmp_path / "lib.json").exists()

"""Noise on demonstrations: seeded box jitter, a dropped keyframe, one wrong placement."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.demos.generate import generate_demonstration
from spg.demos.noise import NoiseConfig, choose_wrong_placement, drop_keyframe, jitter_boxes
from spg.ground.alignment import placement_steps
from spg.ground.demonstration import TaskSpec

E = 0.05


@pytest.fixture(scope="module")
def clean(concepts, env):
    """A noise-free row(4) demonstration and the ids it placed."""
    demo = generate_demonstration(concepts, TaskSpec("row", (4,), "red", "lego"), 21, render=False, env=env)
    placed = []
    for a, b in zip(demo.keyframes, demo.keyframes[1:]):
        placed += [o.id for o in b.objects if math.dist(o.pose.position, a.by_id(o.id).pose.position) > E / 4]
    return demo, placed


def test_parse() -> None:
    """The noise option text."""
    assert NoiseConfig.parse("") == NoiseConfig()
    assert NoiseConfig.parse("jitter=0.1, drop,wrong") == NoiseConfig(0.1, True, True)
    assert NoiseConfig.parse("jitter").box_jitter == 0.05
    with pytest.raises(ValueError, match="unknown noise"):
        NoiseConfig.parse("shake")


def test_jitter_is_seeded_and_local(clean) -> None:
    """Same seed, same jitter; only placed blocks' boxes move, by about sigma of their size."""
    demo, placed = clean
    a = jitter_boxes(demo, 0.05, placed, np.random.default_rng(3))
    b = jitter_boxes(demo, 0.05, placed, np.random.default_rng(3))
    c = jitter_boxes(demo, 0.05, placed, np.random.default_rng(4))
    assert a == b and a != c
    assert a.keyframes[0] == demo.keyframes[0]
    last, orig = a.keyframes[-1], demo.keyframes[-1]
    for o in orig.objects:
        j = last.by_id(o.id)
        if o.id in placed:
            w = o.box.x2 - o.box.x1
            assert j.box != o.box and abs(j.box.x1 - o.box.x1) < 0.3 * w and abs(j.box.d - o.box.d) < 0.3 * E
            assert j.pose == o.pose
        else:
            assert j.box == o.box


def test_drop_keyframe(clean) -> None:
    """One intermediate keyframe goes; the alignment then sees one step with two placements."""
    demo, _ = clean
    dropped, k = drop_keyframe(demo, np.random.default_rng(0))
    assert 1 <= k <= len(demo.keyframes) - 2 and len(dropped.keyframes) == len(demo.keyframes) - 1
    assert dropped.keyframes[0] == demo.keyframes[0] and dropped.keyframes[-1] == demo.keyframes[-1]
    assert sorted(len(s) for s in placement_steps(dropped)) == [1, 1, 2]


def test_wrong_placement_in_simulation(concepts, env) -> None:
    """One block ends one cell off the row, physically settled; the noise is recorded."""
    noise = NoiseConfig(wrong_placement=True)
    demo = generate_demonstration(
        concepts, TaskSpec("row", (4,), "red", "cube"), 21, render=False, noise=noise, env=env
    )
    again = generate_demonstration(
        concepts, TaskSpec("row", (4,), "red", "cube"), 21, render=False, noise=noise, env=env
    )
    assert demo == again and "wrong_placement(step=" in demo.generator.noise
    s = demo.start_head
    cells = {
        (round((p[0] - s[0]) / E), round((p[1] - s[1]) / E), round((p[2] - s[2]) / E))
        for p in demo.generator.placements
    }
    expected = {(i, 0, 0) for i in range(4)}
    assert len(cells - expected) == 1 and len(expected - cells) == 1
    off = (cells - expected).pop()
    assert min(abs(off[0] - x) + abs(off[1]) for x in range(4)) == 1


def test_choose_wrong_placement() -> None:
    """Only blocks with nothing above move; a tower's top block goes onto the table beside it."""
    tower = [(0, 0, z) for z in range(4)]
    step, cell = choose_wrong_placement(tower, np.random.default_rng(0))
    assert step == 3 and cell[2] == 0 and abs(cell[0]) + abs(cell[1]) == 1
    stairs = [(0, 0, 0), (1, 0, 0), (1, 0, 1)]
    for seed in range(10):
        step, cell = choose_wrong_placement(stairs, np.random.default_rng(seed))
        assert cell not in stairs and (cell[2] == 0 or (cell[0], cell[1], cell[2] - 1) in stairs[:step])


def test_all_noise_recorded(concepts, env) -> None:
    """Jitter + drop + wrong: all three described in generator.noise, keyframes one fewer."""
    demo = generate_demonstration(
        concepts,
        TaskSpec("staircase", (3,), "cyan", "dice"),
        4,
        render=False,
        noise=NoiseConfig(0.05, True, True),
        env=env,
    )
    note = demo.generator.noise
    assert "box_jitter(sigma=0.05)" in note and "drop_keyframe(index=" in note and "wrong_placement" in note
    assert len(demo.keyframes) == 6

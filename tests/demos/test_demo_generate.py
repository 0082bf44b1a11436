"""Physically simulated demonstrations: scenes, keyframes, renaming, user programs, errors."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from spg.demos.generate import (
    LEARNING_SEED_LIMIT,
    GenerationError,
    derive_seed,
    generate_demonstration,
    program_closure,
    write_demo_set,
)
from spg.demos.schema import load_demonstration
from spg.ground.alignment import placement_steps
from spg.ground.demonstration import TaskSpec

E = 0.05


def test_tower_demo_keyframes(concepts, env) -> None:
    """tower(3): S0 + 3 settled keyframes, one red cube more on the tower in each, distractors of other colours."""
    demo = generate_demonstration(
        concepts, TaskSpec("tower", (3,), "red", "cube"), 1, n_distractors=5, render=False, env=env
    )
    assert len(demo.keyframes) == 4 and demo.images == ()
    assert "tower" in demo.instruction
    steps = placement_steps(demo)
    assert [len(s) for s in steps] == [1, 1, 1]
    final = demo.keyframes[-1]
    placed = [final.by_id(i) for i in _moved_ids(demo)]
    assert all((o.color, o.shape) == ("red", "cube") for o in placed)
    for k, o in enumerate(placed):
        target = (demo.start_head[0], demo.start_head[1], demo.start_head[2] + k * E)
        assert math.dist(o.pose.position, target) < 0.1 * E
    kinds = [(o.color, o.shape) for o in final.objects]
    assert kinds.count(("red", "cube")) >= 3
    assert sum(1 for o in final.objects if o.color != "red") == 5
    assert demo.start_head_box.area > 0 and demo.generator is not None
    assert demo.generator.call == "tower(3, filter('red', 'cube'))"
    assert "def tower" in demo.generator.program_source and "def row" not in demo.generator.program_source


def _moved_ids(demo) -> list[int]:
    """Ids of the blocks placed, in placement order (read off consecutive keyframes)."""
    out = []
    for a, b in zip(demo.keyframes, demo.keyframes[1:]):
        out += [o.id for o in b.objects if math.dist(o.pose.position, a.by_id(o.id).pose.position) > E / 4]
    return out


def test_reproducible_and_seeded(concepts, env) -> None:
    """The same seed gives the same demonstration; another seed another scene."""
    task = TaskSpec("row", (3,), "blue", "lego")
    a = generate_demonstration(concepts, task, 5, render=False, env=env)
    b = generate_demonstration(concepts, task, 5, render=False, env=env)
    c = generate_demonstration(concepts, task, 6, render=False, env=env)
    assert a == b
    assert a.initial != c.initial


def test_object_order_is_shuffled(concepts, env) -> None:
    """The structure's blocks are not simply the first ids of the scene."""
    demo = generate_demonstration(
        concepts, TaskSpec("row", (4,), "yellow", "dice"), 3, n_distractors=8, render=False, env=env
    )
    ids = [o.id for o in demo.initial.objects if (o.color, o.shape) == ("yellow", "dice")]
    assert ids != list(range(len(ids)))


def test_renamed_instruction(concepts, env) -> None:
    """instruction_name renames the concept in the instruction (Dataset II), the program stays."""
    demo = generate_demonstration(
        concepts, TaskSpec("tower", (2,), "white", "cube"), 2, render=False, instruction_name="rewot", env=env
    )
    assert "rewot" in demo.instruction and "tower" not in demo.instruction
    assert demo.generator.call.startswith("tower(")


USER_PROGRAM = """
def twin_towers(height, objects):
    tower(height, objects)
    move_head('right')
    tower(height, objects)


def floating(n, objects):
    move_head('top')
    keep_at_head(obj=objects)
"""


def test_write_demo_set_with_user_program(tmp_path: Path) -> None:
    """A user program calling a paper concept: folders <name>_<size>_<k>, loadable files, images."""
    paths = write_demo_set(
        "twin_towers", USER_PROGRAM, "gemini", [2], 2, 9, tmp_path, render=True, n_distractors=3
    )
    assert [p.parent.name for p in paths] == ["gemini_2_0", "gemini_2_1"]
    demo = load_demonstration(paths[0])
    assert "gemini" in demo.instruction and len(demo.keyframes) == 5
    assert (paths[0].parent / "keyframe_04_rgb.png").is_file()
    assert "def twin_towers" in demo.generator.program_source and "def tower" in demo.generator.program_source
    again = write_demo_set(
        "twin_towers", USER_PROGRAM, "gemini", [2], 1, 9, tmp_path, render=False, n_distractors=3
    )
    assert load_demonstration(again[0]).keyframes == demo.keyframes
    assert not list(paths[0].parent.glob("*.png"))


def test_generation_errors(concepts, env, tmp_path: Path) -> None:
    """Unknown concepts, floating structures and wrong size counts are clear errors."""
    with pytest.raises(GenerationError, match="unknown concept 'nope'.*defines: floating, twin_towers"):
        write_demo_set("nope", USER_PROGRAM, None, [2], 1, 0, tmp_path)
    with pytest.raises(GenerationError, match="standing structure"):
        write_demo_set("floating", USER_PROGRAM, None, [1], 1, 0, tmp_path, render=False)
    with pytest.raises(GenerationError, match="size argument"):
        write_demo_set("tower", None, None, [(2, 3)], 1, 0, tmp_path, render=False)
    with pytest.raises(GenerationError, match="places no block"):
        generate_demonstration(concepts, TaskSpec("boundary", (1,), "red", "cube"), 0, render=False, env=env)


def test_helpers(concepts) -> None:
    """Seeds differ per size and index; closures list callees first."""
    assert (
        derive_seed(0, "tower", (3,), 0)
        != derive_seed(0, "tower", (3,), 1)
        != derive_seed(0, "tower", (4,), 0)
    )
    src = program_closure(concepts, "arch_bridge")
    assert src.index("def tower") < src.index("def staircase") < src.index("def arch_bridge")
    seeds = [derive_seed(s, "x", (n,), k) for s in range(3) for n in (3, 5) for k in range(3)]
    assert seeds == [derive_seed(s, "x", (n,), k) for s in range(3) for n in (3, 5) for k in range(3)]
    assert all(0 <= s < LEARNING_SEED_LIMIT for s in seeds) and len(set(seeds)) == len(seeds)

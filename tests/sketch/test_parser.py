"""Sketch parser: paper phrasings, number words, unseen names, round trips, error messages."""

from __future__ import annotations

import numpy as np
import pytest

from spg.concepts import COMPLEX_CONCEPTS, CURRICULUM, SIMPLE_CONCEPTS, reversed_name
from spg.ground.demonstration import TaskSpec
from spg.sketch import Sketch, SketchError, instruction_for, parse_instruction
from spg.sketch.parser import is_reserved, normalise_text, parse_tree
from spg.sketch.words import NUMBER_WORDS

S = Sketch

# (instruction, expected sketch): the paper's phrasings and close variants.
TABLE: list[tuple[str, Sketch]] = [
    # paper, Sketch prompt / Q4 / appendices
    ("Construct a tower of height 3 with yellow cubes", S("tower", (3,), "yellow", "cube")),
    ("Construct a staircase of 4 steps using cyan legos", S("staircase", (4,), "cyan", "lego")),
    ("construct a staircase of height 3 using red blocks", S("staircase", (3,), "red", "any")),
    ("Construct a staircase of magenta die having 3 steps", S("staircase", (3,), "magenta", "dice")),
    ("construct a tower using chocolate blocks of size 4", S("tower", (4,), "chocolate", "any")),
    ("Construct a tower of height 4 using chocolate cubes", S("tower", (4,), "chocolate", "cube")),
    ("Construct a tower of size 3 using red cubes", S("tower", (3,), "red", "cube")),
    ("Construct a row of size 5 using blue legos", S("row", (5,), "blue", "lego")),
    ("Construct a column of size 6 using green die", S("column", (6,), "green", "dice")),
    ("Construct a row of green legos of length 3", S("row", (3,), "green", "lego")),
    ("Construct a tower of size 6.", S("tower", (6,), "any", "any")),
    # the brief's examples
    ("construct a tower with red blocks of height five", S("tower", (5,), "red", "any")),
    ("Build a staircase of size 4 using cyan lego", S("staircase", (4,), "cyan", "lego")),
    ("make a rewot of 3 green dice", S("rewot", (3,), "green", "dice")),
    (
        "Could you please construct a pyramid of height 3 out of the yellow cubes?",
        S("pyramid", (3,), "yellow", "cube"),
    ),
    # concept names
    (
        "build an inverted staircase of size 4 with white cubes",
        S("inverted_staircase", (4,), "white", "cube"),
    ),
    (
        "build an inverted-staircase of size 4 with white cubes",
        S("inverted_staircase", (4,), "white", "cube"),
    ),
    ("make a diagonal 45 of size 3 using red cubes", S("diagonal_45", (3,), "red", "cube")),
    ("make a 45 degree diagonal of size 3 using red cubes", S("diagonal_45", (3,), "red", "cube")),
    ("make a 135-degree diagonal of size 3 using red cubes", S("diagonal_135", (3,), "red", "cube")),
    ("make a diagonal at 225 degrees of size 3 using red cubes", S("diagonal_225", (3,), "red", "cube")),
    ("make a 315° diagonal of size 3 using red cubes", S("diagonal_315", (3,), "red", "cube")),
    ("build an arch bridge of size 3 using gray dice", S("arch_bridge", (3,), "gray", "dice")),
    ("build an X of size 3 using purple cubes", S("x", (3,), "purple", "cube")),
    ("build an x shape of size 3 using purple cubes", S("x", (3,), "purple", "cube")),
    ("build an x-shaped structure of size 3 using purple cubes", S("x", (3,), "purple", "cube")),
    ("build a cross of size 3 using purple cubes", S("x", (3,), "purple", "cube")),
    ("build a boundary of size 5 with orange objects", S("boundary", (5,), "orange", "any")),
    ("build an inverted column of height 4 out of blue legos", S("inverted_column", (4,), "blue", "lego")),
    ("make a wor of size 4 using red cubes", S("wor", (4,), "red", "cube")),
    ("build a ridaecnats_detrevni of size 3 using red cubes", S("ridaecnats_detrevni", (3,), "red", "cube")),
    ("build a 54_lanogaid of size 3 using red cubes", S("54_lanogaid", (3,), "red", "cube")),
    ("build a zigzag of size 7 using red cubes", S("zigzag", (7,), "red", "cube")),
    ("build a spiral ramp of size 7 using red cubes", S("spiral_ramp", (7,), "red", "cube")),
    # sizes
    ("build a tower 6 blocks tall using red cubes", S("tower", (6,), "red", "cube")),
    ("build a tower that is six blocks tall with blue dice", S("tower", (6,), "blue", "dice")),
    ("build a tower 6 dice tall", S("tower", (6,), "any", "dice")),
    ("build a staircase with 3 steps using red cubes", S("staircase", (3,), "red", "cube")),
    ("build a staircase with a height of twelve using red cubes", S("staircase", (12,), "red", "cube")),
    ("build a pyramid whose base is 5 using red cubes", S("pyramid", (5,), "red", "cube")),
    ("build a five level pyramid with red cubes", S("pyramid", (5,), "red", "cube")),
    ("build a 3-step staircase with red cubes", S("staircase", (3,), "red", "cube")),
    ("build a size 4 staircase with red cubes", S("staircase", (4,), "red", "cube")),
    ("build a 3 by 4 wall of red blocks", S("wall", (3, 4), "red", "any")),
    ("build a wall of size 3 by 4 using red blocks", S("wall", (3, 4), "red", "any")),
    ("build a wall of width 3 and height 4 using red blocks", S("wall", (3, 4), "red", "any")),
    ("build a wall 3 wide and 4 tall using red blocks", S("wall", (3, 4), "red", "any")),
    ("build a 3×4 wall using red blocks", S("wall", (3, 4), "red", "any")),
    ("make a rewot of twenty green dice", S("rewot", (20,), "green", "dice")),
    ("make a tower of height 3 using 3 red cubes", S("tower", (3,), "red", "cube")),
    # object filters
    ("build a tower of size 3", S("tower", (3,), "any", "any")),
    ("build a tower of size 3 using cubes", S("tower", (3,), "any", "cube")),
    ("build a tower of size 3 using the lego blocks", S("tower", (3,), "any", "lego")),
    ("build a tower of size 3 using red coloured cubes", S("tower", (3,), "red", "cube")),
    ("build a tower of size 3 using cubes of red colour", S("tower", (3,), "red", "cube")),
    ("build a tower of size 3 using grey cubes", S("tower", (3,), "gray", "cube")),
    ("build a tower of size 3 using teal cubes", S("tower", (3,), "teal", "cube")),
    ("build a tower of size 3 using light blue cubes", S("tower", (3,), "light_blue", "cube")),
    ("build a red tower of size 3", S("tower", (3,), "red", "any")),
    ("build a chocolate cube tower of size 3", S("tower", (3,), "chocolate", "cube")),
    ("make a 4 level pyramid made out of magenta dices", S("pyramid", (4,), "magenta", "dice")),
    # politeness and punctuation
    ("Please, build me a tower of height 4 with red cubes!", S("tower", (4,), "red", "cube")),
    (
        "Can you make a tower of size 2 using white cubes on the table please?",
        S("tower", (2,), "white", "cube"),
    ),
    ("I'd like you to put together a pyramid of size 4 using red cubes.", S("pyramid", (4,), "red", "cube")),
    ("tower of size 3 with red cubes", S("tower", (3,), "red", "cube")),
]


@pytest.mark.parametrize("text,expected", TABLE, ids=[t for t, _ in TABLE])
def test_table(text: str, expected: Sketch) -> None:
    assert parse_instruction(text) == expected


@pytest.mark.parametrize("text", [t for t, _ in TABLE])
def test_table_is_unambiguous(text: str) -> None:
    tree = parse_tree(text, ambiguity="explicit")
    assert not [t for t in tree.iter_subtrees() if t.data == "_ambig"]


def test_call_text_and_task() -> None:
    sk = parse_instruction("Construct a staircase of 4 steps using cyan legos")
    assert sk.call_text() == "staircase(4, filter('cyan', 'lego'))"
    assert sk.call_text("esacriats") == "esacriats(4, filter('cyan', 'lego'))"
    assert sk.to_task() == TaskSpec("staircase", (4,), "cyan", "lego")
    assert parse_instruction("build a 3 by 4 wall").call_text() == "wall(3, 4, filter('any', 'any'))"


@pytest.mark.parametrize("n", range(1, 21))
def test_number_words(n: int) -> None:
    word = NUMBER_WORDS[n]
    assert parse_instruction(f"build a tower of height {word} with red cubes").sizes == (n,)
    assert parse_instruction(f"make a rewot of {word} green dice").sizes == (n,)
    assert parse_instruction(f"build a tower of height {n} with red cubes").sizes == (n,)


@pytest.mark.parametrize(
    "text,fragment",
    [
        ("build a tower of red cubes", 'no size found in "build a tower of red cubes"'),
        ("", "empty instruction"),
        ("   ", "empty instruction"),
        (
            "build a tower of height using red cubes",
            'unexpected "using" after "tower of height"; expected a number',
        ),
        (
            "build a tower of size 3 using red spheres",
            'ends after "using red spheres"; expected a shape word',
        ),
        ("build a of size 3 with red cubes", 'no concept name after "build a" (found "of")'),
        ("construct of size 3 with red cubes", 'no concept name after "construct" (found "of")'),
        ("build a tower of size 3 using red cubes with blue dice", "two different object filters"),
        ("build a tower of size 0 using red cubes", "sizes must be at least 1"),
        ("build a tower of size 3 # red", 'unexpected character "#"'),
        ("build a tower of size 3 to the right of the blue block", 'unexpected "to"'),
        (
            "build a tower of size 3 using red cubes and blue dice",
            'after "red cubes and"; expected a number or a phrase starting with "of"/"with"',
        ),
    ],
)
def test_errors(text: str, fragment: str) -> None:
    with pytest.raises(SketchError) as info:
        parse_instruction(text)
    message = str(info.value)
    assert fragment in message
    assert "\n" not in message


def test_error_is_value_error() -> None:
    with pytest.raises(ValueError):
        parse_instruction("build a tower of red cubes")


def test_keywords_spare_concept_names() -> None:
    parts = {w for c in CURRICULUM for w in c.split("_")} | {reversed_name(c) for c in CURRICULUM}
    assert not [w for w in parts if is_reserved(w)]
    assert all(is_reserved(w) for w in ("of", "height", "blocks", "lego", "seven", "tall", "build"))


def test_normalise_text() -> None:
    assert normalise_text("  Let's build a 45°-Diagonal ") == "lets build a 45 degree  diagonal"


def _task_grid() -> list[TaskSpec]:
    """All 15 concepts and their reversed names, several sizes and filters."""
    tasks = []
    for c in SIMPLE_CONCEPTS + COMPLEX_CONCEPTS:
        for name in (c, reversed_name(c)):
            for i, sizes in enumerate([(1,), (3,), (5,), (10,), (27,), (3, 4)]):
                color = ("red", "chocolate", "any", "cyan", "magenta")[i % 5]
                shape = ("cube", "dice", "lego", "any")[i % 4]
                tasks.append(TaskSpec(name, sizes, color, shape))
    return tasks


@pytest.mark.parametrize("seed", range(3))
def test_round_trip(seed: int) -> None:
    rng = np.random.default_rng(seed)
    failures = []
    for task in _task_grid():
        for _ in range(1):
            text = instruction_for(task, rng)
            try:
                got = parse_instruction(text).to_task()
            except SketchError as err:
                got = err  # type: ignore[assignment]
            if got != task:
                failures.append(f"{text!r}: {got} != {task}")
    assert not failures, "\n".join(failures[:10])


def test_round_trip_without_rng() -> None:
    task = TaskSpec("esacriats_detrevni", (4,), "cyan", "lego")
    assert parse_instruction(instruction_for(task)).to_task() == task


def test_phrasings_vary_and_are_unambiguous() -> None:
    rng = np.random.default_rng(7)
    task = TaskSpec("diagonal_45", (4,), "cyan", "lego")
    texts = {instruction_for(task, rng) for _ in range(100)}
    assert len(texts) > 40
    assert any(w in t for t in texts for w in ("four",))
    for text in texts:
        tree = parse_tree(text, ambiguity="explicit")
        assert not [t for t in tree.iter_subtrees() if t.data == "_ambig"], text


@pytest.mark.parametrize(
    "task",
    [
        TaskSpec("Tower", (3,), "red", "cube"),
        TaskSpec("size", (3,), "red", "cube"),
        TaskSpec("tower", (3,), "red", "sphere"),
        TaskSpec("tower", (0,), "red", "cube"),
        TaskSpec("tower", (3,), "dark red", "cube"),
        TaskSpec("cross", (3,), "red", "cube"),
        TaskSpec("tower", (3,), "grey", "cube"),
    ],
)
def test_unphrasable_tasks_are_refused(task: TaskSpec) -> None:
    with pytest.raises(ValueError):
        instruction_for(task)

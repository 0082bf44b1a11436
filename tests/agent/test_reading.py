"""Reading instructions: build part, typed constraints, canonical English; errors name the words."""

import pytest

from spg.agent.constraints import (
    AdjacentDiffer,
    Alternating,
    CountOf,
    Kind,
    NeighbourImplies,
    NoneOf,
    NotNear,
    Only,
    Rest,
    SameAsNeighbour,
    SameSizeAs,
    Total,
)
from spg.agent.reading import InstructionError, read_instruction
from tests.agent.conftest import PAPER_EXAMPLES


def test_paper_lambda1():
    r = read_instruction(PAPER_EXAMPLES[0])
    assert (r.concept, r.sketch.sizes) == ("staircase", (5,))
    assert r.constraints == (SameAsNeighbour("color", "left", True), SameAsNeighbour("color", "top", False))
    assert r.understood() == (
        "Build a staircase of size 5 using any blocks, such that every block has the same color as the "
        "block to its left; no block has the same color as the block on top of it."
    )


def test_paper_lambda2_die_is_the_singular_of_dice():
    r = read_instruction(PAPER_EXAMPLES[1])
    assert (r.concept, r.sketch.sizes, r.sketch.color, r.sketch.shape) == ("tower", (), "green", "dice")
    assert r.constraints == (SameSizeAs("tower", Kind("white", "dice")),)
    assert r.concepts_needed == ("tower",)


def test_paper_lambda3():
    r = read_instruction(PAPER_EXAMPLES[2])
    assert r.concept == "tower" and r.sketch.sizes == ()
    assert r.constraints == (Total(6), Alternating("color", (Kind("blue"), Kind("red"))))


@pytest.mark.parametrize(
    "text, expected",
    [
        (
            "build a row of size 4 such that every block on top of a red block is blue",
            NeighbourImplies("top", Kind("red"), Kind("blue")),
        ),
        (
            "build a wall. no green block is next to a blue or yellow block",
            NotNear(Kind("green"), (Kind("blue"), Kind("yellow"))),
        ),
        ("build a row of size 3 where no red cube is adjacent to any green cubes", None),
        ("make a row of 4 blocks with alternating colors", Alternating("color")),
        ("build a row of size 3 such that adjacent blocks have different shapes", AdjacentDiffer("shape")),
        (
            "make a tower of height 5 where no two neighbouring blocks have the same color",
            AdjacentDiffer("color"),
        ),
        ("make a tower of size 4 such that each block has the same shape as the block below it", None),
        ("build a tower of size 4 using only lego", Only(Kind(None, "lego"))),
        ("build a tower of size 4. Use no dice.", NoneOf(Kind(None, "dice"))),
        ("build a row of size 5 where at least 2 blocks are red", CountOf("at least", 2, Kind("red"))),
        (
            "build a row of size 5 where at most one block is a cube",
            CountOf("at most", 1, Kind(None, "cube")),
        ),
        (
            "build a row as long as the row of red cubes using green blocks",
            SameSizeAs("row", Kind("red", "cube")),
        ),
        ("build a column that is as long as the existing column of blue lego", None),
        ("build a tower with a total of 5 blocks", Total(5)),
        ("build a row of size 4 so that each block has a different colour from the block to its right", None),
        ("build a row of size 4 such that all blocks have the same color as the block behind them", None),
    ],
)
def test_families(text, expected):
    if "wall" in text:
        with pytest.raises(InstructionError, match="no size"):
            read_instruction(text)
        return
    r = read_instruction(text)
    assert r.constraints, text
    if expected is not None:
        assert expected in r.constraints, r.constraints


def test_directions_read_as_world_directions():
    d = [
        read_instruction(f"build a row of size 3 such that all blocks have the same color as the block {w}")
        .constraints[0]
        .direction
        for w in (
            "to their left",
            "to their right",
            "on top of them",
            "below them",
            "in front of them",
            "behind them",
        )
    ]
    assert d == ["left", "right", "top", "below", "front", "back"]


def test_the_rest_takes_the_counts_before_it():
    r = read_instruction("Build a row of size 5 with exactly 2 blue blocks and the rest red.")
    assert r.constraints == (CountOf("exactly", 2, Kind("blue")), Rest(Kind("red"), (Kind("blue"),)))
    assert "every block that is not a blue block is a red block" in r.understood()


def test_unknown_colour_word_is_named():
    with pytest.raises(InstructionError, match='unknown colour word "teal"'):
        read_instruction("build a tower of size 3 such that exactly 2 blocks are teal")
    with pytest.raises(InstructionError, match='unknown colour word "teal"'):
        read_instruction("build a tower of size 3 using teal blocks")


def test_words_not_understood_are_named():
    with pytest.raises(InstructionError, match='did not understand "must be frobnicated"'):
        read_instruction("build a tower of size 3. Blocks must be frobnicated.")
    with pytest.raises(InstructionError, match='did not understand "wobbly"'):
        read_instruction("build a tower of size 3 wobbly please now")
    with pytest.raises(InstructionError, match="the rest"):
        read_instruction("build a tower of size 3 and the rest red")

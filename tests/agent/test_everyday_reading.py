"""Everyday phrasings read by the fast reader (spg.agent.plain_english): a few of each kind the
issue names, their typed reading, and refusals that name the words with a suggestion."""

import time

import pytest

from spg.agent.constraints import (
    AllDifferent,
    AllSame,
    Alternating,
    BaseWidth,
    CountOf,
    Kind,
    Near,
    NotNear,
    Only,
    Position,
    Total,
)
from spg.agent.reading import InstructionError, read_instruction


@pytest.mark.parametrize(
    "text, concept, sizes, colour, shape, constraints",
    [
        ("pile up five yellow dice", "tower", (), "yellow", "dice", (Total(5),)),
        ("line up 4 purple cubes", "row", (), "purple", "cube", (Total(4),)),
        ("put three blocks on top of one another", "tower", (), "any", "any", (Total(3),)),
        ("build a tower 3 high", "tower", (3,), "any", "any", ()),
        ("make a 4-step staircase out of red lego", "staircase", (4,), "red", "lego", ()),
        ("build a staircase with 5 steps in green", "staircase", (5,), "green", "any", ()),
        ("build a pyramid whose base is 7 blocks wide", "pyramid", (), "any", "any", (BaseWidth(7),)),
        ("could you build a tower of size 3 using red cubes?", "tower", (3,), "red", "cube", ()),
        (
            "I'd like a row of size 4, only orange ones please",
            "row",
            (4,),
            "any",
            "any",
            (Only(Kind("orange")),),
        ),
        (
            "Build a tower of size 4. Use only white blocks.",
            "tower",
            (4,),
            "any",
            "any",
            (Only(Kind("white")),),
        ),
        ("build a tower of size 4, lego only", "tower", (4,), "any", "any", (Only(Kind(None, "lego")),)),
        (
            "build a tower of size 4 where the bottom block is white and the top one is red",
            "tower",
            (4,),
            "any",
            "any",
            (Position("bottom", Kind("white")), Position("top", Kind("red"))),
        ),
        (
            "build a row of size 3 that starts with a green block",
            "row",
            (3,),
            "any",
            "any",
            (Position("first", Kind("green")),),
        ),
        (
            "build a tower of size 3, the middle block yellow",
            "tower",
            (3,),
            "any",
            "any",
            (Position("middle", Kind("yellow")),),
        ),
        ("build a row of size 4 all the same colour", "row", (4,), "any", "any", (AllSame("color"),)),
        (
            "build a row of size 4, every block a different colour",
            "row",
            (4,),
            "any",
            "any",
            (AllDifferent("color"),),
        ),
        (
            "build a row of two green and three red blocks",
            "row",
            (),
            "any",
            "any",
            (CountOf("exactly", 2, Kind("green")), CountOf("exactly", 3, Kind("red")), Total(5)),
        ),
        (
            "build a tower of size 6 with red and blue in turns",
            "tower",
            (6,),
            "any",
            "any",
            (Alternating("color", (Kind("red"), Kind("blue"))),),
        ),
        (
            "build a row of size 5. Blue blocks never touch.",
            "row",
            (5,),
            "any",
            "any",
            (NotNear(Kind("blue"), (Kind("blue"),)),),
        ),
        (
            "build a row of size 3 where every green block is next to a blue one",
            "row",
            (3,),
            "any",
            "any",
            (Near(Kind("green"), (Kind("blue"),)),),
        ),
    ],
)
def test_everyday_phrasings(text, concept, sizes, colour, shape, constraints):
    r = read_instruction(text)
    assert (r.concept, r.sketch.sizes, r.sketch.color, r.sketch.shape) == (concept, sizes, colour, shape)
    assert r.constraints == constraints


def test_adjectives_around_a_known_concept_are_ignored_and_said():
    r = read_instruction("build a nice tower of size 3 using red cubes")
    assert r.concept == "tower" and r.ignored == ("nice",)
    assert r.understood() == 'Build a tower of size 3 using red cubes (ignored: "nice").'


def test_a_new_concept_only_when_none_is_known_and_its_words_are_kept():
    r = read_instruction("build a rewot of size 3 using red cubes")
    assert r.concept == "rewot" and r.name_words == ("rewot",)
    assert read_instruction("build a zigzag wall of size 3").concept == "zigzag_wall"
    assert read_instruction("build a zigzag of size 3", known_concepts=("zigzag",)).name_words == ()


def test_misspellings_get_a_suggestion_in_one_line():
    with pytest.raises(InstructionError) as err:
        read_instruction("build a towr of size 4 using green cubes", allow_new=False)
    msg = str(err.value)
    assert "\n" not in msg and '"towr"' in msg
    assert msg.endswith('did you mean "tower": a tower of size 4 using green cubes?')
    with pytest.raises(InstructionError, match='unknown colour word "gren".*did you mean "green"'):
        read_instruction("build a tower of size 3 using gren lego")
    # with demonstrations given, the close word may be a new concept's name
    assert read_instruction("build a towr of size 4", allow_new=True).concept == "towr"


def test_not_understood_words_named_with_the_closest_reading():
    with pytest.raises(InstructionError) as err:
        read_instruction("build a tower of size 4 using green cubes and frobnicate it")
    assert err.value.kind == "unknown_word"
    assert '"frobnicate"' in str(err.value)
    assert "did you mean: a tower of size 4 using green cubes?" in str(err.value)
    with pytest.raises(InstructionError) as err:
        read_instruction("hello there")
    assert err.value.kind == "nonsense" and '"hello there"' in str(err.value)
    with pytest.raises(InstructionError) as err:
        read_instruction("build a tower of size 0")
    assert err.value.kind == "bad_size" and '"0"' in str(err.value)


def test_reading_is_fast():
    read_instruction("build a tower of size 3 using red cubes")
    t0 = time.perf_counter()
    for _ in range(20):
        read_instruction(
            "build a staircase of size 4 where the bottom block is white, every block a different colour"
        )
    per = (time.perf_counter() - t0) / 20
    assert per < 0.2, per  # a generous bound for a loaded machine; the benchmark measures the real figure

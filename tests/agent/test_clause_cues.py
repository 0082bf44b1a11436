"""Constraint clauses read by their cue words (spg.agent.clause_cues), whatever the frame."""

from __future__ import annotations

import pytest

from spg.agent.clause_cues import read_clause
from spg.agent.constraints import (
    AdjacentDiffer,
    AllDifferent,
    AllSame,
    Alternating,
    CountOf,
    Kind,
    Near,
    NoneOf,
    NotNear,
    Only,
    Position,
    Rest,
)
from spg.agent.plain_english import ReadFailure, read_plain
from spg.agent.word_patterns import tokens_of

RED, BLUE, GREEN = Kind("red"), Kind("blue"), Kind("green")


@pytest.mark.parametrize(
    ("clause", "want"),
    [
        ("keep the red blocks well clear of the blue ones", [NotNear(RED, (BLUE,))]),
        ("red ones and blue ones never meet", [NotNear(RED, (BLUE,))]),
        ("the green blocks must not touch each other", [NotNear(GREEN, (GREEN,))]),
        ("every red block should have a blue neighbour", [Near(RED, (BLUE,))]),
        ("no two touching blocks share a colour", [AdjacentDiffer("color")]),
        ("each piece gets its own colour", [AllDifferent("color")]),
        ("no colour is used twice", [AllDifferent("color")]),
        ("paint them all one colour", [AllSame("color")]),
        ("it goes red, green, red, green", [Alternating("color", (RED, GREEN))]),
        ("swap between blue and green each time", [Alternating("color", (BLUE, GREEN))]),
        ("the very top one is red", [Position("top", RED)]),
        ("it must open with a green block", [Position("first", GREEN)]),
        ("with two or more blue blocks", [CountOf("at least", 2, BLUE)]),
        ("a maximum of 3 red blocks", [CountOf("at most", 3, RED)]),
        ("fewer than 3 green blocks", [CountOf("at most", 2, GREEN)]),
        ("steer clear of dice", None),  # "steer" is no word of any class: not read here
        ("leave out the dice", [NoneOf(Kind(None, "dice"))]),
        ("nothing but blue", [Only(BLUE)]),
        ("every block either red or blue", [Rest(BLUE, (RED,))]),
    ],
)
def test_clauses_compose_from_cues(clause, want):
    got = read_clause(tokens_of(clause))
    if want is None:
        assert got is None
    else:
        assert got == [("c", c) for c in want]


def test_a_misspelt_or_unknown_word_keeps_the_refusal():
    for text, word in (
        ("build a tower of size 3 where the bottm block is red", "bottm"),
        ("build a row of size 4 and keep the red blocks zorbly from the blue ones", "zorbly"),
    ):
        with pytest.raises(ReadFailure) as err:
            read_plain(text)
        assert word in str(err.value)


def test_a_new_frame_reads_through_the_cues():
    r = read_plain("build a row of size 5; orange blocks may never be placed beside cyan ones")
    assert r.concept == "row" and r.sizes == (5,)
    assert r.constraints == (NotNear(Kind("orange"), (Kind("cyan"),)),)
    r = read_plain("build a pyramid of size 3 where the white blocks and the gray blocks never touch")
    assert r.kind == Kind() and r.constraints == (NotNear(Kind("white"), (Kind("gray"),)),)


def test_the_neighbour_family_reads_a_direction_with_same_differ_or_two_kinds():
    from spg.agent.constraints import NeighbourImplies, SameAsNeighbour

    def cues(text):
        return read_clause(text.split())

    assert cues("every block has the colour of the block underneath") == [
        ("c", SameAsNeighbour("color", "below", True))
    ]
    assert cues("each block must differ in colour from the one to its right") == [
        ("c", SameAsNeighbour("color", "right", False))
    ]
    assert cues("any block to the left of a green block is yellow") == [
        ("c", NeighbourImplies("left", Kind("green"), Kind("yellow")))
    ]


def test_the_neighbour_family_refuses_what_it_cannot_compose():
    assert read_clause("every block below 3 red blocks".split()) is None  # a count is no neighbour
    assert read_clause("the block below is frobnicated".split()) is None

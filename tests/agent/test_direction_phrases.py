"""Directions said in words (spg.agent.direction_phrases) name the concept whose program builds
that way; a direction a structure cannot have is refused."""

import pytest

from spg.agent.direction_phrases import direction_to_concept
from spg.agent.plain_english import ReadFailure, read_plain


@pytest.mark.parametrize(
    "text, concept",
    [
        ("a row that runs from right to left, size 3", "inverted_row"),
        ("a row going from left to right, size 3", "row"),
        ("a column going away from the camera, size 3", "inverted_column"),
        ("a column running towards the camera, size 3", "column"),
        ("a staircase going up to the left, size 3", "inverted_staircase"),
        ("a staircase climbing to the right, size 3", "staircase"),
        ("a diagonal towards the back left, size 3", "diagonal_225"),
        ("a diagonal towards the back and to the right, size 3", "diagonal_315"),
        ("a diagonal that goes toward the front and to the left, size 3", "diagonal_135"),
        ("a diagonal heading to the front right, size 3", "diagonal_45"),
    ],
)
def test_direction_names_the_concept(text: str, concept: str) -> None:
    assert read_plain(text).concept == concept


@pytest.mark.parametrize(
    "text",
    [
        "a row going towards the camera, size 3",
        "a column from left to right, size 3",
        "a diagonal going left, size 3",
    ],
)
def test_a_direction_the_structure_has_not_is_refused(text: str) -> None:
    with pytest.raises(ReadFailure):
        read_plain(text)


def test_text_without_a_direction_is_unchanged() -> None:
    toks = "a row that is red".split()
    assert direction_to_concept(toks) == toks

"""Fixed vocabulary of the sketch parser: number words, shape words, concept and colour aliases."""

from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

from spg.sketch.types import ANY

NUMBER_WORDS: tuple[str, ...] = (
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
    "twenty",
)

SHAPE_WORDS: Mapping[str, str] = MappingProxyType(
    {
        "cube": "cube",
        "cubes": "cube",
        "die": "dice",
        "dice": "dice",
        "dices": "dice",
        "lego": "lego",
        "legos": "lego",
        "block": ANY,
        "blocks": ANY,
        "object": ANY,
        "objects": ANY,
        "brick": ANY,
        "bricks": ANY,
        "piece": ANY,
        "pieces": ANY,
        "item": ANY,
        "items": ANY,
    }
)

# Whole-name synonyms, applied after the words of a name are joined with "_".
CONCEPT_ALIASES: Mapping[str, str] = MappingProxyType(
    {
        "cross": "x",
        "stairs": "staircase",
        "stair_case": "staircase",
        "inverted_stairs": "inverted_staircase",
        "inverted_stair_case": "inverted_staircase",
    }
)

# Trailing words that only say "it is a shape": "x shape", "x shaped structure" -> x.
CONCEPT_FILLER_SUFFIXES: frozenset[str] = frozenset({"shape", "shaped", "structure", "formation", "pattern"})

COLOUR_ALIASES: Mapping[str, str] = MappingProxyType({"grey": "gray"})


def number_value(word: str) -> int:
    """The value of a number word (one..twenty) or a digit string."""
    return int(word) if word.isdigit() else NUMBER_WORDS.index(word)


def number_text(n: int) -> str:
    """A number as a word when there is one (one..twenty), else as digits."""
    return NUMBER_WORDS[n] if 1 <= n < len(NUMBER_WORDS) else str(n)

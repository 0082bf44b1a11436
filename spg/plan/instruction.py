"""A minimal instruction reader for the planner's instruction check (which known concept, which size).

The real sketch stage lives in `spg.sketch`; this fallback only spots a library concept named as
the object of the instruction ("build a tower", "make a red tower", "stack 3 towers" — but not
the "row" of "an inverted row") and the first number in the rest of the text. When unsure it
says nothing (the demonstration is then searched as usual). Replace it via `PlanConfig.sketch`.
"""
from __future__ import annotations

import re
from typing import Sequence

from spg.world.config import COLORS, HELD_OUT_COLORS

_NUMBER_WORDS = {w: i for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen "
    "sixteen seventeen eighteen nineteen twenty".split())}
_BEFORE = frozenset({"a", "an", "the", "another", "this", "that", "of", "in", "into", "as", "big", "small",
                     "tall", "large", "long", "high", "new"}) | frozenset(COLORS) | frozenset(HELD_OUT_COLORS)


def _words(text: str) -> list[str]:
    """Lower-case word tokens, underscores read as spaces."""
    return re.findall(r"[a-z0-9]+", text.lower().replace("_", " "))


def _find(words: list[str], phrase: list[str]) -> int:
    """Index where `phrase` is the instruction's object ("build a red <phrase> ..."), or -1.

    Conservative on purpose: only a leading verb and articles, colours or numbers may come
    before it, so "a staircase made of towers" never reads as a tower.
    """
    n = len(phrase)
    for i in range(len(words) - n + 1):
        if words[i:i + n] == phrase or words[i:i + n] == phrase[:-1] + [phrase[-1] + "s"]:
            lead = words[1:i] if i else []
            if all(w in _BEFORE or w.isdigit() or w in _NUMBER_WORDS for w in lead):
                return i
            return -1
    return -1


def sketch_instruction(text: str, concepts: Sequence[str]) -> tuple[str, int] | None:
    """(concept, size) when the instruction names one of `concepts` and a size, else None."""
    words = _words(text)
    best: tuple[str, int, int] | None = None
    for name in concepts:
        phrase = _words(name)
        at = _find(words, phrase) if phrase else -1
        if at >= 0 and (best is None or len(phrase) > best[2]):
            best = (name, at, len(phrase))
    if best is None:
        return None
    name, at, n = best
    for tok in words[:at] + words[at + n:]:
        if tok.isdigit():
            return name, int(tok)
        if tok in _NUMBER_WORDS:
            return name, _NUMBER_WORDS[tok]
    return None

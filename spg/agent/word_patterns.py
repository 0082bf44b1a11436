"""Word patterns: a small pattern language over the words of an instruction, and its matcher.

A pattern is a line of elements separated by spaces, e.g.
``?where|with ?the <place:p> ?block|one ?is|should_be <kindv:k>``:
- ``a|b|c`` one of these words; ``should_be`` the two words "should be" (``_`` joins words);
- a leading ``?`` makes the element optional;
- ``<slot>`` or ``<slot:name>`` a slot read by a slot reader (numbers, colours, kinds ...), its
  value captured under `name` (default: the slot's name).
Matching is backtracking over the token list (instructions are short), every alternative tried;
the reader keeps the longest match. Nothing is evaluated: a pattern is data, matched by this code.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable, Iterator, Mapping

Captures = dict[str, object]
# A slot reader: tokens, position -> every (value, next position) it can read there.
SlotReader = Callable[[list[str], int], Iterator[tuple[object, int]]]

_TOKEN = re.compile(r"[a-z0-9_]+|[.,;:!?]")
PUNCTUATION = frozenset(".,;:!?")


def tokens_of(text: str) -> list[str]:
    """Lower-cased words and punctuation; hyphens split words, apostrophes are dropped, 45° -> 45 degree,
    & and + -> and, / -> or, x4 -> size 4."""
    s = text.lower().replace("°", " degree ").replace("×", " by ")
    s = s.replace("&", " and ").replace("+", " and ").replace("/", " or ")
    s = re.sub(r"\bx(\d+)\b", r" size \1 ", s)  # "stairs x4"
    s = re.sub(r"[\u2010-\u2015-]", " ", s)
    s = re.sub(r"['\u2018\u2019`]", "", s)
    return _TOKEN.findall(s)


@dataclass(frozen=True)
class _Element:
    words: tuple[tuple[str, ...], ...] = ()  # alternatives, each a word sequence
    slot: str = ""
    name: str = ""
    optional: bool = False


@dataclass(frozen=True)
class Pattern:
    """A compiled pattern and what its captures become (`build`).

    first: the words a match can start with, or None when it can start with a slot.
    """

    source: str
    elements: tuple[_Element, ...]
    build: Callable[[Captures], list[object]]
    first: frozenset[str] | None = None


def _first_words(elements: tuple[_Element, ...]) -> frozenset[str] | None:
    words: set[str] = set()
    for el in elements:
        if el.slot:
            return None
        words |= {alt[0] for alt in el.words}
        if not el.optional:
            return frozenset(words)
    return None


def compile_pattern(source: str, build: Callable[[Captures], list[object]]) -> Pattern:
    """Compile a pattern line (see the module docstring)."""
    elements = []
    for part in source.split():
        optional = part.startswith("?")
        part = part.lstrip("?")
        if part.startswith("<"):
            slot, _, name = part.strip("<>").partition(":")
            elements.append(_Element(slot=slot, name=name or slot, optional=optional))
        else:
            alts = tuple(tuple(a.split("_")) for a in part.split("|"))
            elements.append(_Element(words=alts, optional=optional))
    return Pattern(source, tuple(elements), build, _first_words(tuple(elements)))


class SlotCache:
    """Slot readings of one token list, each (slot, position) read once."""

    def __init__(self, toks: list[str], slots: Mapping[str, SlotReader]) -> None:
        self.toks = toks
        self.slots = slots
        self.seen: dict[tuple[str, int], list[tuple[object, int]]] = {}

    def read(self, slot: str, pos: int) -> list[tuple[object, int]]:
        """Every (value, next position) of `slot` at pos."""
        key = (slot, pos)
        got = self.seen.get(key)
        if got is None:
            got = self.seen[key] = list(self.slots[slot](self.toks, pos))
        return got


def _match(
    p: Pattern, i: int, toks: list[str], pos: int, caps: Captures, cache: SlotCache
) -> Iterator[tuple[int, Captures]]:
    if i == len(p.elements):
        yield pos, caps
        return
    el = p.elements[i]
    if el.slot:
        for value, nxt in cache.read(el.slot, pos):
            yield from _match(p, i + 1, toks, nxt, {**caps, el.name: value}, cache)
    elif pos < len(toks):
        for alt in el.words:
            if toks[pos] == alt[0] and tuple(toks[pos : pos + len(alt)]) == alt:
                yield from _match(p, i + 1, toks, pos + len(alt), caps, cache)
    if el.optional:
        yield from _match(p, i + 1, toks, pos, caps, cache)


def longest_match(
    patterns: list[Pattern], pos: int, cache: SlotCache
) -> tuple[int, Pattern, Captures] | None:
    """The longest match of any pattern at `pos` (the first pattern listed wins a tie)."""
    best: tuple[int, Pattern, Captures] | None = None
    toks = cache.toks
    word = toks[pos] if pos < len(toks) else ""
    for p in patterns:
        if p.first is not None and word not in p.first:
            continue
        for end, caps in _match(p, 0, toks, pos, {}, cache):
            if end > pos and (best is None or end > best[0]):
                best = (end, p, caps)
    return best

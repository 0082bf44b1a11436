"""The vocabulary of everyday instructions and the slot readers of the word patterns.

Colours, shapes, numbers, concept names and their synonyms; each slot reader yields every way
it can read the words at a position (spg.agent.word_patterns).
"""

from __future__ import annotations

from typing import Iterator

from spg.agent.concept_names import AMBIGUOUS, SHAPE_TAILS, concept_names
from spg.agent.constraints import Kind
from spg.agent.idle_clauses import IDLE_WORDS
from spg.agent.word_patterns import SlotReader
from spg.sketch.words import NUMBER_WORDS
from spg.world.config import COLORS, HELD_OUT_COLORS

COLOUR_WORDS: dict[str, str] = {c: c for c in COLORS + HELD_OUT_COLORS} | {"grey": "gray"}
# shape word -> canonical shape (None: any shape); two-word shapes first
SHAPE_WORDS: dict[tuple[str, ...], str | None] = {
    ("lego", "blocks"): "lego",
    ("lego", "block"): "lego",
    ("lego", "bricks"): "lego",
    ("lego", "brick"): "lego",
    ("lego", "pieces"): "lego",
    ("lego", "piece"): "lego",
    ("cubes",): "cube",
    ("cube",): "cube",
    ("dice",): "dice",
    ("die",): "dice",
    ("dices",): "dice",
    ("lego",): "lego",
    ("legos",): "lego",
}
ANY_SHAPE_WORDS = frozenset(
    "block blocks brick bricks piece pieces object objects item items one ones thing things".split()
)
NUMBERS: dict[str, int] = {w: i for i, w in enumerate(NUMBER_WORDS)} | {"a_dozen": 12, "dozen": 12}

# Known concepts by the words that name them (the paper's 15 and their everyday names).
CONCEPT_NAMES: dict[tuple[str, ...], str] = concept_names()
# the names by their first word (a one-word name also by its plural forms)
_BY_FIRST: dict[str, list[tuple[tuple[str, ...], str]]] = {}
for _words, _name in CONCEPT_NAMES.items():
    _firsts = (_words[0], _words[0] + "s", _words[0] + "es") if len(_words) == 1 else (_words[0],)
    for _first in _firsts:
        _BY_FIRST.setdefault(_first, []).append((_words, _name))

PLACES: dict[tuple[str, ...], str] = {
    ("first",): "first",
    ("last",): "last",
    ("final",): "last",
    ("middle",): "middle",
    ("center",): "middle",
    ("centre",): "middle",
    ("bottom",): "bottom",
    ("lowest",): "bottom",
    ("bottommost",): "bottom",
    ("bottom", "most"): "bottom",
    ("top",): "top",
    ("highest",): "top",
    ("topmost",): "top",
    ("top", "most"): "top",
    ("uppermost",): "top",
}

# Words the reader reserves: they are never a colour word or part of a new concept's name.
RESERVED = frozenset(
    "a an the of with using use in on to and or but by from out made built that which is are be "
    "being has have should must will all every each no not only never any some size height length "
    "width tall high long wide steps step levels level layers layer total exactly least most more than "
    "first last middle bottom top same different alternating alternate next near touching touch "
    "touches adjacent beside it its them their they where such so as please without for at into onto like "
    "about then also but whose everything second third fourth fifth sixth seventh eighth ninth tenth "
    "degree degrees deg angle".split()
)
# Cue words of the constraint families (spg.agent.clause_cues): never taken for an unknown colour
# before a shape word ("alternates cubes and dice" is not a colour "alternates").
CUE_VERBS = frozenset(
    "alternates alternately alternating switching switches repeating repeated matching touching avoid "
    "avoiding without except excluding including containing consisting comprising differ differs "
    "distinct unique own never always only just mostly entirely solely exclusively whatsoever".split()
)


def _number(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    if pos < len(toks):
        t = toks[pos]
        if t.isdigit():
            yield int(t), pos + 1
        elif t in NUMBERS:
            yield NUMBERS[t], pos + 1
        elif t == "a" and toks[pos + 1 : pos + 2] == ["dozen"]:
            yield 12, pos + 2
        elif t == "half" and toks[pos + 1 : pos + 3] == ["a", "dozen"]:
            yield 6, pos + 3


def _colour(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    if pos < len(toks) and toks[pos] in COLOUR_WORDS:
        yield COLOUR_WORDS[toks[pos]], pos + 1


_SHAPE_FIRST = {w[0] for w in SHAPE_WORDS}


def _shape_at(toks: list[str], pos: int) -> Iterator[tuple[str | None, int]]:
    if pos >= len(toks):
        return
    if toks[pos] in _SHAPE_FIRST:
        for words, shape in SHAPE_WORDS.items():
            if tuple(toks[pos : pos + len(words)]) == words:
                yield shape, pos + len(words)
    if pos < len(toks) and toks[pos] in ANY_SHAPE_WORDS:
        yield None, pos + 1


def _shape(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    yield from _shape_at(toks, pos)


def _noun(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """A block noun of any shape word ('block', 'cube', 'one')."""
    yield from _shape_at(toks, pos)


def _cue_word(t: str) -> bool:
    """A cue or glue word of the constraint clauses (spg.agent.clause_cues), never an unknown colour."""
    from spg.agent.clause_cues import CUE_WORDS  # a cycle: clause_cues reads this module's words

    return t in CUE_WORDS


def _colourish(toks: list[str], pos: int) -> Iterator[tuple[str, int]]:
    """A colour word: a known colour, or any unreserved word right before a shape word (named later)."""
    if pos >= len(toks):
        return
    t = toks[pos]
    if t in COLOUR_WORDS:
        yield COLOUR_WORDS[t], pos + 1
    elif (
        t.isalpha()
        and t not in RESERVED
        and t not in IDLE_WORDS  # "my little one wants ...": no colour
        and t not in CUE_VERBS
        and not _cue_word(t)
        and t not in NUMBERS
        and any(_shape_at(toks, pos + 1))
    ):
        if not any(_shape_at(toks, pos)):
            yield t, pos + 1


def _kind(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """[colour] shape-word, or a colour alone (optionally followed by 'coloured')."""
    for colour, p in _colourish(toks, pos):
        for shape, q in _shape_at(toks, p):
            yield Kind(colour, shape), q
        if toks[p : p + 1] in (["coloured"], ["colored"]):
            yield Kind(colour, None), p + 1
        yield Kind(colour, None), p
    for shape, q in _shape_at(toks, pos):
        if toks[pos] not in ("one",):
            yield Kind(None, shape), q


def _some_kind(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """A kind that names a colour or a shape ('red', 'cubes'; not 'blocks')."""
    for k, p in _kind(toks, pos):
        if k != Kind():
            yield k, p


def _coloured_kind(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """A kind that names a colour ('red', 'red cubes')."""
    for k, p in _kind(toks, pos):
        assert isinstance(k, Kind)
        if k.color:
            yield k, p


def _kinds(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """'red and blue', 'blue or yellow cubes', 'red, green and blue blocks' (colours share the noun)."""

    def more(p: int, got: list[Kind]) -> Iterator[tuple[object, int]]:
        if len(got) > 1:
            yield _share_shape(got), p
        for sep in (("and",), ("or",), (",",), (",", "and"), (",", "or")):
            if tuple(toks[p : p + len(sep)]) == sep:
                for k, q in _coloured_kind(toks, p + len(sep)):
                    assert isinstance(k, Kind)
                    yield from more(q, [*got, k])

    for k, p in _coloured_kind(toks, pos):
        assert isinstance(k, Kind)
        yield from more(p, [k])


def _share_shape(kinds: list[Kind]) -> tuple[Kind, ...]:
    """Colour-only items take the shape of the last item ('blue or yellow cubes')."""
    last = kinds[-1].shape
    return tuple(Kind(k.color, last) if k.shape is None else k for k in kinds)


def _one_kind(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """One or more kinds read as a tuple (for 'next to a blue or yellow block')."""
    for k, p in _kind(toks, pos):
        yield (k,), p
    yield from _kinds(toks, pos)


def _attr(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    if pos < len(toks):
        t = toks[pos]
        if t in ("color", "colour", "colors", "colours"):
            yield "color", pos + 1
        elif t in ("shape", "shapes", "type", "kind"):
            yield "shape", pos + 1


def _place(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    for words, place in PLACES.items():
        if tuple(toks[pos : pos + len(words)]) == words:
            yield place, pos + len(words)


_DIRS: dict[tuple[str, ...], str] = {
    ("to", "the", "left"): "left",
    ("to", "the", "right"): "right",
    ("to", "their", "left"): "left",
    ("to", "their", "right"): "right",
    ("to", "its", "left"): "left",
    ("to", "its", "right"): "right",
    ("on", "its", "left"): "left",
    ("on", "its", "right"): "right",
    ("on", "their", "left"): "left",
    ("on", "their", "right"): "right",
    ("on", "the", "left"): "left",
    ("on", "the", "right"): "right",
    ("on", "top"): "top",
    ("above",): "top",
    ("below",): "below",
    ("under",): "below",
    ("underneath",): "below",
    ("beneath",): "below",
    ("in", "front"): "front",
    ("behind",): "back",
}


def _direction(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """'to their left', 'on top of it', 'below them', 'in front of it', 'behind it' (also 'right
    below it', 'directly behind it')."""
    if pos < len(toks) and toks[pos] in ("right", "directly", "immediately", "just"):
        if pos + 1 < len(toks) and toks[pos + 1] in (
            "above",
            "below",
            "under",
            "underneath",
            "beneath",
            "behind",
        ):
            pos += 1
    for words, d in _DIRS.items():
        if tuple(toks[pos : pos + len(words)]) == words:
            p = pos + len(words)
            for tail in (("of", "it"), ("of", "them"), ("of", "itself"), ("it",), ("them",), ()):
                if tuple(toks[p : p + len(tail)]) == tail:
                    yield d, p + len(tail)


def _relation(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """'on top of', 'above', 'below', 'to the left of', 'in front of', 'behind'."""
    for words, d in _DIRS.items():
        if tuple(toks[pos : pos + len(words)]) == words:
            p = pos + len(words)
            if toks[p : p + 1] == ["of"]:
                yield d, p + 1
            elif d in ("top", "below", "back") and words[0] != "on":
                yield d, p


def concept_at(toks: list[str], pos: int, extra: dict[tuple[str, ...], str]) -> Iterator[tuple[str, int]]:
    """Known concept names at pos (plural forms too; a shape word after one is part of it;
    spg.agent.concept_names.AMBIGUOUS names not after a block noun or a number)."""
    if pos >= len(toks):
        return
    prev = toks[pos - 1] if pos > 0 else ""
    after_noun = prev in ANY_SHAPE_WORDS or (prev,) in SHAPE_WORDS or prev in NUMBERS or prev.isdigit()
    for table in (CONCEPT_NAMES, extra):
        entries = _BY_FIRST.get(toks[pos], ()) if table is CONCEPT_NAMES else table.items()
        for words, name in entries:
            n = len(words)
            got = tuple(toks[pos : pos + n])
            if (
                len(got) == n
                and got[:-1] == words[:-1]
                and got[-1] in (words[-1], words[-1] + "s", words[-1] + "es")
            ):
                if after_noun and words[0] in AMBIGUOUS and table is CONCEPT_NAMES:
                    continue
                yield name, pos + n
                if (
                    pos + n < len(toks)
                    and toks[pos + n] in SHAPE_TAILS
                    and not (toks[pos + n] == "line" and name in ("row", "inverted_row"))
                ):
                    yield name, pos + n + 1


def _reference(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """'tower of white dice', 'row of red cubes': a structure the scene holds (concept, kind)."""
    for end in range(pos + 1, min(pos + 4, len(toks))):
        words = toks[pos:end]
        if any(w in RESERVED for w in words):
            break
        names = [n for n, q in concept_at(toks, pos, {}) if q == end]
        name = names[0] if names else "_".join(words)
        for link in (("of",), ("made", "of"), ("built", "from"), ("made", "from"), ("with",), ("of", "a")):
            if tuple(toks[end : end + len(link)]) == link:
                for k, q in _kind(toks, end + len(link)):
                    yield (name, k), q


def _dimension(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    for words in (
        ("height",),
        ("size",),
        ("length",),
        ("width",),
        ("number", "of", "steps"),
        ("number", "of", "levels"),
        ("number", "of", "blocks"),
    ):
        if tuple(toks[pos : pos + len(words)]) == words:
            yield words[0], pos + len(words)


def _adjacent(toks: list[str], pos: int) -> Iterator[tuple[object, int]]:
    """Words for sharing a face."""
    for words in (
        ("next", "to"),
        ("near", "to"),
        ("near",),
        ("adjacent", "to"),
        ("adjacent",),
        ("beside",),
        ("touching",),
        ("touches",),
        ("touch",),
        ("bordering",),
        ("neighbouring",),
        ("neighboring",),
        ("right", "next", "to"),
    ):
        if tuple(toks[pos : pos + len(words)]) == words:
            yield True, pos + len(words)


SLOTS: dict[str, SlotReader] = {
    "num": _number,
    "col": _colour,
    "shape": _shape,
    "noun": _noun,
    "kind": _kind,
    "ckind": _coloured_kind,
    "skind": _some_kind,
    "kinds": _kinds,
    "kindsor": _one_kind,
    "attr": _attr,
    "place": _place,
    "dir": _direction,
    "rel": _relation,
    "ref": _reference,
    "dim": _dimension,
    "adj": _adjacent,
}

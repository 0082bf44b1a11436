"""Offline sketch parser: instruction text -> Sketch, with a lark (Earley) grammar."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from importlib import resources

from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from spg.sketch.types import ANY, Sketch, SketchError
from spg.sketch.words import (
    COLOUR_ALIASES,
    CONCEPT_ALIASES,
    CONCEPT_FILLER_SUFFIXES,
    SHAPE_WORDS,
    number_value,
)
from spg.world.config import COLORS, HELD_OUT_COLORS


@dataclass(frozen=True)
class _Concept:
    """The concept slot: its words, and an angle when written as '45 degree diagonal'."""

    words: tuple[str, ...]
    angle: str | None = None


@dataclass(frozen=True)
class _Size:
    """A size phrase: its value(s), and the shape word it was counted in ('6 dice tall')."""

    values: tuple[int, ...]
    shape_hint: str | None = None


@dataclass(frozen=True)
class _Filter:
    """An object-filter phrase: colour, canonical shape, and a count ('of 3 green dice')."""

    color: str
    shape: str
    count: tuple[int, ...] | None = None


def grammar_text() -> str:
    """The lark grammar of instructions."""
    return resources.files("spg.sketch").joinpath("grammar.lark").read_text()


@cache
def instruction_parser(ambiguity: str = "resolve") -> Lark:
    """The compiled Earley parser ('explicit' keeps ambiguities visible, for tests)."""
    return Lark(grammar_text(), parser="earley", lexer="basic", ambiguity=ambiguity, start="start")


def normalise_text(text: str) -> str:
    """Lower-case; hyphens to spaces; drop apostrophes; '45°' -> '45 degree'; 'x×y' -> 'x by y'."""
    s = text.strip().lower()
    s = s.replace("°", " degree ").replace("×", " by ")
    s = re.sub(r"[\u2010-\u2015-]", " ", s)
    return re.sub(r"['\u2018\u2019`]", "", s)


@v_args(inline=True)
class _ToParts(Transformer[Token, Tree[object]]):
    """Parse tree -> flat list of _Concept / _Size / _Filter parts, in reading order."""

    def number(self, tok: Token | str) -> int:
        """A digit string or number word as an int."""
        return number_value(str(tok))

    def sizes(self, *values: int) -> tuple[int, ...]:
        """Size values in reading order ('3 by 4' -> (3, 4))."""
        return tuple(values)

    def dim(self, *toks: Token) -> str:
        """The dimension word (height, size ...)."""
        return " ".join(toks)

    def unit(self, tok: Token) -> str:
        """The unit word (steps, levels ...)."""
        return str(tok)

    def shape(self, first: Token, *_rest: Token) -> str:
        """The canonical shape of a shape word ('lego blocks' -> lego)."""
        return SHAPE_WORDS[str(first)]

    def colour(self, *words: Token) -> str:
        """A colour name; several words are joined with '_'."""
        name = "_".join(words)
        return COLOUR_ALIASES.get(name, name)

    def cwords(self, *words: Token) -> tuple[str, ...]:
        """The words of the concept slot."""
        return tuple(str(w) for w in words)

    def concept_plain(self, words: tuple[str, ...]) -> _Concept:
        """A concept named by words only."""
        return _Concept(words)

    def concept_angle(self, words: tuple[str, ...], angle: Token) -> _Concept:
        """'diagonal 45', 'diagonal at 45 degrees'."""
        return _Concept(words, str(angle))

    def concept_angle_first(self, angle: Token, words: tuple[str, ...]) -> _Concept:
        """'45 degree diagonal'."""
        return _Concept(words, str(angle))

    def size(self, *children: object) -> _Size:
        """A size phrase; only its values matter."""
        return _Size(next(c for c in children if isinstance(c, tuple)))

    def size_shape(self, values: tuple[int, ...], shape: str) -> _Size:
        """A size counted in a shape word ('6 dice tall')."""
        return _Size(values, shape)

    def object_filter(self, *children: str) -> _Filter:
        """[colour] shape."""
        return _Filter(children[0] if len(children) == 2 else ANY, children[-1])

    def object_filter_after(self, shape: str, colour: str) -> _Filter:
        """'cubes of red colour'."""
        return _Filter(colour, shape)

    def filter_mod(self, *children: object) -> _Filter:
        """A filter phrase, with the count it may carry ('of 3 green dice')."""
        f = children[-1]
        assert isinstance(f, _Filter)
        count = children[0] if len(children) == 2 else None
        assert count is None or isinstance(count, tuple), "the grammar's count rule yields a tuple of sizes"
        return _Filter(f.color, f.shape, count)


def _parts(tree: Tree[object]) -> list[object]:
    """All parts of a transformed tree, in reading order."""
    out: list[object] = []
    for node in tree.iter_subtrees_topdown():
        out.extend(c for c in node.children if isinstance(c, (_Concept, _Size, _Filter)))
    return out


def _concept_name(concept: _Concept, color_known: bool) -> tuple[str, str | None]:
    """Normalised snake_case name, plus a colour taken from the name ('red tower') if any."""
    words = list(concept.words)
    while len(words) > 1 and words[-1] in CONCEPT_FILLER_SUFFIXES:
        words.pop()
    color = None
    if not color_known and len(words) > 1 and words[0] in COLORS + HELD_OUT_COLORS:
        color = words.pop(0)
    name = "_".join(words)
    name = CONCEPT_ALIASES.get(name, name)
    return (f"{name}_{concept.angle}" if concept.angle else name), color


def _sketch(parts: list[object], text: str, require_size: bool = True) -> Sketch:
    """Assemble parts into a Sketch, or say what is missing or contradictory."""
    concept = next(p for p in parts if isinstance(p, _Concept))
    filters = {(f.color, f.shape) for f in parts if isinstance(f, _Filter)}
    if len(filters) > 1:
        shown = " and ".join(f"filter('{c}', '{s}')" for c, s in sorted(filters))
        raise SketchError(f'two different object filters ({shown}) in "{text}"')
    color, shape = next(iter(filters), (ANY, ANY))
    sizes = tuple(v for p in parts if isinstance(p, _Size) for v in p.values)
    if not sizes:
        sizes = next((f.count for f in parts if isinstance(f, _Filter) and f.count), ())
    if not sizes and require_size:
        raise SketchError(f'no size found in "{text}"')
    if any(v < 1 for v in sizes):
        raise SketchError(f'sizes must be at least 1, got {", ".join(map(str, sizes))} in "{text}"')
    if shape == ANY:
        shape = next((p.shape_hint for p in parts if isinstance(p, _Size) and p.shape_hint), ANY)
    name, name_color = _concept_name(concept, color != ANY)
    return Sketch(name, sizes, name_color or color, shape)


_SHAPE_TERMINALS = frozenset({"CUBE", "DIE", "LEGO", "ANYSHAPE"})
_NUMBER_TERMINALS = frozenset({"NUMBER", "NUMWORD"})
_LINK_TERMINALS = ("OF", "WITH", "USING", "FROM", "HAVING", "IN")
_SLOT_OPENERS = frozenset({"a", "an", "the", "another", "me", "us"})


def _expected(names: set[str] | frozenset[str]) -> str:
    """What the grammar wanted at the failure point, in words."""
    wants = []
    if names & _SHAPE_TERMINALS:
        wants.append("a shape word (blocks, cubes, dice, lego)")
    if names & _NUMBER_TERMINALS:
        wants.append("a number")
    if "WORD" in names and not names & _SHAPE_TERMINALS:
        wants.append("a name")
    links = [f'"{n.lower()}"' for n in _LINK_TERMINALS if n in names]
    if links:
        wants.append("a phrase starting with " + "/".join(links))
    if not wants:
        words = sorted(n.lower() for n in names if n.isalpha() and n not in {"END", "WORD", "DIM", "UNIT"})
        wants.append("one of " + ", ".join(f'"{w}"' for w in words[:6]) if words else "the end")
    return " or ".join(wants)


_VERB_RE = re.compile(r"build|construct|make|create|assemble|form|arrange|erect|produce|together|up")


def _before(norm: str, pos: int, n: int = 3) -> str:
    """The last n words of norm before character pos."""
    return " ".join(norm[:pos].split()[-n:])


def _read_error(err: UnexpectedInput, text: str, norm: str) -> SketchError:
    """A one-line SketchError for a lark failure."""
    if isinstance(err, UnexpectedEOF) or (isinstance(err, UnexpectedToken) and err.token.type == "$END"):
        expected = set(getattr(err, "expected", ()) or ())
        return SketchError(
            f'cannot read "{text}": it ends after "{_before(norm, len(norm))}"; expected {_expected(expected)}'
        )
    if isinstance(err, UnexpectedToken):
        pos = err.token.start_pos or 0
        last = norm[:pos].split()[-1:]
        if "WORD" in err.expected and last and (last[0] in _SLOT_OPENERS or _VERB_RE.fullmatch(last[0])):
            return SketchError(
                f'cannot read "{text}": no concept name after "{_before(norm, pos)}" (found "{err.token}")'
            )
        where = f' after "{_before(norm, pos)}"' if pos else " at the start"
        return SketchError(
            f'cannot read "{text}": unexpected "{err.token}"{where}; expected {_expected(set(err.expected))}'
        )
    if isinstance(err, UnexpectedCharacters):
        pos = err.pos_in_stream or 0
        return SketchError(
            f'cannot read "{text}": unexpected character "{norm[pos]}" after "{_before(norm, pos)}"'
        )
    return SketchError(f'cannot read "{text}"')


def parse_tree(text: str, ambiguity: str = "resolve") -> Tree[Token]:
    """The raw lark parse tree of an instruction (after normalise_text)."""
    norm = normalise_text(text)
    if not norm:
        raise SketchError("empty instruction")
    try:
        return instruction_parser(ambiguity).parse(norm)
    except UnexpectedInput as err:
        raise _read_error(err, text.strip(), norm) from None


def parse_instruction(text: str, require_size: bool = True) -> Sketch:
    """The task sketch of a build instruction; SketchError says what could not be read.

    require_size=False accepts a build part whose size comes from elsewhere (sizes then empty).
    """
    tree = parse_tree(text)
    return _sketch(_parts(_ToParts().transform(tree)), text.strip(), require_size)


@cache
def _reserved_patterns() -> tuple[re.Pattern[str], ...]:
    """Patterns of the grammar's keywords and closed word classes (everything but WORD/NUMBER)."""
    return tuple(
        re.compile(t.pattern.to_regexp())
        for t in instruction_parser().terminals
        if t.name not in {"WORD", "NUMBER", "END"} and not t.name.startswith("__")
    )


def is_reserved(word: str) -> bool:
    """Whether the grammar reserves `word`: it can then never be (part of) a name or a colour."""
    return any(p.fullmatch(word) for p in _reserved_patterns())

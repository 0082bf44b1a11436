"""Constraint clauses (text) -> typed constraint objects, with the lark grammar constraints.lark."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import UnexpectedInput

from spg.agent.constraints import (
    AdjacentDiffer,
    Alternating,
    Attribute,
    Constraint,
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
from spg.sketch.words import SHAPE_WORDS, number_value

ANY_SHAPES = frozenset({"any"})


def grammar_text() -> str:
    """The lark grammar of constraint clauses."""
    return resources.files("spg.agent").joinpath("constraints.lark").read_text()


@cache
def constraint_parser() -> Lark:
    """The compiled Earley parser of constraint clauses."""
    return Lark(grammar_text(), parser="earley", lexer="basic", ambiguity="resolve", start="start")


def _shape(value: str) -> str | None:
    """Canonical shape of a shape word; None for 'block' (any shape)."""
    s = SHAPE_WORDS[value]
    return None if s in ANY_SHAPES else s


def _share_shape(kinds: list[Kind]) -> tuple[Kind, ...]:
    """'blue or yellow cubes': colour-only items take the shape of the last item.

    A bare shape right after a colour is that colour's noun ('red' 'blocks' -> red block), so
    both readings of 'blue and red blocks' give the same kinds.
    """
    merged: list[Kind] = []
    for k in kinds:
        if k.color is None and merged and merged[-1].shape is None and merged[-1].color is not None:
            merged[-1] = Kind(merged[-1].color, k.shape)
        else:
            merged.append(k)
    kinds = merged
    last = kinds[-1].shape
    return tuple(Kind(k.color, last) if k.shape is None and k.color else k for k in kinds)


def _values(method: Any) -> Any:
    """Call a clause method with its non-token children only (keywords such as 'blocks' dropped)."""

    def wrapped(self: Any, *children: Any) -> Any:
        return method(self, *(c for c in children if not isinstance(c, Token)))

    wrapped.__doc__ = method.__doc__
    return wrapped


@v_args(inline=True)
class _ToConstraints(Transformer[Token, Any]):
    """Parse tree -> a list of constraint objects (Rest.others filled in by the reader)."""

    def start(self, *items: Any) -> list[Clause]:
        return [i for i in items if not isinstance(i, Token)]

    # ----- words -----
    def shape(self, tok: Token) -> str | None:
        return _shape(str(tok))

    def number(self, tok: Token) -> int:
        return 1 if str(tok) == "one" else number_value(str(tok))

    def attr(self, tok: Token) -> Attribute:
        return "shape" if str(tok).startswith("shape") else "color"

    def kind_both(self, colour: Token, shape: str | None) -> Kind:
        return Kind(str(colour), shape)

    def kind_colour(self, colour: Token) -> Kind:
        return Kind(str(colour), None)

    def kind_shape(self, shape: str | None) -> Kind:
        return Kind(None, shape)

    @_values
    def kind_value(self, kind: Kind) -> Kind:
        return kind

    def kinds_or(self, *kinds: Kind) -> tuple[Kind, ...]:
        return _share_shape(list(kinds))

    def kinds_and(self, *kinds: Kind) -> tuple[Kind, ...]:
        return _share_shape(list(kinds))

    def cwords(self, *words: Token) -> str:
        return "_".join(str(w) for w in words)

    @_values
    def structure(self, concept: str, kind: Kind) -> tuple[str, Kind]:
        return (concept, kind)

    # ----- directions -----
    def dir_side(self, *toks: Token) -> str:
        return next(str(t) for t in toks if str(t) in ("left", "right"))

    def dir_top(self, *_: Token) -> str:
        return "top"

    def dir_below(self, *_: Token) -> str:
        return "below"

    def dir_front(self, *_: Token) -> str:
        return "front"

    def dir_back(self, *_: Token) -> str:
        return "back"

    def reldir(self, d: str) -> str:
        return d

    def position(self, d: str) -> str:
        return d

    # ----- clauses -----
    @_values
    def same_neighbour(self, attr: Attribute, direction: str) -> SameAsNeighbour:
        return SameAsNeighbour(attr, direction, True)

    @_values
    def differ_neighbour(self, attr: Attribute, direction: str) -> SameAsNeighbour:
        return SameAsNeighbour(attr, direction, False)

    @_values
    def adjacent_differ(self, attr: Attribute) -> AdjacentDiffer:
        return AdjacentDiffer(attr)

    @_values
    def implies(self, position: str, condition: Kind, consequence: Kind) -> NeighbourImplies:
        return NeighbourImplies(position, condition, consequence)

    @_values
    def near(self, subject: Kind, others: tuple[Kind, ...]) -> NotNear:
        return NotNear(subject, others)

    @_values
    def alt_values(self, values: tuple[Kind, ...]) -> Alternating:
        attr: Attribute = "color" if all(v.color for v in values) else "shape"
        return Alternating(attr, values)

    @_values
    def alt_attr(self, attr: Attribute) -> Alternating:
        return Alternating(attr)

    @_values
    def alt_attr_after(self, attr: Attribute) -> Alternating:
        return Alternating(attr)

    def op_exactly(self, *_: Token) -> str:
        return "exactly"

    def op_at_least(self, *_: Token) -> str:
        return "at least"

    def op_at_most(self, *_: Token) -> str:
        return "at most"

    @_values
    def count_op(self, op: str) -> str:
        return op

    @_values
    def count_are(self, op: Any, n: int, subject: Kind) -> CountOf:
        return CountOf(op, n, subject)

    @_values
    def count_kind(self, op: Any, n: int, subject: Kind) -> CountOf:
        return CountOf(op, n, subject)

    @_values
    def only(self, subject: Kind) -> Only:
        return Only(subject)

    @_values
    def none_of(self, subject: Kind) -> NoneOf:
        return NoneOf(subject)

    @_values
    def rest(self, subject: Kind) -> Rest:
        return Rest(subject, ())

    @_values
    def uses(self, kind: Kind) -> UsesBlocks:
        return UsesBlocks(kind)

    @_values
    def total(self, n: int) -> Total:
        return Total(n)

    @_values
    def same_size(self, structure: tuple[str, Kind]) -> SameSizeAs:
        return SameSizeAs(structure[0], structure[1])


@dataclass(frozen=True)
class UsesBlocks:
    """Not a constraint: the build part's object filter, written among the clauses."""

    kind: Kind


Clause = Constraint | UsesBlocks


class ConstraintSyntaxError(ValueError):
    """Constraint text the grammar cannot read; `position` is where reading stopped (characters)."""

    def __init__(self, message: str, position: int) -> None:
        super().__init__(message)
        self.position = position


def parse_constraints(norm: str) -> list[Clause]:
    """Constraints of normalised clause text (ConstraintSyntaxError where it cannot be read)."""
    try:
        tree: Tree[Token] = constraint_parser().parse(norm)
    except UnexpectedInput as err:
        pos = getattr(err, "pos_in_stream", None)
        if pos is None:
            tok = getattr(err, "token", None)
            pos = getattr(tok, "start_pos", None)
        pos = len(norm) if pos is None or pos < 0 else pos
        raise ConstraintSyntaxError(f"cannot read {norm!r}", pos) from None
    out: list[Clause] = _ToConstraints().transform(tree)
    return out

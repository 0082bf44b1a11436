"""The constraint language of `spg do`: typed constraint objects, their canonical English and JSON.

Constraints range over the blocks the instruction places (the structure's slots, in build order)
and their lattice neighbours. Directions are the world's (paper §1 conventions): `left` = -x,
`right` = +x, `front` = -y (towards the camera), `back` = +y, `top` = +z, `below` = -z.
"Next to", "near" and "adjacent" mean sharing a face (the six lattice neighbours).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Sequence

from spg.sketch.words import number_text
from spg.world.config import block_noun

Attribute = Literal["color", "shape"]

# Lattice offset of the neighbour in each direction (cells).
OFFSETS: dict[str, tuple[int, int, int]] = {
    "left": (-1, 0, 0),
    "right": (1, 0, 0),
    "front": (0, -1, 0),
    "back": (0, 1, 0),
    "top": (0, 0, 1),
    "below": (0, 0, -1),
}
FACE_OFFSETS: tuple[tuple[int, int, int], ...] = tuple(OFFSETS.values())

_DIRECTION_TEXT = {
    "left": "to its left",
    "right": "to its right",
    "front": "in front of it",
    "back": "behind it",
    "top": "on top of it",
    "below": "below it",
}
_POSITION_TEXT = {
    "left": "to the left of",
    "right": "to the right of",
    "front": "in front of",
    "back": "behind",
    "top": "on top of",
    "below": "below",
}


@dataclass(frozen=True)
class Kind:
    """A kind of block: a colour, a shape, or both (None = any)."""

    color: str | None = None
    shape: str | None = None

    def matches(self, color: str, shape: str) -> bool:
        """Whether a block of this colour and shape is of this kind."""
        return (self.color is None or self.color == color) and (self.shape is None or self.shape == shape)

    def text(self, plural: bool = False) -> str:
        """'red block', 'red dice', 'cube', 'blocks' ..."""
        noun = block_noun(self.shape, plural)
        return f"{self.color} {noun}" if self.color else noun

    def to_json(self) -> dict[str, str | None]:
        """{"color": ..., "shape": ...}."""
        return {"color": self.color, "shape": self.shape}


def a_(noun: str) -> str:
    """The noun with its indefinite article ('a red block', 'an orange block')."""
    return ("an " if noun[:1] in "aeiou" else "a ") + noun


def _kinds_text(kinds: tuple[Kind, ...], plural: bool = False, joiner: str = "or") -> str:
    """'a blue or yellow block' style lists (colours share the noun when shapes agree)."""
    if len({k.shape for k in kinds}) == 1 and all(k.color for k in kinds):
        colours = [str(k.color) for k in kinds]
        head = ", ".join(colours[:-1]) + f" {joiner} " + colours[-1] if len(colours) > 1 else colours[0]
        return f"{head} {Kind(None, kinds[0].shape).text(plural)}"
    return f" {joiner} ".join(k.text(plural) for k in kinds)


@dataclass(frozen=True)
class SameAsNeighbour:
    """Every block with a neighbour in `direction` has the same (or, same=False, a different) attribute."""

    attribute: Attribute
    direction: str
    same: bool = True
    kind: str = "neighbour"

    def text(self) -> str:
        """Canonical English."""
        if self.same:
            return f"every block has the same {self.attribute} as the block {_DIRECTION_TEXT[self.direction]}"
        return f"no block has the same {self.attribute} as the block {_DIRECTION_TEXT[self.direction]}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"attribute": self.attribute, "direction": self.direction, "same": self.same}


@dataclass(frozen=True)
class AdjacentDiffer:
    """No two blocks sharing a face have the same attribute ("no two neighbouring blocks ...")."""

    attribute: Attribute
    kind: str = "adjacent_differ"

    def text(self) -> str:
        """Canonical English."""
        return f"no two blocks next to each other have the same {self.attribute}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"attribute": self.attribute}


@dataclass(frozen=True)
class NeighbourImplies:
    """Every block lying `position` a block of `condition` is of `consequence`.

    position 'top': "every block on top of a red block is blue" (the red block is below it).
    """

    position: str
    condition: Kind
    consequence: Kind
    kind: str = "neighbour_implies"

    @property
    def reference_offset(self) -> tuple[int, int, int]:
        """Offset from the constrained block to the block it is related to."""
        dx, dy, dz = OFFSETS[self.position]
        return (-dx, -dy, -dz)

    def text(self) -> str:
        """Canonical English."""
        cons = self.consequence
        what = cons.color if cons.color and not cons.shape else f"a {cons.text()}"
        return f"every block {_POSITION_TEXT[self.position]} {a_(self.condition.text())} is {what}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {
            "position": self.position,
            "condition": self.condition.to_json(),
            "consequence": self.consequence.to_json(),
        }


@dataclass(frozen=True)
class NotNear:
    """No block of `subject` shares a face with a block of any of `others`."""

    subject: Kind
    others: tuple[Kind, ...]
    kind: str = "not_near"

    def text(self) -> str:
        """Canonical English."""
        return f"no {self.subject.text()} is next to a {_kinds_text(self.others)}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"subject": self.subject.to_json(), "others": [k.to_json() for k in self.others]}


@dataclass(frozen=True)
class Alternating:
    """In build order, blocks cycle through `values` (any start); no values: consecutive blocks differ."""

    attribute: Attribute
    values: tuple[Kind, ...] = ()
    kind: str = "alternating"

    def text(self) -> str:
        """Canonical English."""
        if not self.values:
            return f"consecutive blocks (in build order) have different {self.attribute}s"
        return f"the blocks alternate between {_kinds_text(self.values, True, 'and')} (in build order)"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"attribute": self.attribute, "values": [k.to_json() for k in self.values]}


CountOp = Literal["exactly", "at least", "at most"]


@dataclass(frozen=True)
class CountOf:
    """`op` `n` of the blocks are of `subject`."""

    op: CountOp
    n: int
    subject: Kind
    kind: str = "count"

    def holds(self, count: int) -> bool:
        """Whether a count satisfies the constraint."""
        if self.op == "exactly":
            return count == self.n
        return count >= self.n if self.op == "at least" else count <= self.n

    def text(self) -> str:
        """Canonical English."""
        one = self.n == 1
        verb, noun = ("is", "block") if one else ("are", "blocks")
        s = self.subject
        what = s.color if s.color and not s.shape else (f"a {s.text()}" if one else s.text(True))
        return f"{self.op} {number_text(self.n)} {noun} {verb} {what}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"op": self.op, "n": self.n, "subject": self.subject.to_json()}


@dataclass(frozen=True)
class Only:
    """Every block is of `subject` ("only lego")."""

    subject: Kind
    kind: str = "only"

    def text(self) -> str:
        """Canonical English."""
        return f"every block is {a_(self.subject.text())}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"subject": self.subject.to_json()}


@dataclass(frozen=True)
class NoneOf:
    """No block is of `subject` ("no dice")."""

    subject: Kind
    kind: str = "none"

    def text(self) -> str:
        """Canonical English."""
        return f"no block is {a_(self.subject.text())}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"subject": self.subject.to_json()}


@dataclass(frozen=True)
class Rest:
    """Every block not of `others` is of `subject` ("exactly 2 are blue and the rest red")."""

    subject: Kind
    others: tuple[Kind, ...]
    kind: str = "rest"

    def text(self) -> str:
        """Canonical English."""
        return f"every block that is not {a_(_kinds_text(self.others))} is {a_(self.subject.text())}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"subject": self.subject.to_json(), "others": [k.to_json() for k in self.others]}


@dataclass(frozen=True)
class Total:
    """The structure has exactly `n` blocks (its size is chosen so)."""

    n: int
    kind: str = "total"

    def text(self) -> str:
        """Canonical English."""
        return f"the structure has {number_text(self.n)} blocks in total"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"n": self.n}


@dataclass(frozen=True)
class SameSizeAs:
    """The structure's size equals that of an existing `concept` of `subject` blocks (find_size)."""

    concept: str
    subject: Kind
    kind: str = "same_size"

    def text(self) -> str:
        """Canonical English."""
        return f"the same size as the existing {self.concept.replace('_', ' ')} of {self.subject.text(True)}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"concept": self.concept, "subject": self.subject.to_json()}


Place = Literal["first", "last", "middle", "bottom", "top"]
BUILD_ORDER_PLACES: tuple[str, ...] = ("first", "last", "middle")
_PLACE_TEXT = {
    "first": "the first block (in build order)",
    "last": "the last block (in build order)",
    "middle": "the middle block (in build order)",
    "bottom": "every block of the bottom layer",
    "top": "every block of the top layer",
}


def place_indices(place: str, cells: Sequence[tuple[int, int, int]]) -> tuple[int, ...]:
    """Which of the structure's blocks (build order; cells relative to the start) a place names.

    first/last/middle are in build order (middle: the one or two central blocks); bottom/top are
    in space: the blocks of the lowest / highest layer.
    """
    n = len(cells)
    if n == 0:
        return ()
    if place == "first":
        return (0,)
    if place == "last":
        return (n - 1,)
    if place == "middle":
        return tuple(sorted({(n - 1) // 2, n // 2}))
    zs = [c[2] for c in cells]
    level = min(zs) if place == "bottom" else max(zs)
    return tuple(i for i, z in enumerate(zs) if z == level)


@dataclass(frozen=True)
class Position:
    """The block(s) at a place of the structure are of `subject` ("the bottom block is white")."""

    place: Place
    subject: Kind
    kind: str = "position"

    def text(self) -> str:
        """Canonical English."""
        return f"{_PLACE_TEXT[self.place]} is {a_(self.subject.text())}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"place": self.place, "subject": self.subject.to_json()}


@dataclass(frozen=True)
class AllSame:
    """Every block has the same attribute ("all the same colour")."""

    attribute: Attribute
    kind: str = "all_same"

    def text(self) -> str:
        """Canonical English."""
        return f"all blocks have the same {self.attribute}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"attribute": self.attribute}


@dataclass(frozen=True)
class AllDifferent:
    """No two blocks have the same attribute ("every block a different colour")."""

    attribute: Attribute
    kind: str = "all_different"

    def text(self) -> str:
        """Canonical English."""
        return f"every block has a different {self.attribute}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"attribute": self.attribute}


@dataclass(frozen=True)
class Near:
    """Every block of `subject` shares a face with a block of one of `others`."""

    subject: Kind
    others: tuple[Kind, ...]
    kind: str = "near"

    def text(self) -> str:
        """Canonical English."""
        return f"every {self.subject.text()} is next to a {_kinds_text(self.others)}"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"subject": self.subject.to_json(), "others": [k.to_json() for k in self.others]}


@dataclass(frozen=True)
class BaseWidth:
    """The structure's bottom layer is `n` blocks wide (its size is chosen so)."""

    n: int
    kind: str = "base_width"

    def text(self) -> str:
        """Canonical English."""
        return f"the bottom layer is {number_text(self.n)} blocks wide"

    def args(self) -> dict[str, object]:
        """Arguments for RESULT.json."""
        return {"n": self.n}


def base_width_of(cells: Sequence[tuple[int, int, int]]) -> int:
    """How many cells wide the lowest layer is (its longer horizontal extent)."""
    if not cells:
        return 0
    low = min(c[2] for c in cells)
    xs = [c[0] for c in cells if c[2] == low]
    ys = [c[1] for c in cells if c[2] == low]
    return max(max(xs) - min(xs), max(ys) - min(ys)) + 1


Constraint = (
    SameAsNeighbour
    | AdjacentDiffer
    | NeighbourImplies
    | NotNear
    | Alternating
    | CountOf
    | Only
    | NoneOf
    | Rest
    | Total
    | SameSizeAs
    | Position
    | AllSame
    | AllDifferent
    | Near
    | BaseWidth
)
SIZE_CONSTRAINTS = (Total, SameSizeAs, BaseWidth)
DERIVED_SIZES = (Total, BaseWidth)


def constraint_json(c: Constraint) -> dict[str, object]:
    """{"kind": ..., "text": ..., "args": {...}} for RESULT.json."""
    return {"kind": c.kind, "text": c.text(), "args": c.args()}


def kinds_of(c: Constraint) -> tuple[Kind, ...]:
    """Every block kind a constraint mentions (to validate colour words)."""
    if isinstance(c, NeighbourImplies):
        return (c.condition, c.consequence)
    if isinstance(c, (NotNear, Rest, Near)):
        return (c.subject, *c.others)
    if isinstance(c, Alternating):
        return c.values
    if isinstance(c, (CountOf, Only, NoneOf, SameSizeAs, Position)):
        return (c.subject,)
    return ()

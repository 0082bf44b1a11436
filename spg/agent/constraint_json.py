"""Constraints as JSON data -> typed constraint objects (pydantic validation, never evaluated).

The JSON shape is the one RESULT.json writes (`constraint_json`): ``{"kind": K, "args": {...}}``
with `kind` one of `KIND_NAMES`, and a block kind as ``{"color": C | null, "shape": S | null}``.
A reader that is not our grammar (an LLM, spg.llm.reading) answers in this shape; pydantic
checks every field (unknown kinds, unknown or missing fields, wrong types and values are refused
with the field's path), then each item becomes one of the dataclasses of spg.agent.constraints.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError

from spg.agent.constraints import (
    AdjacentDiffer,
    AllDifferent,
    AllSame,
    Alternating,
    BaseWidth,
    Constraint,
    CountOf,
    Kind,
    Near,
    NeighbourImplies,
    NoneOf,
    NotNear,
    Only,
    Position,
    Rest,
    SameAsNeighbour,
    SameSizeAs,
    Total,
)
from spg.core.errors import BadInputError

Direction = Literal["left", "right", "front", "back", "top", "below"]
AttributeName = Literal["color", "shape"]
ShapeName = Literal["cube", "dice", "lego"]


class ConstraintDataError(BadInputError):
    """Constraint data that is not a valid constraint (exit 2); the message names the field."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class KindData(_Strict):
    """A block kind: a colour word, a shape, or both (null = any)."""

    color: str | None = None
    shape: ShapeName | None = None

    def typed(self) -> Kind:
        """The Kind."""
        return Kind(self.color, self.shape)


class NeighbourArgs(_Strict):
    attribute: AttributeName
    direction: Direction
    same: bool = True


class AttributeArgs(_Strict):
    attribute: AttributeName


class ImpliesArgs(_Strict):
    position: Direction
    condition: KindData
    consequence: KindData


class NotNearArgs(_Strict):
    subject: KindData
    others: list[KindData] = Field(min_length=1)


class AlternatingArgs(_Strict):
    attribute: AttributeName
    values: list[KindData] = Field(default_factory=list)


class CountArgs(_Strict):
    op: Literal["exactly", "at least", "at most"]
    n: int = Field(ge=0, le=100)
    subject: KindData


class SubjectArgs(_Strict):
    subject: KindData


class RestArgs(_Strict):
    subject: KindData
    others: list[KindData] = Field(min_length=1)


class TotalArgs(_Strict):
    n: int = Field(ge=1, le=100)


class PositionArgs(_Strict):
    place: Literal["first", "last", "middle", "bottom", "top"]
    subject: KindData


class SameSizeArgs(_Strict):
    concept: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    subject: KindData


class NeighbourData(_Strict):
    kind: Literal["neighbour"]
    args: NeighbourArgs

    def typed(self) -> Constraint:
        a = self.args
        return SameAsNeighbour(a.attribute, a.direction, a.same)


class AdjacentDifferData(_Strict):
    kind: Literal["adjacent_differ"]
    args: AttributeArgs

    def typed(self) -> Constraint:
        return AdjacentDiffer(self.args.attribute)


class ImpliesData(_Strict):
    kind: Literal["neighbour_implies"]
    args: ImpliesArgs

    def typed(self) -> Constraint:
        a = self.args
        return NeighbourImplies(a.position, a.condition.typed(), a.consequence.typed())


class NotNearData(_Strict):
    kind: Literal["not_near"]
    args: NotNearArgs

    def typed(self) -> Constraint:
        return NotNear(self.args.subject.typed(), tuple(k.typed() for k in self.args.others))


class AlternatingData(_Strict):
    kind: Literal["alternating"]
    args: AlternatingArgs

    def typed(self) -> Constraint:
        return Alternating(self.args.attribute, tuple(k.typed() for k in self.args.values))


class CountData(_Strict):
    kind: Literal["count"]
    args: CountArgs

    def typed(self) -> Constraint:
        a = self.args
        return CountOf(a.op, a.n, a.subject.typed())


class OnlyData(_Strict):
    kind: Literal["only"]
    args: SubjectArgs

    def typed(self) -> Constraint:
        return Only(self.args.subject.typed())


class NoneData(_Strict):
    kind: Literal["none"]
    args: SubjectArgs

    def typed(self) -> Constraint:
        return NoneOf(self.args.subject.typed())


class RestData(_Strict):
    kind: Literal["rest"]
    args: RestArgs

    def typed(self) -> Constraint:
        return Rest(self.args.subject.typed(), tuple(k.typed() for k in self.args.others))


class TotalData(_Strict):
    kind: Literal["total"]
    args: TotalArgs

    def typed(self) -> Constraint:
        return Total(self.args.n)


class SameSizeData(_Strict):
    kind: Literal["same_size"]
    args: SameSizeArgs

    def typed(self) -> Constraint:
        return SameSizeAs(self.args.concept, self.args.subject.typed())


class PositionData(_Strict):
    kind: Literal["position"]
    args: PositionArgs

    def typed(self) -> Constraint:
        return Position(self.args.place, self.args.subject.typed())


class AllSameData(_Strict):
    kind: Literal["all_same"]
    args: AttributeArgs

    def typed(self) -> Constraint:
        return AllSame(self.args.attribute)


class AllDifferentData(_Strict):
    kind: Literal["all_different"]
    args: AttributeArgs

    def typed(self) -> Constraint:
        return AllDifferent(self.args.attribute)


class NearData(_Strict):
    kind: Literal["near"]
    args: NotNearArgs

    def typed(self) -> Constraint:
        return Near(self.args.subject.typed(), tuple(k.typed() for k in self.args.others))


class BaseWidthData(_Strict):
    kind: Literal["base_width"]
    args: TotalArgs

    def typed(self) -> Constraint:
        return BaseWidth(self.args.n)


ConstraintData = Annotated[
    (
        NeighbourData
        | AdjacentDifferData
        | ImpliesData
        | NotNearData
        | AlternatingData
        | CountData
        | OnlyData
        | NoneData
        | RestData
        | TotalData
        | SameSizeData
        | PositionData
        | AllSameData
        | AllDifferentData
        | NearData
        | BaseWidthData
    ),
    Field(discriminator="kind"),
]
KIND_NAMES: tuple[str, ...] = (
    "neighbour",
    "adjacent_differ",
    "neighbour_implies",
    "not_near",
    "alternating",
    "count",
    "only",
    "none",
    "rest",
    "total",
    "same_size",
    "position",
    "all_same",
    "all_different",
    "near",
    "base_width",
)
_ITEMS: TypeAdapter[list[ConstraintData]] = TypeAdapter(list[ConstraintData])


def validation_message(err: ValidationError, prefix: str = "") -> str:
    """'field constraints.0.kind: unknown constraint kind 'x' (known: ...)' for the first error."""
    first = err.errors()[0]
    loc = [str(x) for x in first["loc"]]
    # pydantic puts the union member's tag in the path ("0.count.args.n"): drop it
    loc = [x for x in loc if x not in KIND_NAMES]
    where = ".".join([prefix, *loc] if prefix else loc) or "(top level)"
    if first["type"] == "union_tag_invalid":
        tag = first.get("ctx", {}).get("tag", "?")
        return f"field {where}.kind: unknown constraint kind {tag!r} (known: {', '.join(KIND_NAMES)})"
    if first["type"] == "union_tag_not_found":
        return f"field {where}.kind: missing (known kinds: {', '.join(KIND_NAMES)})"
    return f"field {where}: {first['msg']}"


def constraints_from_json(items: object, prefix: str = "constraints") -> list[Constraint]:
    """Typed constraints of JSON data (a list of {"kind", "args"}); ConstraintDataError names the field."""
    try:
        parsed = _ITEMS.validate_python(items)
    except ValidationError as err:
        raise ConstraintDataError(validation_message(err, prefix)) from None
    return [p.typed() for p in parsed]

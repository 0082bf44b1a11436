"""The primitives of the SPG language in one table: name, parameters, keyword aliases, implementation,
and what the planner and the synthesiser need of each.

The validator (spg.lang.program) reads the names from here, the interpreter (spg.lang.interpreter)
the parameters, aliases and implementations, as DreamCoder keeps its `Primitive(...)` list. Each
implementation takes the running interpreter first, then the call's arguments under their canonical
parameter names; it changes the interpreter's head, head stack, trace and placements.

A primitive the planner plans with names its grounded action (`action`, a class of
spg.core.types.Action); that action then needs a transition in spg.plan.abstract_model
(`AbstractModel.apply`), a token in spg.generalize.tokens (`canonical_tokens`) and its statement in
spg.generalize.emit; `policy` says whether pi (spg.core.movers.POLICY_ACTIONS) may propose it.
tests/lang/test_primitive_checklist.py enforces all of it for every row; docs/extending.md is the
checklist for adding one.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

from spg.core.types import Direction, KeepAtHead, MoveHead, PlacementRecord, ResetHead, StoreHead
from spg.lang.errors import ExecutionError

if TYPE_CHECKING:
    from spg.lang.interpreter import Interpreter


class ObjSet:
    """An ordered, shared, consumable set of object ids (keep_at_head pops from the front)."""

    __slots__ = ("ids",)

    def __init__(self, ids: Sequence[int]) -> None:
        self.ids = list(ids)

    def __repr__(self) -> str:
        return f"ObjSet({self.ids})"


@dataclass(frozen=True)
class Primitive:
    """One primitive.

    name: what programs call it. params: its canonical parameter names, in positional order.
    aliases: further keyword names accepted for a parameter (alias -> canonical name).
    impl: the implementation, called as impl(interpreter, *args, **kwargs_by_canonical_name).
    doc: one line on what it does.
    action: the grounded action class (spg.core.types) the planner plans this primitive as; None
    when the planner never plans it (it is only written in programs). policy: whether pi may
    propose it (its actions are in spg.core.movers.POLICY_ACTIONS).
    """

    name: str
    params: tuple[str, ...]
    impl: Callable[..., Any]
    aliases: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    doc: str = ""
    action: type | None = None
    policy: bool = False

    def keywords(self, kwargs: Mapping[str, Any]) -> dict[str, Any]:
        """The call's keyword arguments under canonical names; ExecutionError on an unknown one."""
        out = {}
        for key, value in kwargs.items():
            target = key if key in self.params else self.aliases.get(key)
            if target is None:
                raise ExecutionError(f"{self.name} has no parameter {key!r}")
            out[target] = value
        return out


def _filter(it: Interpreter, color: Any = None, shape: Any = None) -> ObjSet:
    return ObjSet(it.selector(it.builder.objects(), color, shape))


def _move_head(it: Interpreter, direction: Any) -> None:
    try:
        d = direction if isinstance(direction, Direction) else Direction.parse(str(direction))
    except ValueError as err:
        it.fail(str(err))
    it.head = it.builder.move_head(it.head, d)
    it.trace.append(f"move_head('{d.value}')")


def _assign_head(it: Interpreter, obj: Any) -> None:
    if isinstance(obj, ObjSet):
        if not obj.ids:
            it.fail("assign_head: the object set is empty")
        obj = obj.ids[0]
    it.head = it.builder.object_position(it.int_value(obj, "assign_head"))
    it.trace.append(f"assign_head({obj})")


def _keep_at_head(it: Interpreter, obj: Any) -> None:
    if not isinstance(obj, ObjSet):
        it.fail("keep_at_head needs an object set, e.g. keep_at_head(obj=objects)")
    if not obj.ids:
        it.fail("keep_at_head: the object set is empty (too few matching blocks in the scene)")
    obj_id = obj.ids.pop(0)
    outcome = it.builder.place(obj_id, it.head)
    it.placements.append(PlacementRecord(obj_id, it.head, outcome.final, outcome.supported, outcome.reason))
    it.trace.append(f"keep_at_head({obj_id})")
    if not outcome.supported and it.config.stop_on_unsupported:
        it.fail(f"block {obj_id} placed at an unsupported position ({outcome.reason})")


def _store_head(it: Interpreter) -> None:
    it.stack.append(it.head)
    it.trace.append("store_head()")


def _reset_head(it: Interpreter) -> None:
    if not it.stack:
        it.fail("reset_head with an empty head stack")
    it.head = it.stack.pop()
    it.trace.append("reset_head()")


_OBJECT_ALIASES = MappingProxyType({"object": "obj", "objects": "obj"})

PRIMITIVE_TABLE: tuple[Primitive, ...] = (
    Primitive(
        "filter",
        ("color", "shape"),
        _filter,
        MappingProxyType({"colour": "color", "concept": "color"}),
        "the scene's objects of a colour and shape ('any' matches all), as a consumable set",
    ),
    Primitive(
        "move_head",
        ("direction",),
        _move_head,
        MappingProxyType({"dir": "direction"}),
        "move the head one block edge (or what the plugged-in head mover says) in a direction",
        action=MoveHead,
        policy=True,
    ),
    Primitive("assign_head", ("obj",), _assign_head, _OBJECT_ALIASES, "put the head on an object"),
    Primitive(
        "keep_at_head",
        ("obj",),
        _keep_at_head,
        _OBJECT_ALIASES,
        "place the set's next object at the head",
        action=KeepAtHead,
        policy=True,
    ),
    Primitive(
        "store_head", (), _store_head, doc="push the head position on the head stack", action=StoreHead
    ),
    Primitive(
        "reset_head", (), _reset_head, doc="pop the head position from the head stack", action=ResetHead
    ),
)
PRIMITIVES_BY_NAME: Mapping[str, Primitive] = MappingProxyType({p.name: p for p in PRIMITIVE_TABLE})

# Integer builtins a program may call (positional arguments only), and `range` for loops.
BUILTIN_FUNCTIONS: Mapping[str, Callable[..., int]] = MappingProxyType({"min": min, "max": max, "abs": abs})
BUILTIN_NAMES: frozenset[str] = frozenset({"range", *BUILTIN_FUNCTIONS})
PRIMITIVE_NAMES: frozenset[str] = frozenset(PRIMITIVES_BY_NAME)

"""The primitives of the SPG language in one table: name, parameters, keyword aliases, implementation,
and what the planner and the synthesiser need of each.

The validator (spg.lang.program) reads the names from here, the interpreter (spg.lang.interpreter)
the parameters, aliases and implementations, as DreamCoder keeps its `Primitive(...)` list. Each
implementation takes the running interpreter first, then the call's arguments under their canonical
parameter names; it changes the interpreter's head, head stack, trace and placements.

A primitive the planner plans with carries a `Planning` (spg.lang.planning): its grounded action
class, the actions the search tries, its abstract transition, its tokens, whether it places blocks
and whether pi proposes it. The planner, the synthesiser and emission find all of it from the row
(`planned(action)`), so a primitive is added from outside the package by `register_primitive`
(or `registered_primitive`, a context manager that removes it again). PRIMITIVE_TABLE is the
built-in table; `primitive_table()` and PRIMITIVES_BY_NAME are the live one, registrations
included. tests/lang/test_primitive_checklist.py holds every row to its entry;
docs/extending.md is the recipe.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Callable, Iterator, Mapping, Sequence

from spg.core.errors import SpgError
from spg.core.types import Direction, KeepAtHead, MoveHead, PlacementRecord, ResetHead, StoreHead
from spg.lang import planning as pl
from spg.lang.errors import ExecutionError
from spg.lang.planning import Planning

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
    planning: how the planner plans it and the synthesiser writes it back (spg.lang.planning);
    None when the planner never plans it (it is only written in programs, like filter).
    """

    name: str
    params: tuple[str, ...]
    impl: Callable[..., Any]
    aliases: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    doc: str = ""
    planning: Planning | None = None

    @property
    def action(self) -> type | None:
        """The grounded action class the planner plans this primitive as (None: never planned)."""
        return self.planning.action if self.planning is not None else None

    @property
    def policy(self) -> bool:
        """Whether pi may propose it (its actions are spg.core.movers.POLICY_ACTIONS)."""
        return self.planning is not None and self.planning.policy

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
        planning=Planning(
            MoveHead,
            tuple(MoveHead(d) for d in Direction),
            pl.move_transition,
            pl.move_tokens,
            policy=True,
            pruned_offer=False,
        ),
    ),
    Primitive("assign_head", ("obj",), _assign_head, _OBJECT_ALIASES, "put the head on an object"),
    Primitive(
        "keep_at_head",
        ("obj",),
        _keep_at_head,
        _OBJECT_ALIASES,
        "place the set's next object at the head",
        planning=Planning(
            KeepAtHead,
            (KeepAtHead(),),
            pl.keep_transition,
            pl.keep_tokens,
            places=True,
            policy=True,
            pruned_offer=False,
        ),
    ),
    Primitive(
        "store_head",
        (),
        _store_head,
        doc="push the head position on the head stack",
        planning=Planning(
            StoreHead, (StoreHead(),), pl.store_transition, pl.store_tokens, pruned_offer=False
        ),
    ),
    Primitive(
        "reset_head",
        (),
        _reset_head,
        doc="pop the head position from the head stack",
        planning=Planning(
            ResetHead, (ResetHead(),), pl.reset_transition, pl.reset_tokens, pruned_offer=False
        ),
    ),
)

# Integer builtins a program may call (positional arguments only), and `range` for loops.
BUILTIN_FUNCTIONS: Mapping[str, Callable[..., int]] = MappingProxyType({"min": min, "max": max, "abs": abs})
BUILTIN_NAMES: frozenset[str] = frozenset({"range", *BUILTIN_FUNCTIONS})
PRIMITIVE_NAMES: frozenset[str] = frozenset(p.name for p in PRIMITIVE_TABLE)  # the built-in ones

# ----- the live table: the built-in rows and the registered ones -----

_LIVE: dict[str, Primitive] = {p.name: p for p in PRIMITIVE_TABLE}
_BY_ACTION: dict[type, Primitive] = {p.planning.action: p for p in PRIMITIVE_TABLE if p.planning is not None}
PRIMITIVES_BY_NAME: Mapping[str, Primitive] = MappingProxyType(_LIVE)  # a live view


class PrimitiveError(SpgError):
    """A primitive cannot be registered (or unregistered): one line naming it and what is wrong."""


def primitive_table() -> tuple[Primitive, ...]:
    """Every primitive now known, the built-in ones first, then the registered ones in order."""
    return tuple(_LIVE.values())


def planned_primitives() -> tuple[Primitive, ...]:
    """The primitives the planner plans with, in table order."""
    return tuple(p for p in _LIVE.values() if p.planning is not None)


def planned(action: object) -> Planning:
    """The planning entry of a grounded action's primitive; TypeError for an action no row plans."""
    p = _BY_ACTION.get(type(action))
    if p is None or p.planning is None:
        raise TypeError(f"unknown action {action!r} (no primitive plans it)")
    return p.planning


def primitive_actions(*, pruned: bool = False) -> tuple[Any, ...]:
    """The grounded primitive actions the search tries, in table order.

    pruned: only those offered beside pi's proposal in a pruned search (`Planning.pruned_offer`).
    """
    return tuple(
        a
        for p in planned_primitives()
        if p.planning is not None and (p.planning.pruned_offer or not pruned)
        for a in p.planning.instances
    )


def _check(p: Primitive) -> None:
    """PrimitiveError unless the row can join the live table."""
    where = f"primitive {p.name!r}"
    if not p.name.isidentifier() or p.name.startswith("__"):
        raise PrimitiveError(f"{where}: the name must be a plain identifier")
    if p.name in _LIVE or p.name in BUILTIN_NAMES:
        raise PrimitiveError(f"{where}: the name is taken (a primitive or builtin of that name exists)")
    if not callable(p.impl):
        raise PrimitiveError(f"{where}: impl must be callable as impl(interpreter, *args)")
    plan = p.planning
    if plan is None:
        return
    if plan.transition is None or not callable(plan.transition):
        raise PrimitiveError(
            f"{where}: planned as {plan.action.__name__} but has no abstract transition "
            "(Planning.transition: (model, state, action) -> outcome or None)"
        )
    if plan.tokens is not None and not callable(plan.tokens):
        raise PrimitiveError(f"{where}: Planning.tokens must be callable (sink, action) -> None, or None")
    if plan.action in _BY_ACTION:
        raise PrimitiveError(
            f"{where}: {plan.action.__name__} is already {_BY_ACTION[plan.action].name}'s action"
        )
    if plan.policy:
        raise PrimitiveError(
            f"{where}: policy=True is for the built-in primitives only (pi's output layer follows "
            "spg.core.movers.POLICY_ACTIONS); leave it False and the pruned search offers it (pruned_offer)"
        )
    if not plan.instances:
        raise PrimitiveError(f"{where}: Planning.instances is empty (the search would never try it)")
    for a in plan.instances:
        if type(a) is not plan.action or not str(a).startswith(f"{p.name}("):
            raise PrimitiveError(
                f"{where}: instance {a!r} must be a {plan.action.__name__} whose str() calls {p.name}(...)"
            )


def register_primitive(p: Primitive) -> None:
    """Add a primitive to the live table (the validator, interpreter, planner and synthesiser see it).

    PrimitiveError, naming the primitive and the field, when the row is incomplete or collides.
    """
    _check(p)
    _LIVE[p.name] = p
    if p.planning is not None:
        _BY_ACTION[p.planning.action] = p


def unregister_primitive(name: str) -> None:
    """Remove a registered primitive; PrimitiveError for a built-in or unknown one."""
    if name in PRIMITIVE_NAMES:
        raise PrimitiveError(f"primitive {name!r}: a built-in primitive cannot be unregistered")
    p = _LIVE.pop(name, None)
    if p is None:
        raise PrimitiveError(f"primitive {name!r}: not registered")
    if p.planning is not None:
        _BY_ACTION.pop(p.planning.action, None)


@contextmanager
def registered_primitive(p: Primitive) -> Iterator[Primitive]:
    """Register `p` for the duration of a with-block, and remove it again (even on an error)."""
    register_primitive(p)
    try:
        yield p
    finally:
        unregister_primitive(p.name)

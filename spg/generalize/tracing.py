"""Oracle plans from known programs: the grounded action sequence a perfect planner would find.

`macro_plan` runs a concept and records its top-level steps; calls to concepts named in `macros`
become `MakeConcept` actions, other concept calls are inlined between store_head/reset_head
(the head restore of a call). Used to test the generaliser without a planner.
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping, Sequence

from spg.core.types import Action, Direction, KeepAtHead, MakeConcept, MoveHead, Plan, ResetHead, StoreHead
from spg.lang import ConceptDef, Interpreter, parse_call
from spg.lang.interpreter import bind_arguments
from spg.world.lattice import Cell, LatticeBuilder


class _TracingInterpreter(Interpreter):
    """An interpreter that records the plan actions of the traced (depth-1) program."""

    def __init__(
        self, concepts: Mapping[str, ConceptDef], builder: LatticeBuilder, macros: frozenset[str]
    ) -> None:
        """Trace on `builder`; calls to `macros` are recorded as macro actions."""
        super().__init__(concepts, builder)
        self.macros = macros
        self.actions: list[Action] = []
        self.quiet = 0

    def _invoke(self, name: str, args: list[Any], kwargs: dict[str, Any]) -> Any:
        """Record the call as a plan action when it belongs to the traced level, then run it."""
        recording = self.quiet == 0 and self.depth >= 1
        if not recording:
            return super()._invoke(name, args, kwargs)
        if name == "move_head":
            value = args[0] if args else next(iter(kwargs.values()))
            self.actions.append(MoveHead(Direction.parse(str(value))))
        elif name == "keep_at_head":
            self.actions.append(KeepAtHead())
        elif name == "store_head":
            self.actions.append(StoreHead())
        elif name == "reset_head":
            self.actions.append(ResetHead())
        elif name in self.concepts:
            if name in self.macros:
                # bound as the call binds them: in the macro's parameter order, not the call's
                bound = bind_arguments(self.concepts[name], args, kwargs, self.fail)
                sizes = [
                    v
                    for v in (bound[p] for p in self.concepts[name].size_params)
                    if isinstance(v, int) and not isinstance(v, bool)
                ]
                self.actions.append(MakeConcept(name, sizes[0], tuple(sizes) if len(sizes) > 1 else ()))
                self.quiet += 1
                try:
                    return super()._invoke(name, args, kwargs)
                finally:
                    self.quiet -= 1
            self.actions.append(StoreHead())
            out = super()._invoke(name, args, kwargs)
            self.actions.append(ResetHead())
            return out
        return super()._invoke(name, args, kwargs)


def macro_plan(
    concepts: Mapping[str, ConceptDef],
    name: str,
    sizes: Sequence[int],
    macros: Iterable[str] = (),
    edge: float = 0.05,
) -> Plan:
    """The plan of `name(sizes)`: top-level steps, calls to `macros` as macro actions."""
    builder = LatticeBuilder.unlimited(edge)
    interp = _TracingInterpreter(concepts, builder, frozenset(macros) - {name})
    args = ", ".join(str(s) for s in sizes)
    trace = interp.run(parse_call(f"{name}({args}, filter('any', 'any'))", concepts))
    n = len(trace.placements)
    return Plan(tuple(interp.actions), float(n), n, n)


def placed_cells(
    concepts: Mapping[str, ConceptDef], name: str, sizes: Sequence[int], edge: float = 0.05
) -> list[Cell]:
    """Lattice cells (relative to the start) that `name(sizes)` fills, in placement order."""
    builder = LatticeBuilder.unlimited(edge)
    args = ", ".join(str(s) for s in sizes)
    Interpreter(concepts, builder).run(parse_call(f"{name}({args}, filter('any', 'any'))", concepts))
    return list(builder.order)


def cells_plan(cells: Sequence[Cell]) -> Plan | None:
    """A primitive plan placing blocks at the cells in order by head moves alone (None if a move goes down)."""
    actions: list[Action] = []
    here: Cell = (0, 0, 0)
    for cell in cells:
        d = [c - h for c, h in zip(cell, here)]
        if d[2] < 0:
            return None
        for axis, (pos, neg) in enumerate(
            (
                (Direction.RIGHT, Direction.LEFT),
                (Direction.BACK, Direction.FRONT),
                (Direction.TOP, Direction.TOP),
            )
        ):
            actions.extend([MoveHead(pos if d[axis] > 0 else neg)] * abs(d[axis]))
        actions.append(KeepAtHead())
        here = cell
    return Plan(tuple(actions), float(len(cells)), len(cells), len(cells))

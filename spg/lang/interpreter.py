"""The SPG interpreter: walks validated program ASTs over a Builder, with a step limit."""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

from spg.core.types import Direction, ExecutionTrace, PlacementRecord, Vec3
from spg.lang.builder import Builder, ObjectInfo
from spg.lang.errors import ExecutionError
from spg.lang.program import CallExpr, ConceptDef

ANY_WORDS = frozenset({None, "", "any", "block", "blocks", "object", "objects"})
OBJECT_KEYWORDS = frozenset({"obj", "objs", "objects", "object_set", "blocks", "objset"})


class ObjSet:
    """An ordered, shared, consumable set of object ids (keep_at_head pops from the front)."""

    __slots__ = ("ids",)

    def __init__(self, ids: Sequence[int]) -> None:
        self.ids = list(ids)

    def __repr__(self) -> str:
        return f"ObjSet({self.ids})"


Selector = Callable[[Sequence[ObjectInfo], Any, Any], list[int]]


def symbolic_filter(objects: Sequence[ObjectInfo], color: Any, shape: Any) -> list[int]:
    """filter(color, shape) over symbolic attributes; 'any'/None matches everything."""

    def ok(value: str, want: Any) -> bool:
        return want in ANY_WORDS or value == want or (want == "die" and value == "dice")

    return [o.id for o in objects if ok(o.color, color) and ok(o.shape, shape)]


@dataclass
class _Frame:
    """Local variables of one concept activation."""

    names: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class InterpreterConfig:
    """Limits of one execution."""

    max_steps: int = 200_000
    max_depth: int = 32
    stop_on_unsupported: bool = False


class Interpreter:
    """Executes concept calls on a Builder; the head is restored after every concept call."""

    def __init__(
        self,
        concepts: Mapping[str, ConceptDef],
        builder: Builder,
        config: InterpreterConfig = InterpreterConfig(),
        selector: Selector = symbolic_filter,
    ) -> None:
        self.concepts = dict(concepts)
        self.builder = builder
        self.config = config
        self.selector = selector
        self.head: Vec3 = builder.start_head()
        self.stack: list[Vec3] = []
        self.steps = 0
        self.depth = 0
        self.trace: list[str] = []
        self.placements: list[PlacementRecord] = []
        self._line: int | None = None

    # ----- entry points -----
    def run(self, call: CallExpr) -> ExecutionTrace:
        """Execute a top-level call and return the trace of primitives and placements."""
        self.eval(call.node, _Frame())
        return ExecutionTrace(tuple(self.trace), tuple(self.placements))

    def call_concept(self, name: str, args: Sequence[Any], kwargs: Mapping[str, Any] | None = None) -> None:
        """Call a concept with already evaluated arguments (used by planners)."""
        self._invoke(name, list(args), dict(kwargs or {}))

    # ----- helpers -----
    def _tick(self, node: ast.AST | None = None) -> None:
        self.steps += 1
        if node is not None and hasattr(node, "lineno"):
            self._line = node.lineno
        if self.steps > self.config.max_steps:
            raise ExecutionError(
                f"step limit of {self.config.max_steps} exceeded (runaway loop?)", self._line
            )

    def fail(self, message: str) -> None:
        raise ExecutionError(message, self._line)

    # ----- statements -----
    def exec_block(self, stmts: list[ast.stmt], frame: _Frame) -> bool:
        """Run statements; True when a `return` was hit."""
        for s in stmts:
            self._tick(s)
            if isinstance(s, ast.Expr):
                if isinstance(s.value, ast.Call):
                    self.eval(s.value, frame)
            elif isinstance(s, ast.For):
                args = [self._int(self.eval(a, frame), "range") for a in s.iter.args]  # type: ignore[attr-defined]
                for value in range(*args):
                    self._tick(s)
                    frame.names[s.target.id] = value  # type: ignore[attr-defined]
                    if self.exec_block(s.body, frame):
                        return True
            elif isinstance(s, ast.If):
                if self.exec_block(s.body if self.eval(s.test, frame) else s.orelse, frame):
                    return True
            elif isinstance(s, ast.Assign):
                frame.names[s.targets[0].id] = self.eval(s.value, frame)  # type: ignore[attr-defined]
            elif isinstance(s, ast.AugAssign):
                name = s.target.id  # type: ignore[attr-defined]
                frame.names[name] = self._binop(s.op, frame.names[name], self.eval(s.value, frame))
            elif isinstance(s, ast.Return):
                return True
        return False

    # ----- expressions -----
    def eval(self, e: ast.expr, frame: _Frame) -> Any:
        """Evaluate one validated expression."""
        if isinstance(e, ast.Constant):
            return e.value
        if isinstance(e, ast.Name):
            if e.id not in frame.names:
                self.fail(f"name {e.id!r} has no value here")
            return frame.names[e.id]
        if isinstance(e, ast.BinOp):
            return self._binop(e.op, self.eval(e.left, frame), self.eval(e.right, frame))
        if isinstance(e, ast.UnaryOp):
            v = self.eval(e.operand, frame)
            if isinstance(e.op, ast.Not):
                return not v
            v = self._int(v, "unary operator")
            return -v if isinstance(e.op, ast.USub) else v
        if isinstance(e, ast.Compare):
            left = self.eval(e.left, frame)
            for op, right_node in zip(e.ops, e.comparators):
                right = self.eval(right_node, frame)
                if not _compare(op, left, right):
                    return False
                left = right
            return True
        if isinstance(e, ast.BoolOp):
            is_and = isinstance(e.op, ast.And)
            value: Any = is_and
            for x in e.values:
                value = self.eval(x, frame)
                if bool(value) != is_and:
                    return value
            return value
        if isinstance(e, ast.IfExp):
            return self.eval(e.body if self.eval(e.test, frame) else e.orelse, frame)
        if isinstance(e, ast.Call):
            self._tick(e)
            name = e.func.id  # type: ignore[attr-defined]
            args = [self.eval(a, frame) for a in e.args]
            kwargs = {kw.arg: self.eval(kw.value, frame) for kw in e.keywords}
            return self._invoke(name, args, kwargs)  # type: ignore[arg-type]
        self.fail(f"cannot evaluate {type(e).__name__}")

    def _binop(self, op: ast.operator, a: Any, b: Any) -> int:
        a, b = self._int(a, "arithmetic"), self._int(b, "arithmetic")
        if isinstance(op, ast.Add):
            return a + b
        if isinstance(op, ast.Sub):
            return a - b
        if isinstance(op, ast.Mult):
            if abs(a) > 10**6 or abs(b) > 10**6:
                self.fail("integer too large")
            return a * b
        if b == 0:
            self.fail("division by zero")
        return a // b if isinstance(op, ast.FloorDiv) else a % b

    def _int(self, v: Any, what: str) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(f"{what} needs an integer, got {type(v).__name__}")
        return v

    # ----- calls -----
    def _invoke(self, name: str, args: list[Any], kwargs: dict[str, Any]) -> Any:
        prim = getattr(self, f"_p_{name}", None)
        if prim is not None:
            return prim(*args, **kwargs) if not kwargs else prim(*args, **_prim_kwargs(name, kwargs))
        if name in ("min", "max", "abs"):
            if kwargs:
                self.fail(f"{name} takes no keyword arguments")
            nums = [self._int(a, name) for a in args]
            return {"min": min, "max": max, "abs": lambda x: abs(x)}[name](*nums)
        concept = self.concepts.get(name)
        if concept is None:
            self.fail(f"unknown concept {name!r}")
        bound = _bind(concept, args, kwargs, self.fail)
        if self.depth >= self.config.max_depth:
            self.fail(f"recursion deeper than {self.config.max_depth} calls")
        saved = self.head
        self.depth += 1
        try:
            self.exec_block(concept.node.body, _Frame(bound))
        finally:
            self.depth -= 1
            if self.head != saved:
                x, y, z = saved
                self.trace.append(
                    f"restore_head({x:.4f}, {y:.4f}, {z:.4f})  # end of {name}: back where the call began"
                )
            self.head = saved
        return None

    def _p_filter(self, color: Any = None, shape: Any = None) -> ObjSet:
        return ObjSet(self.selector(self.builder.objects(), color, shape))

    def _p_move_head(self, direction: Any) -> None:
        try:
            d = direction if isinstance(direction, Direction) else Direction.parse(str(direction))
        except ValueError as err:
            self.fail(str(err))
        self.head = self.builder.move_head(self.head, d)
        self.trace.append(f"move_head('{d.value}')")

    def _p_assign_head(self, obj: Any) -> None:
        if isinstance(obj, ObjSet):
            if not obj.ids:
                self.fail("assign_head: the object set is empty")
            obj = obj.ids[0]
        self.head = self.builder.object_position(self._int(obj, "assign_head"))
        self.trace.append(f"assign_head({obj})")

    def _p_keep_at_head(self, obj: Any) -> None:
        if not isinstance(obj, ObjSet):
            self.fail("keep_at_head needs an object set, e.g. keep_at_head(obj=objects)")
        if not obj.ids:
            self.fail("keep_at_head: the object set is empty (too few matching blocks in the scene)")
        obj_id = obj.ids.pop(0)
        outcome = self.builder.place(obj_id, self.head)
        rec = PlacementRecord(obj_id, self.head, outcome.final, outcome.supported, outcome.reason)
        self.placements.append(rec)
        self.trace.append(f"keep_at_head({obj_id})")
        if not outcome.supported and self.config.stop_on_unsupported:
            self.fail(f"block {obj_id} placed at an unsupported position ({outcome.reason})")

    def _p_store_head(self) -> None:
        self.stack.append(self.head)
        self.trace.append("store_head()")

    def _p_reset_head(self) -> None:
        if not self.stack:
            self.fail("reset_head with an empty head stack")
        self.head = self.stack.pop()
        self.trace.append("reset_head()")


_PRIM_KW = {
    "filter": {"color": "color", "colour": "color", "shape": "shape", "concept": "color"},
    "move_head": {"dir": "direction", "direction": "direction"},
    "assign_head": {"obj": "obj", "object": "obj", "objects": "obj"},
    "keep_at_head": {"obj": "obj", "object": "obj", "objects": "obj"},
}


def _prim_kwargs(name: str, kwargs: dict[str, Any]) -> dict[str, Any]:
    table = _PRIM_KW.get(name, {})
    out = {}
    for k, v in kwargs.items():
        if k not in table:
            raise ExecutionError(f"{name} has no parameter {k!r}")
        out[table[k]] = v
    return out


def _bind(
    concept: ConceptDef, args: list[Any], kwargs: dict[str, Any], fail: Callable[[str], None]
) -> dict[str, Any]:
    """Bind call arguments; the first (size) parameter also takes any unknown keyword (SPEC §2)."""
    params = concept.params
    if len(args) > len(params):
        fail(f"{concept.name} takes {len(params)} arguments, got {len(args)}")
    bound: dict[str, Any] = dict(zip(params, args))
    for key, value in kwargs.items():
        if key in params:
            target = key
        elif isinstance(value, ObjSet) and key in OBJECT_KEYWORDS:
            target = "objects" if "objects" in params else params[-1]
        else:
            target = params[0]
        if target in bound:
            fail(f"{concept.name}: parameter {target!r} given twice (keyword {key!r})")
        bound[target] = value
    defaults = concept.node.args.defaults
    for param, default in zip(params[len(params) - len(defaults) :], defaults):
        bound.setdefault(param, default.value)  # type: ignore[attr-defined]
    missing = [p for p in params if p not in bound]
    if missing:
        fail(f"{concept.name}: missing argument {missing[0]!r}")
    return bound


def _compare(op: ast.cmpop, a: Any, b: Any) -> bool:
    if isinstance(op, ast.Eq):
        return a == b
    if isinstance(op, ast.NotEq):
        return a != b
    if not (isinstance(a, int) and isinstance(b, int)):
        raise ExecutionError("ordering comparisons need integers")
    if isinstance(op, ast.Lt):
        return a < b
    if isinstance(op, ast.LtE):
        return a <= b
    if isinstance(op, ast.Gt):
        return a > b
    return a >= b

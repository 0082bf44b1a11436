"""The SPG interpreter: walks validated program ASTs over a Builder, with a step limit."""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, NoReturn, Sequence

from spg.core.types import ExecutionTrace, PlacementRecord, Vec3
from spg.lang.builder import Builder, ObjectInfo
from spg.lang.errors import ExecutionError
from spg.lang.primitives import BUILTIN_FUNCTIONS, PRIMITIVES_BY_NAME, ObjSet
from spg.lang.program import CallExpr, ConceptDef

ANY_WORDS = frozenset({None, "", "any", "block", "blocks", "object", "objects"})
OBJECT_KEYWORDS = frozenset({"obj", "objs", "objects", "object_set", "blocks", "objset"})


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

    def fail(self, message: str) -> NoReturn:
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
                assert isinstance(s.iter, ast.Call), "validated: for-loops iterate over range(...)"
                args = [self.int_value(self.eval(a, frame), "range") for a in s.iter.args]
                var = _name_of(s.target)
                for value in range(*args):
                    self._tick(s)
                    frame.names[var] = value
                    if self.exec_block(s.body, frame):
                        return True
            elif isinstance(s, ast.If):
                if self.exec_block(s.body if self.eval(s.test, frame) else s.orelse, frame):
                    return True
            elif isinstance(s, ast.Assign):
                frame.names[_name_of(s.targets[0])] = self.eval(s.value, frame)
            elif isinstance(s, ast.AugAssign):
                name = _name_of(s.target)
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
            v = self.int_value(v, "unary operator")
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
            name = _name_of(e.func)
            args = [self.eval(a, frame) for a in e.args]
            kwargs = {_keyword_of(kw): self.eval(kw.value, frame) for kw in e.keywords}
            return self._invoke(name, args, kwargs)
        self.fail(f"cannot evaluate {type(e).__name__}")

    def _binop(self, op: ast.operator, a: Any, b: Any) -> int:
        a, b = self.int_value(a, "arithmetic"), self.int_value(b, "arithmetic")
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

    def int_value(self, v: Any, what: str) -> int:
        """`v` if it is an integer (not a bool), else ExecutionError naming `what` needed it."""
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(f"{what} needs an integer, got {type(v).__name__}")
        return v

    # ----- calls -----
    def _invoke(self, name: str, args: list[Any], kwargs: dict[str, Any]) -> Any:
        prim = PRIMITIVES_BY_NAME.get(name)
        if prim is not None:
            return prim.impl(self, *args, **prim.keywords(kwargs))
        builtin = BUILTIN_FUNCTIONS.get(name)
        if builtin is not None:
            if kwargs:
                self.fail(f"{name} takes no keyword arguments")
            return builtin(*[self.int_value(a, name) for a in args])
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


def bind_arguments(
    concept: ConceptDef, args: list[Any], kwargs: dict[str, Any], fail: Callable[[str], NoReturn]
) -> dict[str, Any]:
    """Parameter -> value of a call of `concept`, bound exactly as the interpreter binds it."""
    return _bind(concept, args, kwargs, fail)


def _bind(
    concept: ConceptDef, args: list[Any], kwargs: dict[str, Any], fail: Callable[[str], NoReturn]
) -> dict[str, Any]:
    """Bind call arguments; the first (size) parameter also takes any unknown keyword.

    docs/design.md, "The program language" (size binding).
    """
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
        assert isinstance(default, ast.Constant), "validated: defaults are integer constants"
        bound.setdefault(param, default.value)
    missing = [p for p in params if p not in bound]
    if missing:
        fail(f"{concept.name}: missing argument {missing[0]!r}")
    return bound


def _name_of(node: ast.expr) -> str:
    """The identifier of a name node (the validator admits only plain names where this is used)."""
    if not isinstance(node, ast.Name):
        raise ExecutionError(f"expected a plain name, got {type(node).__name__}")
    return node.id


def _keyword_of(kw: ast.keyword) -> str:
    """The name of a keyword argument (the validator rejects `**kwargs`)."""
    if kw.arg is None:
        raise ExecutionError("`**kwargs` is not allowed")
    return kw.arg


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

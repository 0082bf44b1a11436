"""Parse and validate SPG programs: a whitelisted subset of Python syntax, never executed by Python."""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Iterable, NoReturn

from spg.lang.errors import ProgramError
from spg.lang.primitives import BUILTIN_NAMES, PRIMITIVE_NAMES, PRIMITIVES_BY_NAME

PRIMITIVES: frozenset[str] = PRIMITIVE_NAMES  # the built-in ones
BUILTINS: frozenset[str] = BUILTIN_NAMES


class _Reserved:
    """The names a program may call without defining them: the live primitive table and the builtins."""

    def __contains__(self, name: object) -> bool:
        return name in PRIMITIVES_BY_NAME or name in BUILTINS


RESERVED = _Reserved()

_BINOPS = (ast.Add, ast.Sub, ast.Mult, ast.FloorDiv, ast.Mod)
_CMPOPS = (ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE)
_UNOPS = (ast.USub, ast.UAdd, ast.Not)
_FORBIDDEN_WORDS = {
    ast.While: "`while` loops are not allowed (use `for ... in range(...)`)",
    ast.Import: "imports are not allowed",
    ast.ImportFrom: "imports are not allowed",
    ast.Attribute: "attribute access (`a.b`) is not allowed",
    ast.Subscript: "subscripts (`a[i]`) are not allowed",
    ast.Lambda: "lambdas are not allowed",
    ast.With: "`with` is not allowed",
    ast.Try: "`try` is not allowed",
    ast.Global: "`global` is not allowed",
    ast.Nonlocal: "`nonlocal` is not allowed",
    ast.ClassDef: "classes are not allowed",
    ast.Delete: "`del` is not allowed",
    ast.Raise: "`raise` is not allowed",
    ast.Assert: "`assert` is not allowed",
    ast.ListComp: "comprehensions are not allowed",
    ast.GeneratorExp: "comprehensions are not allowed",
    ast.DictComp: "comprehensions are not allowed",
    ast.SetComp: "comprehensions are not allowed",
    ast.AsyncFunctionDef: "async functions are not allowed",
    ast.Await: "`await` is not allowed",
    ast.Yield: "`yield` is not allowed",
    ast.YieldFrom: "`yield` is not allowed",
    ast.Starred: "`*args` is not allowed",
    ast.Div: "`/` is not allowed (sizes are integers: use `//`)",
    ast.Pow: "`**` is not allowed",
    ast.JoinedStr: "f-strings are not allowed",
}


@dataclass(frozen=True)
class ConceptDef:
    """One validated concept: name, parameters (first is the size), and its source text."""

    name: str
    params: tuple[str, ...]
    source: str
    node: ast.FunctionDef = field(compare=False, repr=False, hash=False)

    @property
    def size_params(self) -> tuple[str, ...]:
        """Every parameter but the trailing object set."""
        return self.params[:-1] if len(self.params) > 1 else self.params

    def calls(self) -> frozenset[str]:
        """Names of the other concepts this one calls (walked once per definition, then remembered)."""
        hit = self.__dict__.get("_calls")
        if hit is None:
            hit = frozenset(
                n.func.id
                for n in ast.walk(self.node)
                if isinstance(n, ast.Call) and isinstance(n.func, ast.Name) and n.func.id not in RESERVED
            )
            object.__setattr__(self, "_calls", hit)  # a cache beside the frozen fields (not compared)
        return hit


@dataclass(frozen=True)
class CallExpr:
    """A validated top-level call such as `staircase(5, filter('red', 'cube'))`."""

    text: str
    node: ast.Call = field(compare=False, repr=False, hash=False)

    @property
    def concept(self) -> str:
        """The called concept's name."""
        func = self.node.func
        assert isinstance(func, ast.Name), "parse_call admits only plain-name calls"
        return func.id


class _Validator:
    """Walks one function body checking every node against the whitelist."""

    def __init__(self, source: str, callable_names: frozenset[str]) -> None:
        self.source = source
        self.callable_names = callable_names

    def fail(self, node: ast.AST, message: str) -> NoReturn:
        raise ProgramError(message, getattr(node, "lineno", None), self.source)

    def check_name(self, node: ast.AST, name: str) -> None:
        if name.startswith("__"):
            self.fail(node, f"dunder names such as {name!r} are not allowed")

    def function(self, fn: ast.FunctionDef) -> None:
        self.check_name(fn, fn.name)
        if fn.name in RESERVED:
            self.fail(fn, f"{fn.name!r} is a primitive and cannot be redefined")
        if fn.decorator_list:
            self.fail(fn, "decorators are not allowed")
        a = fn.args
        if a.vararg or a.kwarg or a.kwonlyargs or a.posonlyargs:
            self.fail(fn, "only plain positional parameters are allowed")
        if not a.args:
            self.fail(fn, f"concept {fn.name!r} needs parameters (size..., objects)")
        for d in a.defaults:
            if not (isinstance(d, ast.Constant) and isinstance(d.value, int)):
                self.fail(d, "parameter defaults must be integer constants")
        scope = {arg.arg for arg in a.args}
        for arg in a.args:
            self.check_name(fn, arg.arg)
        self.block(fn.body, scope)

    def block(self, stmts: list[ast.stmt], scope: set[str]) -> None:
        for s in stmts:
            self.statement(s, scope)

    def statement(self, s: ast.stmt, scope: set[str]) -> None:
        if type(s) in _FORBIDDEN_WORDS:
            self.fail(s, _FORBIDDEN_WORDS[type(s)])
        if isinstance(s, ast.FunctionDef):
            self.fail(s, "nested function definitions are not allowed")
        if isinstance(s, ast.For):
            if not isinstance(s.target, ast.Name):
                self.fail(s, "a for-loop variable must be a single name")
            it = s.iter
            if not (isinstance(it, ast.Call) and isinstance(it.func, ast.Name) and it.func.id == "range"):
                self.fail(s, "for-loops must iterate over range(...)")
            if not 1 <= len(it.args) <= 3 or it.keywords:
                self.fail(s, "range takes one to three positional arguments")
            for arg in it.args:
                self.expr(arg, scope)
            if s.orelse:
                self.fail(s, "for-else is not allowed")
            self.check_name(s, s.target.id)
            self.block(s.body, scope | {s.target.id})
            scope.add(s.target.id)
        elif isinstance(s, ast.If):
            self.expr(s.test, scope)
            self.block(s.body, set(scope))
            self.block(s.orelse, set(scope))
        elif isinstance(s, ast.Expr):
            if isinstance(s.value, ast.Constant) and isinstance(s.value.value, str):
                return  # docstring
            if not isinstance(s.value, ast.Call):
                self.fail(s, "a bare expression statement must be a call")
            self.expr(s.value, scope)
        elif isinstance(s, ast.Assign):
            if len(s.targets) != 1 or not isinstance(s.targets[0], ast.Name):
                self.fail(s, "assignments must bind exactly one name")
            self.expr(s.value, scope)
            self.check_name(s, s.targets[0].id)
            scope.add(s.targets[0].id)
        elif isinstance(s, ast.AugAssign):
            if not isinstance(s.target, ast.Name) or not isinstance(s.op, _BINOPS):
                self.fail(s, "unsupported augmented assignment")
            if s.target.id not in scope:
                self.fail(s, f"name {s.target.id!r} is used before it is assigned")
            self.expr(s.value, scope)
        elif isinstance(s, ast.Return):
            if s.value is not None and not (isinstance(s.value, ast.Constant) and s.value.value is None):
                self.fail(s, "concepts return nothing (use a bare `return`)")
        elif isinstance(s, ast.Pass):
            return
        else:
            self.fail(s, f"`{type(s).__name__}` statements are not allowed")

    def expr(self, e: ast.expr, scope: set[str]) -> None:
        if type(e) in _FORBIDDEN_WORDS:
            self.fail(e, _FORBIDDEN_WORDS[type(e)])
        if isinstance(e, ast.Constant):
            if not isinstance(e.value, (int, str, type(None))) or isinstance(e.value, float):
                self.fail(e, f"constant {e.value!r} is not allowed (integers and strings only)")
        elif isinstance(e, ast.Name):
            self.check_name(e, e.id)
            if e.id not in scope:
                if e.id in self.callable_names or e.id in RESERVED:
                    self.fail(e, f"{e.id!r} is a function; call it")
                self.fail(e, f"unknown name {e.id!r}")
        elif isinstance(e, ast.BinOp):
            if type(e.op) in _FORBIDDEN_WORDS:
                self.fail(e, _FORBIDDEN_WORDS[type(e.op)])
            if not isinstance(e.op, _BINOPS):
                self.fail(e, f"operator {type(e.op).__name__} is not allowed")
            self.expr(e.left, scope)
            self.expr(e.right, scope)
        elif isinstance(e, ast.UnaryOp):
            if not isinstance(e.op, _UNOPS):
                self.fail(e, f"operator {type(e.op).__name__} is not allowed")
            self.expr(e.operand, scope)
        elif isinstance(e, ast.Compare):
            if not all(isinstance(op, _CMPOPS) for op in e.ops):
                self.fail(e, "only ==, !=, <, <=, >, >= comparisons are allowed")
            for x in [e.left, *e.comparators]:
                self.expr(x, scope)
        elif isinstance(e, ast.BoolOp):
            for x in e.values:
                self.expr(x, scope)
        elif isinstance(e, ast.IfExp):
            for x in (e.test, e.body, e.orelse):
                self.expr(x, scope)
        elif isinstance(e, ast.Call):
            if not isinstance(e.func, ast.Name):
                self.fail(e, _FORBIDDEN_WORDS.get(type(e.func), "only plain function names can be called"))
            name = e.func.id
            self.check_name(e, name)
            if name == "range":
                self.fail(e, "range(...) may only appear as a for-loop's iterable")
            if name not in RESERVED and name not in self.callable_names:
                self.fail(e, f"unknown function {name!r}")
            for arg in e.args:
                self.expr(arg, scope)
            for kw in e.keywords:
                if kw.arg is None:
                    self.fail(e, "`**kwargs` is not allowed")
                self.check_name(e, kw.arg)
                self.expr(kw.value, scope)
        else:
            self.fail(e, f"`{type(e).__name__}` expressions are not allowed")


def program_name(name: str) -> str:
    """The identifier a concept name is stored and called under: itself, or '_' + it when it is
    not an identifier (Dataset II's reversed diagonals: diagonal_45 -> 54_lanogaid -> _54_lanogaid)."""
    return name if name.isidentifier() else "_" + name


def _parse(text: str, source: str, mode: str) -> ast.AST:
    try:
        return ast.parse(text, filename=source, mode=mode)
    except SyntaxError as err:
        raise ProgramError(f"syntax error: {err.msg}", err.lineno, source) from None


def parse_program(
    text: str, source: str = "<program>", known_concepts: Iterable[str] = ()
) -> tuple[ConceptDef, ...]:
    """Parse a program file into validated concept definitions (nothing is executed)."""
    tree = _parse(text, source, "exec")
    assert isinstance(tree, ast.Module)
    fns: list[ast.FunctionDef] = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            fns.append(node)
        elif (
            isinstance(node, ast.Expr)
            and isinstance(node.value, ast.Constant)
            and isinstance(node.value.value, str)
        ):
            continue
        else:
            reason = _FORBIDDEN_WORDS.get(type(node), f"`{type(node).__name__}` at top level is not allowed")
            raise ProgramError(
                f"{reason}; a program file holds only `def` concept definitions",
                getattr(node, "lineno", None),
                source,
            )
    if not fns:
        raise ProgramError("no concept definitions (`def name(size, objects): ...`) found", None, source)
    names = [fn.name for fn in fns]
    dupes = {n for n in names if names.count(n) > 1}
    if dupes:
        raise ProgramError(f"concept {sorted(dupes)[0]!r} is defined twice", None, source)
    callable_names = frozenset(known_concepts) | frozenset(names)
    validator = _Validator(source, callable_names)
    lines = text.splitlines()
    out = []
    for fn in fns:
        validator.function(fn)
        body = "\n".join(lines[fn.lineno - 1 : fn.end_lineno])
        out.append(ConceptDef(fn.name, tuple(a.arg for a in fn.args.args), body, fn))
    return tuple(out)


def parse_call(text: str, known_concepts: Iterable[str]) -> CallExpr:
    """Parse and validate a top-level call expression such as `tower(5, filter('red', 'cube'))`."""
    tree = _parse(text.strip(), "<call>", "eval")
    assert isinstance(tree, ast.Expression)
    node = tree.body
    if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)):
        raise ProgramError("expected a concept call such as tower(3, filter('red', 'cube'))", None, "<call>")
    known = frozenset(known_concepts)
    if node.func.id not in known:
        hint = ", ".join(sorted(known)) or "none"
        raise ProgramError(f"unknown concept {node.func.id!r} (known: {hint})", None, "<call>")
    _Validator("<call>", known).expr(node, set())
    return CallExpr(text.strip(), node)

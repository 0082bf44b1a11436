"""Write a generalised form (GLins in the sizes and loop indices) as SPG program text."""

from __future__ import annotations

from collections import defaultdict
from typing import Sequence

from spg.generalize.fit import Sizes, evaluate
from spg.generalize.forms import Form, Loop, Node
from spg.generalize.tokens import (
    CALL,
    HEAD_STATEMENT,
    KEEP,
    RESET,
    SHIFT,
    STATEMENT,
    STORE,
    GLin,
    Number,
    Tok,
    as_glin,
)

AXES: tuple[tuple[str, str | None], ...] = (("right", "left"), ("back", "front"), ("top", None))
LOOP_NAMES: tuple[str, ...] = ("i", "j", "k", "l", "m", "p", "q", "r", "t", "u")
INDENT = "    "
Path = tuple[int, ...]
Observed = dict[Path, list[tuple[int, ...]]]


class EmitError(ValueError):
    """The form cannot be written in the language (e.g. it needs a downward move)."""


def observe(form: Form, sizes_list: Sequence[Sizes], limit: int = 20000) -> Observed:
    """Shift values each shift token takes when the form runs at the given sizes."""
    obs: Observed = defaultdict(list)
    budget = [limit]

    def walk(nodes: Sequence[Node], env: list[int], path: Path, sizes: Sizes) -> None:
        """Run the nodes symbolically, recording shift values by path."""
        for idx, n in enumerate(nodes):
            budget[0] -= 1
            if budget[0] < 0:
                raise EmitError("form too large to analyse")
            if isinstance(n, Tok):
                if n.kind == SHIFT:
                    obs[path + (idx,)].append(tuple(evaluate(as_glin(f), sizes, env) for f in n.fields))
                continue
            count = evaluate(as_glin(n.count), sizes, env)
            for j in range(max(count, 0)):
                body = n.body[: len(n.body) - n.omit] if j == count - 1 else n.body
                walk(body, env + [j], path + (idx,), sizes)

    for sizes in sizes_list:
        walk(form, [], (), sizes)
    return obs


def terms(
    glin: GLin, size_names: Sequence[str], loop_names: Sequence[str]
) -> list[tuple[int, tuple[str, ...]]]:
    """The monomials (coefficient, names) of a generalised Lin."""
    out: dict[tuple[str, ...], int] = {}
    for slot, aff in enumerate(glin):
        var: tuple[str, ...] = () if slot == 0 else (loop_names[slot - 1],)
        out[var] = out.get(var, 0) + aff[0]
        for b, name in zip(aff[1:], size_names):
            mono = (name,) + var
            out[mono] = out.get(mono, 0) + b
    order = {
        m: (0 if m and m[0] in size_names and len(m) == 1 else 1 if len(m) == 2 else 2 if m else 3)
        for m in out
    }
    return sorted(((c, m) for m, c in out.items() if c != 0), key=lambda t: order[t[1]])


def render(ts: list[tuple[int, tuple[str, ...]]]) -> str:
    """An integer expression from monomials, a positive term first when there is one."""
    if not ts:
        return "0"
    pos = next((t for t in ts if t[0] > 0), None)
    if pos is not None:
        ts = [pos] + [t for t in ts if t is not pos]
    parts = []
    for idx, (c, mono) in enumerate(ts):
        body = " * ".join(mono)
        mag = abs(c)
        txt = body if (mag == 1 and body) else (f"{mag} * {body}" if body else str(mag))
        parts.append((txt if c > 0 else f"-{txt}") if idx == 0 else (" + " if c > 0 else " - ") + txt)
    return "".join(parts)


def _negate(ts: list[tuple[int, tuple[str, ...]]]) -> list[tuple[int, tuple[str, ...]]]:
    """The monomials of minus the expression."""
    return [(-c, m) for c, m in ts]


def _uses(nodes: Sequence[Node], slot: int) -> bool:
    """Does any number below use the loop variable of the given Lin slot?"""
    for n in nodes:
        nums = n.fields if isinstance(n, Tok) else (n.count,)
        if any(len(g) > slot and any(g[slot]) for g in map(as_glin, nums)):
            return True
        if isinstance(n, Loop) and _uses(n.body, slot):
            return True
    return False


class _Writer:
    """Emits statements for a form, tracking loop variable names."""

    def __init__(self, size_names: Sequence[str], observed: Observed) -> None:
        """A writer for the given size parameter names and observed shift values."""
        self.size_names = tuple(size_names)
        self.observed = observed
        self.free = [n for n in LOOP_NAMES if n not in size_names and n != "objects"]
        self.lines: list[str] = []

    def expr(self, number: Number, loops: Sequence[str], delta: int = 0) -> str:
        """A generalised Lin (plus `delta`) as an expression over sizes and loop variables."""
        glin = as_glin(number)
        ts = terms(glin, self.size_names, loops)
        if delta:
            ts = terms(((glin[0][0] + delta,) + glin[0][1:],) + tuple(glin[1:]), self.size_names, loops)
        return render(ts)

    def block(
        self, nodes: Sequence[Node], loops: list[str], path: Path, depth: int, top: bool, offset: int = 0
    ) -> None:
        """Emit statements for a node sequence at an indentation depth."""
        for idx, n in enumerate(nodes, start=offset):
            pad = INDENT * depth
            if isinstance(n, Loop):
                after = nodes[idx - offset + 1] if idx - offset + 1 < len(nodes) else None
                self.loop(n, loops, path + (idx,), depth, top and after is None, after)
            elif n.kind == KEEP:
                self.lines.append(f"{pad}keep_at_head(obj=objects)")
            elif n.kind == STORE:
                self.lines.append(f"{pad}store_head()")
            elif n.kind == RESET:
                self.lines.append(f"{pad}reset_head()")
            elif n.kind == CALL:
                args = ", ".join(self.expr(f, loops) for f in n.fields)
                self.lines.append(f"{pad}{n.name}({args}, objects)")
            elif n.kind == SHIFT:
                self.lines.extend(self.shift(n, loops, path + (idx,), depth))
            elif n.kind in (STATEMENT, HEAD_STATEMENT):  # a registered primitive's call, as planned
                self.lines.append(f"{pad}{n.name}")
            else:
                raise EmitError(f"no statement for token kind {n.kind!r}")

    def loop(self, n: Loop, loops: list[str], path: Path, depth: int, tail: bool, after: Node | None) -> None:
        """Emit a for-loop; the omitted tail of the final iteration goes under an `if` unless moot."""
        omitted = n.body[len(n.body) - n.omit :] if n.omit else ()
        moot = tail or (
            all(isinstance(x, Tok) and x.kind == SHIFT for x in omitted)
            and isinstance(after, Tok)
            and after.kind == RESET
        )
        guard = bool(omitted) and not moot
        name = self.free[len(loops)] if (guard or _uses(n.body, len(loops) + 1)) else "_"
        pad = INDENT * depth
        self.lines.append(f"{pad}for {name} in range({self.expr(n.count, loops)}):")
        start = len(self.lines)
        inner = loops + [name]
        if guard:
            keep = len(n.body) - n.omit
            self.block(n.body[:keep], inner, path, depth + 1, False)
            mark = len(self.lines)
            self.block(n.body[keep:], inner, path, depth + 2, False, offset=keep)
            if len(self.lines) > mark:
                self.lines.insert(mark, f"{pad}{INDENT}if {name} < {self.expr(n.count, loops, -1)}:")
        else:
            self.block(n.body, inner, path, depth + 1, False)
        if len(self.lines) == start:
            self.lines.pop()

    def shift(self, n: Node, loops: Sequence[str], path: Path, depth: int) -> list[str]:
        """move_head statements for a net shift, per axis, direction chosen by the observed signs."""
        assert isinstance(n, Tok) and n.kind == SHIFT
        pad = INDENT * depth
        seen = self.observed.get(path, [])
        out: list[str] = []
        for axis, (number, (pos, neg)) in enumerate(zip(n.fields, AXES)):
            ts = terms(as_glin(number), self.size_names, loops)
            vals = [v[axis] for v in seen]
            if not ts:
                continue
            if all(not m for _, m in ts):
                c = ts[0][0]
                word = pos if c > 0 else neg
                if word is None:
                    raise EmitError("a downward head move is not in the language")
                if abs(c) <= 2:
                    out.extend([f"{pad}move_head('{word}')"] * abs(c))
                else:
                    out += [f"{pad}for _ in range({abs(c)}):", f"{pad}{INDENT}move_head('{word}')"]
                continue
            up = not vals or any(v > 0 for v in vals) or all(v == 0 for v in vals)
            down = any(v < 0 for v in vals) or (not vals and neg is not None)
            if up:
                out += [f"{pad}for _ in range({render(ts)}):", f"{pad}{INDENT}move_head('{pos}')"]
            if down:
                if neg is None:
                    raise EmitError("a downward head move is not in the language")
                out += [f"{pad}for _ in range({render(_negate(ts))}):", f"{pad}{INDENT}move_head('{neg}')"]
        return out


def emit(name: str, size_names: Sequence[str], form: Form, sizes_seen: Sequence[Sizes]) -> str:
    """SPG source `def name(sizes..., objects): ...` for a generalised form."""
    writer = _Writer(size_names, observe(form, sizes_seen))
    writer.block(form, [], (), 1, True)
    body = writer.lines or [INDENT + "pass"]
    return f"def {name}({', '.join(size_names)}, objects):\n" + "\n".join(body) + "\n"

"""Loop compression of one token sequence: segments that are tokens or affine `for` loops.

A loop's body fields are Lins affine in its index; the final iteration may stop before the
body's trailing shift. Loops are rolled bottom-up (inner loops first), so nested loops arise
when whole iterations of an outer loop repeat; a lone token sequence that equals a one-iteration
instance of a loop found elsewhere can be "lifted" into that loop so it lines up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

from spg.generalize.tokens import CALL, HEAD_STATEMENT, RESET, SHIFT, STORE, Lin, Number, Tok, as_lin

NON_PLACING = frozenset({SHIFT, STORE, RESET, HEAD_STATEMENT})

MAX_PERIOD = 8
MAX_LEVELS = 3
FRONTIER = 24


@dataclass(frozen=True)
class Loop:
    """`for v in range(count)` over body; the final iteration skips the last `omit` (non-placing) nodes."""

    count: Number
    body: tuple[Node, ...]
    omit: int = 0


Node = Tok | Loop
Form = tuple[Node, ...]
Shape = tuple[object, ...]
"""The structure of a node without its numbers: (kind, name, field count) or ("loop", omit, body shapes)."""


def shape(node: Node) -> Shape:
    """The structure of a node without its numbers."""
    if isinstance(node, Tok):
        return (node.kind, node.name, len(node.fields))
    return ("loop", node.omit, tuple(shape(b) for b in node.body))


def form_shape(form: Sequence[Node]) -> tuple[Shape, ...]:
    """The structure of a node sequence."""
    return tuple(shape(n) for n in form)


def numbers(nodes: Iterable[Node]) -> list[Number]:
    """Every number (Lin or GLin) of a node sequence in a fixed order (loop count before its body)."""
    out: list[Number] = []
    for n in nodes:
        if isinstance(n, Tok):
            out.extend(n.fields)
        else:
            out.append(n.count)
            out.extend(numbers(n.body))
    return out


def lins(nodes: Iterable[Node]) -> list[Lin]:
    """Every Lin of a node sequence (before fitting), in `numbers` order."""
    return [as_lin(x) for x in numbers(nodes)]


def rebuild(nodes: Sequence[Node], values: Iterable[Number]) -> Form:
    """The same structure with its numbers replaced, in `numbers` order, by `values`."""
    it = iter(values)

    def go(seq: Sequence[Node]) -> Form:
        """Rebuild one node sequence."""
        out: list[Node] = []
        for n in seq:
            if isinstance(n, Tok):
                out.append(Tok(n.kind, n.name, tuple(next(it) for _ in n.fields)))
            else:
                count = next(it)
                out.append(Loop(count, go(n.body), n.omit))
        return tuple(out)

    return go(nodes)


def size(form: Sequence[Node]) -> int:
    """Number of nodes, counting loop bodies."""
    return sum(1 if isinstance(n, Tok) else 1 + size(n.body) for n in form)


def library_calls(form: Sequence[Node]) -> int:
    """Number of macro-call tokens (calls to library concepts)."""
    return sum((n.kind == CALL) if isinstance(n, Tok) else library_calls(n.body) for n in form)


def _is_shift(s: Shape) -> bool:
    """Is this the shape of a shift token?"""
    return s[0] == SHIFT


def _places(s: Shape) -> bool:
    """Does a node of this shape place blocks (a call, a keep, or a loop)?"""
    return s[0] not in NON_PLACING


def _fits(prev: list[list[Lin]], new: list[Lin]) -> bool:
    """Does iteration len(prev) continue the affine pattern of the previous ones (on a prefix)?"""
    j = len(prev)
    for f, lin in enumerate(new):
        first = prev[0][f]
        if lin.coefs != first.coefs:
            return False
        if j >= 2 and f < len(prev[1]):
            if lin.const != first.const + (prev[1][f].const - first.const) * j:
                return False
    return True


def _make_loop(body: Sequence[Node], its: list[list[Lin]], omit: int) -> Loop:
    """A loop whose body numbers are (base, slope, inner coefficients...) of the iterations."""
    out = []
    for f, base in enumerate(its[0]):
        slope = its[1][f].const - base.const if f < len(its[1]) else 0
        out.append(Lin(base.const, (slope, *base.coefs)))
    return Loop(Lin(len(its)), rebuild(body, out), omit)


def roll_at(nodes: Form, shapes: list[Shape], s: int, p: int) -> tuple[Loop, int] | None:
    """The longest loop of period p starting at s, and the position after it."""
    body_shape = shapes[s : s + p]
    if len(body_shape) < p or _is_shift(body_shape[0]) or not any(_places(x) for x in body_shape):
        return None
    its: list[list[Lin]] = []
    pos = s
    while pos + p <= len(nodes) and shapes[pos : pos + p] == body_shape:
        vals = lins(nodes[pos : pos + p])
        if its and not _fits(its, vals):
            break
        its.append(vals)
        pos += p
    omit = 0
    trailing = 0
    while trailing < p - 1 and not _places(body_shape[p - 1 - trailing]):
        trailing += 1
    for k in range(1, trailing + 1) if its else ():
        if shapes[pos : pos + p - k] == body_shape[: p - k]:
            vals = lins(nodes[pos : pos + p - k])
            if _fits(its, vals):
                its.append(vals)
                pos += p - k
                omit = k
                break
    if len(its) < 2:
        return None
    return _make_loop(nodes[s : s + p], its, omit), pos


def roll_all(nodes: Form, p: int) -> Form:
    """Replace, left to right, every repetition of period p by a loop."""
    shapes = [shape(n) for n in nodes]
    out: list[Node] = []
    s = 0
    while s < len(nodes):
        found = roll_at(nodes, shapes, s, p)
        if found is None:
            out.append(nodes[s])
            s += 1
        else:
            out.append(found[0])
            s = found[1]
    return tuple(out)


def _instance(loop: Loop) -> tuple[Form, list[Lin]]:
    """The nodes (and their Lins) of a loop's single iteration, at the loop's own depth."""
    body = loop.body[: len(loop.body) - loop.omit]
    inst = [Lin(lin.const, lin.coefs[1:]) for lin in lins(body)]
    return rebuild(body, inst), inst


def lift(nodes: Form) -> Form:
    """Read lone one-iteration instances of loops found in `nodes` as loops of count 1."""
    refs: dict[Shape, Loop] = {}
    for n in nodes:
        if isinstance(n, Loop):
            refs.setdefault(shape(n), n)
    if not refs:
        return nodes
    patterns = []
    for ref in refs.values():
        inst, _ = _instance(ref)
        if inst:
            patterns.append((form_shape(inst), ref))
    patterns.sort(key=lambda x: -len(x[0]))
    shapes = [shape(n) for n in nodes]
    out: list[Node] = []
    s = 0
    while s < len(nodes):
        for pat, ref in patterns:
            if shapes[s : s + len(pat)] == list(pat):
                out.append(_lifted(ref, nodes[s : s + len(pat)]))
                s += len(pat)
                break
        else:
            out.append(nodes[s])
            s += 1
    return tuple(out)


def _lifted(ref: Loop, plain: Sequence[Node]) -> Loop:
    """A count-1 loop with ref's body: numbers from `plain`, slopes and omitted shift from ref."""
    ref_lins = lins(ref.body)
    out = [Lin(lin.const, (ref_lins[f].coefs[0], *lin.coefs)) for f, lin in enumerate(lins(plain))]
    out.extend(ref_lins[len(out) :])
    return Loop(Lin(1, as_lin(ref.count).coefs), rebuild(ref.body, out), ref.omit)


def compressions(tokens: Sequence[Tok], max_forms: int = 48) -> list[Form]:
    """Alternative loop compressions of a token sequence, smallest first (the raw one included)."""
    start: Form = tuple(tokens)
    seen = {start}
    frontier = [start]
    for _ in range(MAX_LEVELS):
        new: list[Form] = []
        for nodes in frontier:
            lifted = lift(nodes)
            for base in dict.fromkeys((nodes, lifted)):
                for p in range(1, min(MAX_PERIOD, len(base) - 1) + 1):
                    rolled = roll_all(base, p)
                    if rolled != base and rolled not in seen:
                        seen.add(rolled)
                        new.append(rolled)
        frontier = sorted(new, key=size)[:FRONTIER]
        if not frontier:
            break
    return sorted(seen, key=size)[:max_forms]

"""Plans as canonical token sequences: macro calls, keeps, store/reset and net head shifts.

Consecutive moves collapse into one integer shift vector (so their order does not matter),
shifts that a `reset_head` or the end of the plan makes irrelevant are dropped. Each primitive's
row says what its action is in tokens (`Planning.tokens`, spg.lang.planning); a registered
primitive without a tokeniser is its own statement token (STATEMENT, or HEAD_STATEMENT when it
places nothing), which emission writes back verbatim.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

from spg.core.types import Action, MakeConcept, Plan
from spg.lang import ConceptDef, ExecutionError, Interpreter, parse_call
from spg.lang.planning import Offset
from spg.lang.primitives import planned
from spg.world.lattice import LatticeBuilder


@dataclass(frozen=True)
class Lin:
    """An integer affine form in the indices of the enclosing loops: `const + sum(coefs[d] * index_d)`.

    `coefs[d]` multiplies the index of the loop at depth d (outermost first). A plan's numbers
    (a call's size, a shift component) start as constants; loop rolling adds coefficients.
    """

    const: int
    coefs: tuple[int, ...] = ()

    @property
    def slots(self) -> tuple[int, ...]:
        """(const, coefs...): the slots fitted one by one across demonstrations."""
        return (self.const, *self.coefs)


Aff = tuple[int, ...]
"""An integer affine function of the size arguments: (a, b_1, ..., b_K) = a + b_1 n_1 + ... + b_K n_K."""
GLin = tuple[Aff, ...]
"""A generalised Lin: one Aff per slot of a Lin (its constant, then each loop-index coefficient)."""
Number = Lin | GLin
"""A numeric field of a token or a loop count: a Lin in one plan, a GLin after fitting."""


def as_lin(x: Number) -> Lin:
    """The number as a Lin (before fitting); TypeError for a GLin."""
    if not isinstance(x, Lin):
        raise TypeError(f"expected a Lin, got {x!r}")
    return x


def as_glin(x: Number) -> GLin:
    """The number as a GLin (after fitting); TypeError for a Lin."""
    if isinstance(x, Lin):
        raise TypeError(f"expected a generalised Lin, got {x!r}")
    return x


CALL, KEEP, STORE, RESET, SHIFT = "call", "keep", "store", "reset", "shift"
STATEMENT, HEAD_STATEMENT = "statement", "head-statement"  # a registered primitive's call, as is
PLACING = frozenset({CALL, KEEP, STATEMENT})


@dataclass(frozen=True)
class Tok:
    """One canonical plan step; numeric fields (call sizes, shift components) are Lins.

    After cross-demonstration fitting (`spg.generalize.fit`) the same class holds GLins instead.
    """

    kind: str
    name: str = ""
    fields: tuple[Number, ...] = ()


def shift_tok(vector: Sequence[int]) -> Tok:
    """A shift token for an integer (dx, dy, dz)."""
    return Tok(SHIFT, "", tuple(Lin(int(v)) for v in vector))


def call_tok(name: str, sizes: Sequence[int]) -> Tok:
    """A macro-call token with integer size argument(s)."""
    return Tok(CALL, name, tuple(Lin(int(s)) for s in sizes))


def _action_sizes(action: MakeConcept) -> tuple[int, ...]:
    """The integer size argument(s) of a macro action."""
    sizes = getattr(action, "sizes", None)
    return tuple(sizes) if sizes else (action.size,)


class _Canonical:
    """The token sequence being written (a spg.lang.planning.TokenSink): shifts wait to merge."""

    def __init__(self) -> None:
        self.out: list[Tok] = []
        self.pending = [0, 0, 0]

    def flush(self) -> None:
        """Emit the pending net shift, if any."""
        if any(self.pending):
            self.out.append(shift_tok(self.pending))
        self.pending[:] = [0, 0, 0]

    def shift(self, unit: Offset) -> None:
        """A head move: added to the pending net shift."""
        for k in range(3):
            self.pending[k] += unit[k]

    def reset(self) -> None:
        """reset_head: the moves before it are irrelevant; a store just before it is undone."""
        self.pending[:] = [0, 0, 0]
        if self.out and self.out[-1].kind == STORE:
            self.out.pop()
        else:
            self.out.append(Tok(RESET))

    def keep(self) -> None:
        """keep_at_head."""
        self.flush()
        self.out.append(Tok(KEEP))

    def store(self) -> None:
        """store_head, moved before the keeps just before it.

        keep_at_head does not move the head: storing after the keeps that precede the store is
        storing before them (so `keep; store; up ...` lines up with `store; keep; up ...`).
        """
        self.flush()
        at = len(self.out)
        while at > 0 and self.out[at - 1].kind == KEEP:
            at -= 1
        self.out.insert(at, Tok(STORE))

    def call(self, name: str, sizes: Sequence[int]) -> None:
        """A macro call."""
        self.flush()
        self.out.append(call_tok(name, sizes))

    def statement(self, text: str, places: bool) -> None:
        """A primitive's call written as is."""
        self.flush()
        self.out.append(Tok(STATEMENT if places else HEAD_STATEMENT, text))


def canonical_tokens(actions: Plan | Iterable[Action]) -> tuple[Tok, ...]:
    """Canonicalise a plan: merge moves into net shifts, drop no-op shifts and trailing steps.

    A primitive's action becomes what its row's tokeniser writes (spg.lang.primitives.planned);
    TypeError for an action no row plans.
    """
    seq = actions.actions if isinstance(actions, Plan) else tuple(actions)
    sink = _Canonical()
    for a in seq:
        if isinstance(a, MakeConcept):
            sink.call(a.concept, _action_sizes(a))
            continue
        try:
            plan = planned(a)
        except TypeError:
            raise TypeError(f"unknown plan action {a!r}") from None
        if plan.tokens is None:
            sink.statement(str(a), plan.places)
        else:
            plan.tokens(sink, a)
    out = sink.out
    while out and out[-1].kind not in PLACING:
        out.pop()
    return tuple(out)


def unit_concepts(library: Mapping[str, ConceptDef], edge: float = 0.05) -> frozenset[str]:
    """Library concepts whose size-1 call places exactly one block, at the head (like keep)."""
    names = []
    for name, concept in library.items():
        builder = LatticeBuilder.unlimited(edge, count=64)
        sizes = ", ".join("1" for _ in concept.size_params)
        try:
            call = parse_call(f"{name}({sizes}, filter('any', 'any'))", library)
            trace = Interpreter(library, builder).run(call)
        except ExecutionError:
            continue
        if len(trace.placements) == 1 and builder.order == [(0, 0, 0)]:
            names.append(name)
    return frozenset(names)


def _up(t: Tok) -> bool:
    """Is this a shift straight up (the only move whose way back needs store/reset)?"""
    if t.kind != SHIFT:
        return False
    dx, dy, dz = (as_lin(f) for f in t.fields)
    return dx == Lin(0) and dy == Lin(0) and dz.const > 0 and not dz.coefs


def bracket_keeps(tokens: Sequence[Tok]) -> tuple[Tok, ...]:
    """Every column of keeps outside a store/reset bracket wrapped as store, ..., reset.

    A column is a keep followed by (shift up, keep) pairs. A plan that climbs with store/reset
    (a staircase from primitives) brackets some columns and not others (a lone bottom block,
    the last column); bracketing all of them builds the same blocks and makes every column
    the same shape.
    """
    out: list[Tok] = []
    depth, i, seq = 0, 0, list(tokens)
    while i < len(seq):
        t = seq[i]
        if t.kind == STORE:
            depth += 1
        elif t.kind == RESET:
            depth = max(0, depth - 1)
        if t.kind == KEEP and depth == 0:
            j = i + 1
            while j + 1 < len(seq) and _up(seq[j]) and seq[j + 1].kind == KEEP:
                j += 2
            out.extend((Tok(STORE), *seq[i:j], Tok(RESET)))
            i = j
            continue
        out.append(t)
        i += 1
    return tuple(out)


def token_variants(tokens: Sequence[Tok], units: frozenset[str]) -> list[tuple[Tok, ...]]:
    """The plan as given, with unit calls of size 1 read as keeps, and keeps read as unit calls.

    A plan that uses store/reset also comes with its unbracketed keeps bracketed (`bracket_keeps`).
    """
    raw = tuple(tokens)
    out = [raw]
    if any(t.kind == STORE for t in raw) and any(t.kind == KEEP for t in raw):
        out.append(bracket_keeps(raw))
    as_keep = tuple(
        Tok(KEEP) if t.kind == CALL and t.name in units and t.fields == (Lin(1),) else t for t in raw
    )
    out.append(as_keep)
    for name in dict.fromkeys(t.name for t in raw if t.kind == CALL and t.name in units):
        out.append(tuple(call_tok(name, (1,)) if t.kind == KEEP else t for t in as_keep))
    return list(dict.fromkeys(out))

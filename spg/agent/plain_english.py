"""The fast reader of everyday instructions: words -> concept, sizes, object filter, constraints.

One left-to-right pass over the words: at each word the longest phrase pattern that matches
(spg.agent.phrase_patterns), a build verb, a polite ask or a known concept's name is read and its
words consumed; fillers are skipped. Words left over are either the name of a new concept (a run
right after the build verb when no known concept is named), adjectives before a known concept's
name (ignored, and said so), or words not understood (ReadFailure names them).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from functools import cache
from typing import Mapping

from spg.agent.clause_cues import GLUE, PLACE_WORDS, read_clause
from spg.agent.concept_names import NAMES, SHAPE_TAILS
from spg.agent.constraints import BaseWidth, Constraint, CountOf, Kind, NoneOf, Only, SameSizeAs, Total
from spg.agent.idle_clauses import IDLE_WORDS, idle_clause
from spg.agent.instruction_tokens import instruction_tokens
from spg.agent.phrase_asks import ASKS, FILLERS, VERBS
from spg.agent.phrase_patterns import PATTERNS
from spg.agent.phrase_slots import (
    ANY_SHAPE_WORDS,
    COLOUR_WORDS,
    CONCEPT_NAMES,
    CUE_VERBS,
    NUMBERS,
    RESERVED,
    SHAPE_WORDS,
    SLOTS,
    concept_at,
)
from spg.agent.word_patterns import SlotCache, longest_match

# Words that only praise or describe (never a constraint): ignored wherever they stand, and said so.
ADJECTIVES = frozenset(
    "nice pretty beautiful lovely neat cool simple small little big large tall short sturdy solid new good "
    "great fine tidy straight bright dark light pale deep vivid plain and".split()
)
MAX_SIZE = 30
MAX_TOTAL = 100


class ReadFailure(ValueError):
    """An instruction the reader cannot read: `kind` (unknown_word, nonsense, bad_size, conflict),
    the words concerned, and a close word when there is one (`close`: (wrong, right))."""

    def __init__(
        self, kind: str, message: str, words: tuple[str, ...] = (), close: tuple[str, str] | None = None
    ):
        super().__init__(message)
        self.kind = kind
        self.words = words
        self.close = close


@dataclass(frozen=True)
class PlainReading:
    """What the reader found (sizes may be empty when a total, base width or reference gives them)."""

    concept: str
    sizes: tuple[int, ...]
    kind: Kind
    constraints: tuple[Constraint, ...]
    ignored: tuple[str, ...] = ()
    name_words: tuple[str, ...] = ()
    new_concept: bool = False
    parts: tuple[tuple[object, ...], ...] = field(default=(), compare=False)


def _prefix(table: Mapping[tuple[str, ...], object], toks: list[str], pos: int) -> tuple[int, object] | None:
    """The longest entry of a word-sequence table at pos."""
    if pos >= len(toks):
        return None
    best = None
    for words, value in _by_first(table).get(toks[pos], ()):
        if tuple(toks[pos : pos + len(words)]) == words and (best is None or len(words) > best[0]):
            best = (len(words), value)
    return best


_FIRST_INDEX: dict[
    int, tuple[Mapping[tuple[str, ...], object], dict[str, list[tuple[tuple[str, ...], object]]]]
] = {}


def _by_first(table: Mapping[tuple[str, ...], object]) -> dict[str, list[tuple[tuple[str, ...], object]]]:
    """A table's entries by their first word (built once per table object)."""
    got = _FIRST_INDEX.get(id(table))
    if got is None or got[0] is not table:
        index: dict[str, list[tuple[tuple[str, ...], object]]] = {}
        for words, value in table.items():
            index.setdefault(words[0], []).append((words, value))
        if len(_FIRST_INDEX) > 64:
            _FIRST_INDEX.clear()
        got = _FIRST_INDEX[id(table)] = (table, index)
    return got[1]


def vocabulary(known: Mapping[tuple[str, ...], str]) -> list[str]:
    """Words a misspelling is compared with: colours, shapes, concept names."""
    return _vocabulary(tuple(known))


@cache
def _vocabulary(known: tuple[tuple[str, ...], ...]) -> list[str]:
    words = set(COLOUR_WORDS) | {w for ws in SHAPE_WORDS for w in ws} | {"blocks", "block"}
    # whole names: each concept's own names (spg.agent.concept_names.NAMES) and "inverted ...", not
    # every combination of the table (hundreds of phrases made difflib the slowest part of a refusal)
    phrases = [n for ns in NAMES.values() for n in ns]
    phrases += [f"inverted {n}" for base in ("row", "column", "staircase") for n in NAMES[base]]
    words |= set(phrases) | {" ".join(ws) for ws in known if not any(w.isdigit() for w in ws)}
    # single words: the concepts' own names only ("down" of "upside down" is no suggestion for "dont")
    names = [(n.split()[-1],) for ns in NAMES.values() for n in ns] + [("inverted",), ("diagonal",)]
    names = [w for w in names if w[0] not in SHAPE_TAILS]
    words |= {w for ws in (*names, *known) for w in ws if w.isalpha() and len(w) > 3}
    return sorted(words)


def close_word(word: str, known: Mapping[tuple[str, ...], str]) -> str | None:
    """The known word a misspelt one is closest to (difflib, ratio at least 0.6), if any."""
    vocab = vocabulary(known)
    if len(word) < 3 or not word.replace(" ", "").isalpha() or word in vocab or word in RESERVED:
        return None
    if word in GLUE or word in CUE_VERBS:  # a word the reader knows is no misspelling
        return None
    got = difflib.get_close_matches(word, vocab, n=1, cutoff=0.6)
    return got[0] if got else None


_ASK_TABLE = dict.fromkeys(ASKS, "")


def _scan(
    toks: list[str], known: Mapping[tuple[str, ...], str], ends: list[int]
) -> tuple[list[tuple[int, tuple[object, ...]]], list[bool], bool]:
    """Parts found (with the position of their first word; `ends` gets where each one ends),
    which words were read, and whether a verb was."""
    n = len(toks)
    read = [False] * n
    parts: list[tuple[int, tuple[object, ...]]] = []
    verb = False
    pos = 0
    slot_cache = SlotCache(toks, SLOTS)
    extra = dict(known)
    while pos < n:
        options: list[tuple[int, int, list[tuple[object, ...]]]] = []  # (end, priority, parts)
        ask = _prefix(_ASK_TABLE, toks, pos)
        if ask:
            options.append((pos + ask[0], 3, [("verb", "")]))
        v = _prefix(VERBS, toks, pos)
        if v:
            options.append((pos + v[0], 2, [("verb", v[1])]))
        m = longest_match(PATTERNS, pos, slot_cache)
        if m:
            options.append((m[0], 1, [tuple(p) if isinstance(p, tuple) else (p,) for p in m[1].build(m[2])]))
        for name, end in concept_at(toks, pos, extra):
            options.append((end, 0, [("concept", name)]))
        if options:
            end, _, got = max(options, key=lambda o: (o[0], o[1]))
            for p in got:
                if p[0] == "verb":
                    verb = True
                parts.append((pos, p))
                ends.append(end)
            for i in range(pos, end):
                read[i] = True
            pos = end
            if got[-1][0] == "concept":
                pos = _bare_size(toks, pos, parts, ends, read)
            continue
        if toks[pos] in FILLERS:
            read[pos] = True
        pos += 1
    return parts, read, verb


def _drop_stray_markers(
    parts_at: list[tuple[int, tuple[object, ...]]], ends: list[int], read: list[bool]
) -> tuple[list[tuple[int, tuple[object, ...]]], list[int]]:
    """A structure's hint ("next to each other": a row) where another structure is named is no
    hint: its words are left unread, for the clause they stand in ("no two blocks next to each
    other share a colour")."""
    named = {p[1] for _, p in parts_at if p[0] == "concept"}
    if not named:
        return parts_at, ends
    keep = []
    for i, ((s, p), e) in enumerate(zip(parts_at, ends)):
        if p[0] == "marker" and p[1] not in named:
            for j in range(s, e):
                read[j] = False
        else:
            keep.append(i)
    return [parts_at[i] for i in keep], [ends[i] for i in keep]


def _modifies(toks: list[str], run: tuple[int, int], concept_at_: int) -> bool:
    """Whether unread words stand right before the structure's name, as its adjectives ("a nice
    tower", "a nice, big tower"); words further off ("frobnicate a tower") do not."""
    return run[1] <= concept_at_ and all(
        t in (",", "and") or t in ADJECTIVES for t in toks[run[1] : concept_at_]
    )


def _bare_size(
    toks: list[str], pos: int, parts: list[tuple[int, tuple[object, ...]]], ends: list[int], read: list[bool]
) -> int:
    """'tower 4 red', 'staircase (4)', 'border, 3': a number right after the structure's name is
    its size, unless a block noun follows it ('a pyramid 9 blocks' is a total, read elsewhere)."""
    j = pos
    while j < len(toks) and toks[j] in (",", ":", "="):
        j += 1
    t = toks[j] if j < len(toks) else ""
    n = int(t) if t.isdigit() else NUMBERS.get(t) if t not in ("one", "a_dozen") else None
    nxt = toks[j + 1] if j + 1 < len(toks) else ""
    if (
        n is None
        or nxt in ANY_SHAPE_WORDS
        or (nxt,) in SHAPE_WORDS
        or nxt in _SIZE_WORDS
        or nxt in _UNIT_WORDS
    ):
        return pos
    parts.append((j, ("size", (n,))))
    ends.append(j + 1)
    for i in range(pos, j + 1):
        read[i] = True
    return j + 1


def _runs(read: list[bool]) -> list[tuple[int, int]]:
    """The runs of unread words, as (start, end)."""
    out, i = [], 0
    while i < len(read):
        if read[i]:
            i += 1
            continue
        j = i
        while j < len(read) and not read[j]:
            j += 1
        out.append((i, j))
        i = j
    return out


def _quote(words: list[str]) -> str:
    return '"' + " ".join(words) + '"'


def read_plain(
    text: str, known: Mapping[tuple[str, ...], str] | None = None, allow_new: bool = True
) -> PlainReading:
    """Read an instruction (ReadFailure says why not).

    known: the library's concepts by their words (besides the paper's); allow_new: whether a
    word close to a known concept's name may still name a new concept (--demos given).
    """
    known = known or {}
    toks, bad_angle = instruction_tokens(text)
    if bad_angle:
        raise ReadFailure(
            "unknown_word",
            f'cannot read "{text.strip()}": no diagonal at {bad_angle} degrees (the diagonals are '
            "at 45, 135, 225 and 315 degrees)",
            (bad_angle, "degrees"),
        )
    words = [t for t in toks if t.isalnum() or "_" in t]
    if not words:
        raise ReadFailure("nonsense", f'cannot read "{text.strip()}": nothing to build in it', ())
    ends: list[int] = []
    parts_at, read, verb = _scan(toks, known, ends)
    parts_at, ends = _drop_stray_markers(parts_at, ends, read)
    parts = [p for _, p in parts_at]
    concepts = [str(p[1]) for p in parts if p[0] == "concept"]
    # a verb that names a structure ("stack": a tower) is only a verb where a structure is named
    # ("could you stack a pyramid ...")
    said = bool(concepts)
    concepts += [
        str(p[1]) for p in parts if p[0] in ("verb", "marker") and p[1] and (p[0] == "marker" or not said)
    ]
    runs = _runs(read)
    ignored: list[str] = []
    name_words: tuple[str, ...] = ()
    new = False
    first_concept = next((i for i, p in parts_at if p[0] == "concept"), None)
    if not concepts:
        if not verb or not runs or not all(read[: runs[0][0]]):
            shown = runs[0] if runs else (0, len(toks))
            raise ReadFailure(
                "nonsense",
                f'cannot read "{text.strip()}": nothing to build in it (did not understand '
                f'{_quote(toks[shown[0] : shown[1]])}; say e.g. "build a tower of size 3 using red cubes")',
                tuple(toks[shown[0] : shown[1]]),
            )
        i, j = runs.pop(0)
        name_words = tuple(toks[i:j])
        near = close_word(" ".join(name_words), known) or close_word(name_words[-1], known)
        if near and not allow_new and _prefix(CONCEPT_NAMES, near.split(), 0):
            raise ReadFailure(
                "unknown_word",
                f'unknown word {_quote(list(name_words))} in "{text.strip()}"',
                name_words,
                (" ".join(name_words), near),
            )
        concepts = ["_".join(name_words)]
        new = True
    elif (
        first_concept is not None
        and runs
        and _modifies(toks, runs[0], first_concept)
        and all(read[: runs[0][0]])
    ):
        i, j = runs.pop(0)
        ignored = toks[i:j]
    loose = [r for r in runs if all(t in ADJECTIVES for t in toks[r[0] : r[1]])]
    ignored += [t for a, b in loose for t in toks[a:b] if t != "and"]
    runs = [r for r in runs if r not in loose]
    if concepts and not new:
        runs = runs + _mixed_clauses(toks, parts_at, ends)
        parts_at, ends, runs = _read_clauses(toks, parts_at, ends, read, runs)
        parts = [p for _, p in parts_at]
    covered = {i for (s, p), e in zip(parts_at, ends) if p[0] != "filler" for i in range(s, e)}

    def skipped(i: int) -> bool:
        return i not in covered and (toks[i] in FILLERS or toks[i] in ADJECTIVES or toks[i] in IDLE_WORDS)

    clauses = {r: idle_clause(toks, r, skipped) for r in runs}
    idle = [c for c in clauses.values() if c is not None]
    if idle:  # said whole in `understood`: "(ignored: "my little one wants")"
        runs = [r for r in runs if clauses[r] is None]
        said_words = {i for a, b in idle for i in range(a, b)}
        ignored = [t for t in ignored if t not in {toks[i] for i in said_words}]
        ignored += [toks[i] for i in sorted(said_words) if toks[i].isalnum()]
    if runs:
        i, j = runs[0]
        before = " ".join(toks[max(0, i - 4) : i])
        where = f' after "{before}"' if before else ""
        named = " and ".join(_quote(toks[a:b]) for a, b in runs)
        bad = tuple(t for a, b in runs for t in toks[a:b])
        close = next(((w, c) for w in bad if (c := close_word(w, known))), None)
        raise ReadFailure(
            "unknown_word", f'cannot read "{text.strip()}": did not understand {named}{where}', bad, close
        )
    if len(set(concepts)) > 1:
        raise ReadFailure(
            "conflict",
            f'cannot read "{text.strip()}": two structures named ({" and ".join(dict.fromkeys(concepts))})',
            tuple(concepts),
        )
    return _assemble(text, concepts[0], parts, tuple(ignored), name_words, new)


# Parts a constraint clause never swallows: they stop a clause where they stand.
_KEPT = frozenset({"concept", "verb", "size", "total", "base", "marker", "ref"})
_SIZE_WORDS = frozenset("wide across high tall long big large deep in width height length".split())
# Words after a number that make it something else than a bare size ("3 steps", "2 by 3").
_UNIT_WORDS = frozenset(
    "by x times steps step levels level layers layer tiers tier floors floor storeys storey stories story "
    "degree degrees deg".split()
)
# Words that introduce an object filter ("using red cubes", "made of dice").
_FILTER_PREPS = frozenset(
    "using use with of from in out made built consisting composed by utilising utilizing employing employ".split()
)
# Words that end a clause (punctuation; "and", "but", "where" ... starting a new one).
_BREAKS = frozenset(". ; ! ? : where wherein whereby but while whereas so_that such_that".split())


def _clause_break(toks: list[str], i: int) -> bool:
    """Whether toks[i] separates two clauses (a comma or "and" inside a list of colours does not)."""
    t = toks[i]
    nxt1 = toks[i + 1] if i + 1 < len(toks) else ""
    prev1 = toks[i - 1] if i > 0 else ""
    if t in ("so", "such") and nxt1 == "that" or t == "that" and prev1 in ("so", "such"):
        return True
    if t == "with" and nxt1 == "nothing":  # "16 lego bricks with nothing green in it"
        return True
    if t in ("sure", "ensure") or t == "make" and nxt1 == "sure":  # "... and make sure the red ones ..."
        return True
    if t in _BREAKS:
        return not (t == "but" and i > 0 and toks[i - 1] in ("nothing", "anything", "all"))
    if t in (",", "and", "plus", "also"):
        j = i + 1
        while j < len(toks) - 1 and toks[j] in ("the", "a", "an", "all", "any", "some"):
            j += 1
        nxt = toks[j] if j < len(toks) else ""
        if nxt in ("and", "so", "etc", "then", "or") or t == "and" and nxt == "on":
            return False
        before = toks[i - 1] if i > 0 else ""
        if before in PLACE_WORDS and nxt in PLACE_WORDS:  # "the first and last blocks", "starts and ends"
            return False
        listed = nxt in COLOUR_WORDS or nxt in NUMBERS or nxt.isdigit() or bool(_prefix(SHAPE_WORDS, toks, j))
        prev = toks[i - 1] if i > 0 else ""
        prev_listed = prev in COLOUR_WORDS or prev in ANY_SHAPE_WORDS or prev in NUMBERS or prev.isdigit()
        return not (listed and (prev_listed or bool(_prefix(SHAPE_WORDS, toks, i - 1))))
    return False


def _mixed_clauses(
    toks: list[str], parts_at: list[tuple[int, tuple[object, ...]]], ends: list[int]
) -> list[tuple[int, int]]:
    """Clauses whose patterns read both an object filter and a constraint ("where the magenta blocks
    and the cyan blocks never touch"): a constraint clause sets no filter, so they are read again
    by their cue words (as (start, end) of the filter's words)."""
    out = []
    named = next((s for s, p in parts_at if p[0] == "concept"), len(toks))
    filters = [
        (s, e, p[1] if p[0] == "filter" else p[2])
        for (s, p), e in zip(parts_at, ends)
        if p[0] in ("filter", "nkind") and s >= named and (p[1] if p[0] == "filter" else p[2]) != Kind()
    ]
    kept = [
        (s, e) for (s, p), e in zip(parts_at, ends) if p[0] in _KEPT and not (p[0] == "verb" and s > named)
    ]
    for s, e, kind in filters:
        lo = s
        while lo > 0 and not _clause_break(toks, lo - 1) and not any(a <= lo - 1 < b for a, b in kept):
            lo -= 1
        hi = e
        while hi < len(toks) and not _clause_break(toks, hi) and not any(a <= hi < b for a, b in kept):
            hi += 1
        # "of two green and two red blocks": two kinds in one clause are counts, not two filters
        other = any(lo <= s2 < hi and k2 != kind for s2, _, k2 in filters)
        # "the orange blocks never touch the green ones": a bare kind after a constraint is its object
        bare = toks[s] not in _FILTER_PREPS and any(p2[0] == "c" and lo <= s2 < s for s2, p2 in parts_at)
        other = other or bare
        subordinate = lo > 0 and toks[lo - 1] in _BREAKS  # "where ...", "; ...": a constraint clause
        if other or subordinate and any(p2[0] == "c" and lo <= s2 < hi for s2, p2 in parts_at):
            out.append((s, e))
    return out


def _read_clauses(
    toks: list[str],
    parts_at: list[tuple[int, tuple[object, ...]]],
    ends: list[int],
    read: list[bool],
    runs: list[tuple[int, int]],
) -> tuple[list[tuple[int, tuple[object, ...]]], list[int], list[tuple[int, int]]]:
    """Each clause holding unread words read again by its cue words (spg.agent.clause_cues);
    a clause that reads replaces the parts found in it. Returns the parts and the runs still unread."""
    left: list[tuple[int, int]] = []
    for a, b in runs:
        if all(read[a:b]) and not any(
            s == a and e == b and p[0] in ("filter", "nkind") for (s, p), e in zip(parts_at, ends)
        ):
            continue
        named = next((s for s, p in parts_at if p[0] == "concept"), len(toks))
        # a plain verb after the structure is named ("don't put orange next to cyan") is the clause's
        kept = [
            (s, e)
            for (s, p), e in zip(parts_at, ends)
            if p[0] in _KEPT and not (p[0] in ("verb", "marker") and s > named)
        ]
        lo = a
        while lo > 0 and not _clause_break(toks, lo - 1) and not any(s <= lo - 1 < e for s, e in kept):
            lo -= 1
        hi = b
        while hi < len(toks) and not _clause_break(toks, hi) and not any(s <= hi < e for s, e in kept):
            hi += 1
        # a part that straddles the clause's edge belongs to it
        for (s, p), e in zip(parts_at, ends):
            if p[0] not in _KEPT and s < hi and e > lo:
                lo, hi = min(lo, s), max(hi, e)
        if any(s < hi and e > lo for s, e in kept):
            left.append((a, b))
            continue
        got = read_clause(toks[lo:hi])
        if got is None and lo > 0 and toks[lo - 1] == ",":
            # "in green and white, alternating": a trailing cue belongs to the clause before the comma
            lo2 = lo - 1
            while lo2 > 0 and not _clause_break(toks, lo2 - 1) and not any(s <= lo2 - 1 < e for s, e in kept):
                lo2 -= 1
            if lo2 < lo - 1 and not any(s < hi and e > lo2 for s, e in kept):
                got = read_clause(toks[lo2:hi])
                lo = lo2 if got is not None else lo
        after_size = any(e == a and p[0] in ("size", "base", "total") for (_, p), e in zip(parts_at, ends))
        if got is None and after_size and all(t in _SIZE_WORDS for t in toks[a:b]):
            for i in range(a, b):  # "a base 9 blocks wide": the size word after a size said
                read[i] = True
            continue
        if got is None and all(t in GLUE for t in toks[a:b]):
            # "a tower standing 3 blocks tall": words of no meaning between parts read already
            for i in range(a, b):
                read[i] = True
            continue
        if got is None:
            left.append((a, b))
            continue
        keep = [i for i, ((s, _), e) in enumerate(zip(parts_at, ends)) if not (lo <= s and e <= hi)]
        parts_at = [parts_at[i] for i in keep] + [(lo, tuple(p)) for p in got]
        ends = [ends[i] for i in keep] + [hi] * len(got)
        order = sorted(range(len(parts_at)), key=lambda i: parts_at[i][0])
        parts_at, ends = [parts_at[i] for i in order], [ends[i] for i in order]
        for i in range(lo, hi):
            read[i] = True
    return parts_at, ends, [r for r in left if not all(read[r[0] : r[1]])]


def _merge(a: Kind, b: Kind, text: str) -> Kind:
    for x, y in ((a.color, b.color), (a.shape, b.shape)):
        if x and y and x != y:
            raise ReadFailure(
                "conflict",
                f'cannot read "{text.strip()}": two different object filters ("{a.text(True)}" and "{b.text(True)}")',
                (a.text(True), b.text(True)),
            )
    return Kind(a.color or b.color, a.shape or b.shape)


def _bad_size(text: str, what: str, n: int, limit: int) -> ReadFailure:
    why = "at least 1" if n < 1 else f"at most {limit}"
    return ReadFailure(
        "bad_size", f'cannot build "{text.strip()}": {what} "{n}" is impossible (it must be {why})', (str(n),)
    )


def _assemble(
    text: str,
    concept: str,
    parts: list[tuple[object, ...]],
    ignored: tuple[str, ...],
    name_words: tuple[str, ...],
    new: bool,
) -> PlainReading:
    sizes: tuple[int, ...] = ()
    kind = Kind()
    out: list[Constraint] = []
    said_size = any(p[0] in ("size", "total", "base") or isinstance(p[-1], SameSizeAs) for p in parts)
    for p in parts:
        tag = p[0]
        if tag == "size":
            got = tuple(int(v) for v in p[1])  # type: ignore[attr-defined]
            for v in got:
                if not 1 <= v <= MAX_SIZE:
                    raise _bad_size(text, "size", v, MAX_SIZE)
            if sizes and got != sizes:
                raise ReadFailure(
                    "conflict", f'cannot read "{text.strip()}": two sizes ({sizes[0]} and {got[0]})', ()
                )
            sizes = got
        elif tag == "total":
            out.append(_total(text, int(p[1])))  # type: ignore[call-overload]
        elif tag == "base":
            n = int(p[1])  # type: ignore[call-overload]
            if not 1 <= n <= 2 * MAX_SIZE:
                raise _bad_size(text, "a base width of", n, 2 * MAX_SIZE)
            out.append(BaseWidth(n))
        elif tag == "filter":
            kind = _merge(kind, p[1], text)  # type: ignore[arg-type]
        elif tag == "nkind":
            n, k = int(p[1]), p[2]  # type: ignore[call-overload]
            assert isinstance(k, Kind)
            if said_size and n == 0 and k != Kind():
                out.append(NoneOf(k))  # "with zero red blocks": none of them
            elif said_size:
                out.append(CountOf("exactly", n, k) if k != Kind() else _total(text, n))
            else:
                out.append(_total(text, n))
                kind = _merge(kind, k, text)
        elif tag == "counts":
            pairs = list(p[1])  # type: ignore[call-overload]
            out += [CountOf("exactly", int(n), k) for n, k in pairs]
            if not said_size:
                out.append(_total(text, sum(int(n) for n, _ in pairs)))
        elif tag == "c":
            c = p[1]
            if isinstance(c, Only) and c.subject == Kind():
                continue
            out.append(c)  # type: ignore[arg-type]
    return PlainReading(
        concept, sizes, kind, tuple(dict.fromkeys(out)), ignored, name_words, new, tuple(parts)
    )


def _total(text: str, n: int) -> Total:
    if not 1 <= n <= MAX_TOTAL:
        raise _bad_size(text, "a total of", n, MAX_TOTAL)
    return Total(n)

"""Constraint clauses read by their cue words, whatever the sentence frame.

The phrase patterns (spg.agent.phrase_patterns) read the frames they know. A clause they leave
words of unread ("keep the red blocks away from the blue ones", "each block has its own colour",
"that goes red, blue, red, blue and so on") is read here instead, compositionally: every word of
the clause is classified on its own — a colour or shape word (a kind), a number, an attribute
("colour", "shape"), a cue word of one constraint family, or a glue word (verbs and function words
that carry no constraint: "keep", "give", "has", "its", "should") — and a small rule per
constraint family builds the constraint from the cues present and the kinds they scope over.
A clause holding a word of none of these classes (a misspelling, "frobnicate") is not read here,
so the reader still refuses it and names the word.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import cast

from spg.agent.constraints import (
    AdjacentDiffer,
    AllDifferent,
    AllSame,
    Alternating,
    Attribute,
    CountOf,
    CountOp,
    Kind,
    Near,
    NeighbourImplies,
    NoneOf,
    NotNear,
    Only,
    Place,
    Position,
    Rest,
    SameAsNeighbour,
)
from spg.agent.phrase_slots import COLOUR_WORDS, NUMBERS, SHAPE_WORDS

Part = tuple[object, ...]

# cue phrase -> (family, value); the longest phrase at a position wins.
_CUE_TABLE: dict[str, tuple[str, str]] = {}


def _cues(family: str, phrases: str, value: str = "") -> None:
    for p in phrases.split(","):
        p = p.strip()
        if p:
            _CUE_TABLE[p] = (family, value)


_cues(
    "neg",
    "never, not, no, without, dont, do not, does not, doesnt, none, avoid, avoiding, exclude, excluding",
)
_cues(
    "neg",
    "except, leave out, leaving out, leave off, skip, skipping, free of, free from, lacking, nor, neither, "
    "nothing of, nothing, leave out anything, leave out any, keep out, keep out anything",
)
_cues(
    "neg",
    "excludes, excluded, omit, omits, omitting, omitted, lacks, lack, "
    "minus, forbid, forbidden, banned, ban, prohibited, shouldnt, mustnt, cant, cannot, wont, isnt, arent, "
    "wouldnt, couldnt",
)
_cues("neg", "kept from, keep from, keeps from, prevented from, prevent, stop, stopped from, refrain from")
_cues(
    "apart",
    "distance, at a distance, isolated, isolate, away, apart, separate, separated, far, far from, away from, "
    "apart from, clear of, separating, separates",
)
_cues(
    "adj", "next to, beside, touch, touching, touches, touched, adjacent, adjacent to, near, near to, nearby"
)
_cues(
    "adj", "neighbour, neighbours, neighbor, neighbors, neighbouring, neighboring, bordering, border, borders"
)
_cues(
    "adj",
    "against, alongside, side by side, right next to, in contact with, in contact, meet, meets, contact",
)
_cues("adj", "stacked on, stacked onto, piled on")
_cues("self", "each other, one another, themselves, together")
_cues("same", "uniformly, monochrome, monochromatic, single coloured, single colored")
_cues("same", "same, matching, match, matches, uniform, identical, consistent, just one")
_cues("same", "all one, share, shares, sharing, shared, in common, alike, similar, equal, the same")
_cues("diff", "different, distinct, unique, own, varied, various, differing, differently, no repeated")
_cues("diff", "differ, differs, vary, varies, varying, variety, assorted, contrasting, contrast, contrasts")
_cues("diff", "no repeating, no duplicate, separate colours, individual, its own, their own")
_cues("diff", "at most once, only once, just once, no more than once, once only, once each, once")
_cues(
    "alt", "alternate, alternating, alternates, alternately, alternation, turns, turn, in turn, taking turns"
)
_cues(
    "alt",
    "switch, switches, switching, swap, swaps, swapping, then, so on, and so on, so forth, and so forth",
)
_cues(
    "alt",
    "etc, pattern, back and forth, by turns, interleaved, interleave",
)
_cues(
    "repeat",
    "twice, again, more than once, repeat, repeats, repeating, repeated, repetition, recurring, recur, recurs, "
    "reuse, reused",
)
_cues(
    "alt", "cycle, cycles, cycling, rotate, rotating, change, changes, changing, toggle, toggles, flip, flips"
)
_cues("alt", "each time, every other, over and over, one after the other, one after another")
for _w, _p in (
    ("bottom", "bottom"),
    ("lowest", "bottom"),
    ("bottommost", "bottom"),
    ("base", "bottom"),
    ("foot", "bottom"),
    ("ground", "bottom"),
    ("underneath", "bottom"),
    ("top", "top"),
    ("highest", "top"),
    ("topmost", "top"),
    ("uppermost", "top"),
    ("summit", "top"),
    ("topped, capped, crowned, roof, cap, crown", "top"),
    ("peak", "top"),
    ("tip", "top"),
    ("first", "first"),
    (
        "start, starts, begin, begins, beginning, starting, open, opens, opening, lead, leads, leading",
        "first",
    ),
    ("last, final, finally, end, ends, ending, finish, finishes, finishing, close, closes, closing", "last"),
    ("middle, centre, center, central, halfway, midpoint", "middle"),
):
    _cues("place", _w, _p)
_cues("place", "each end, both ends, either end, the ends, its ends, two ends", "ends")
for _w, _op in (
    (
        "at least, no fewer than, not fewer than, no less than, not less than, a minimum of, minimum of",
        "at least",
    ),
    ("at the least, at the very least, at minimum, minimum, or more, or above, and up, min", "at least"),
    ("at most, no more than, not more than, up to, a maximum of, maximum of, at maximum, maximum", "at most"),
    (
        "at the most, at the very most, or fewer, or less, max, a max of, tops, not exceeding, no greater than",
        "at most",
    ),
    ("exactly, precisely, exact", "exactly"),
    ("fewer than, less than", "fewer"),
    ("more than, greater than", "more"),
):
    _cues("op", _w, _op)
_cues(
    "only",
    "only, just, everything, entirely, exclusively, solely, purely, nothing but, nothing except, completely",
)
_cues(
    "only", "wholly, fully, totally, all of it, the whole thing, whole thing, throughout, all over, only ever"
)
_cues("all", "all, every, each, any, all of, all the")
# A neighbour's direction ("the block below it", "the one to its right"): the neighbour family.
for _w, _d in (
    ("below, beneath, under, block underneath, one underneath, block under, directly below", "below"),
    ("above, on top of, sitting on, resting on, placed on, lying on, stacked on top of", "top"),
    ("behind, block behind, one behind", "back"),
    ("in front of", "front"),
    ("to the left of, to its left, on its left, to their left, on their left, left of", "left"),
    ("to the right of, to its right, on its right, to their right, on their right, right of", "right"),
):
    _cues("dir", _w, _d)
_cues("same", "coloured like, colored like, shaped like")

# Words that carry no constraint of their own (verbs of having, being, placing, keeping, and
# function words): skipped, never a reason to refuse a clause.
GLUE = frozenset(
    """a an the of with using use uses used in on at to for from by into onto out made built make makes
    and or but also so that which who whose where when while such as like it its it's this these those
    them they their there here is are be been being was were am has have having had get gets got give
    gives giving let lets keep keeps kept stay stays staying remain remains sit sits sitting stand stands
    lie lies go goes going went run runs come comes put puts putting place places placed set paint
    painted colour coloured color colored include includes including included contain contains
    containing hold holds holding feature features featuring show shows see look looks appear appears
    want wanted need needs needed like please should must will shall can could may might would ought
    has_to do does did very really always ever sure make_sure ensure whole way time times piece part
    parts please also too both either other others rest remaining way style look sort kind of ones
    all just entire throughout block blocks cube cubes brick bricks item items thing things object
    objects one structure build building form shape_of thing stuff across along up down over
    i you we me us my your our well off right between among amongst take takes taking taken another
    mix mixes mixed mixing combine combines combined
    standing stands measuring measures reaching reaches rising rises whatsoever at_all
    consist consists consisting composed comprising comprised comprise constructed assembled formed
    create created creating arrange arranged arranging stack stacked stacking pile piled lay laid
    line lined place placing positioned position choose chose chosen pick picked select selected
    allow allowed allows permit permitted okay ok fine wish prefer preferred rather there's theres
    whats what how many much should've every_single certain certainly definitely absolutely
    layer layers level levels tier tiers floor floors course courses storey storeys section
    keeping letting making getting ensuring leaving having
    actually alright anyway appearing basically become becomes became carefully cheers correctly ensures
    gently hopefully honestly ideally kindly maybe neatly nicely now perhaps possibly preferably probably
    properly quickly require requires required requiring simply slowly strictly supposed thanks thank
    truly try tries trying usually willing guarantee guaranteed occur occurs occurring itself
    thats heres youre im ive id youd theyre
    utilising utilizing employing employ utilise utilize subject constraint constraints condition conditions
    requirement requirements rule rules restriction provided given wherein whereby possesses possess
    possessing parameter value whatever""".split()
)
_ATTR = {
    "colour": "color",
    "color": "color",
    "colours": "color",
    "colors": "color",
    "shade": "color",
    "shades": "color",
    "hue": "color",
    "hues": "color",
    "shape": "shape",
    "shapes": "shape",
    "type": "shape",
    "types": "shape",
}
# Everyday words for a number of blocks ("a couple of red blocks").
_MORE_NUMBERS = {"couple": 2, "pair": 2, "both": 2, "single": 1, "lone": 1}
_FILTER_WORDS = frozenset("using use uses with of from in out made built".split())
_MAX_CUE = max(len(p.split()) for p in _CUE_TABLE)
PLACE_WORDS = frozenset(w for w, (f, _) in _CUE_TABLE.items() if f == "place" and " " not in w)
# Words a clause may hold: never taken for an unknown colour word before a shape word.
CUE_WORDS = frozenset(w for w in _CUE_TABLE if " " not in w) | GLUE | frozenset(_ATTR)


@dataclass
class _Items:
    kinds: list[tuple[int, Kind]] = field(default_factory=list)
    numbers: list[tuple[int, int]] = field(default_factory=list)
    cues: list[tuple[int, str, str]] = field(default_factory=list)  # (position, family, value)
    attrs: list[str] = field(default_factory=list)
    filter_word: bool = False

    def families(self) -> set[str]:
        return {f for _, f, _ in self.cues}

    def values(self, family: str) -> list[tuple[int, str]]:
        return [(p, v) for p, f, v in self.cues if f == family]


def _kind_at(toks: list[str], pos: int) -> tuple[Kind, int] | None:
    """[colour] [shape word] at pos (known colours only), the longest."""
    colour = COLOUR_WORDS.get(toks[pos]) if pos < len(toks) else None
    p = pos + 1 if colour else pos
    if p < len(toks) and toks[p] in ("coloured", "colored"):
        p += 1
    best: tuple[str | None, int] | None = None
    for words, shape in SHAPE_WORDS.items():
        if tuple(toks[p : p + len(words)]) == words and (best is None or p + len(words) > best[1]):
            best = (shape, p + len(words))
    if (
        best is None
        and p < len(toks)
        and toks[p] in ("block", "blocks", "ones", "one", "bricks", "brick", "pieces", "piece")
    ):
        if colour:
            best = (None, p + 1)
    if colour or (best and best[0]):
        return Kind(colour, best[0] if best else None), best[1] if best else p
    return None


def _classify(toks: list[str]) -> _Items | None:
    """Every word of the clause classified, or None when one fits no class."""
    items = _Items()
    pos = 0
    n = len(toks)
    while pos < n:
        t = toks[pos]
        cue = None
        for k in range(min(_MAX_CUE, n - pos), 0, -1):
            got = _CUE_TABLE.get(" ".join(toks[pos : pos + k]))
            if got:
                cue = (k, got)
                break
        kind = _kind_at(toks, pos)
        if kind and (cue is None or kind[1] - pos >= cue[0]) and not (t == "one" and kind[0].color is None):
            items.kinds.append((pos, kind[0]))
            pos = kind[1]
            continue
        if cue and cue[0] > 1:  # a cue of several words first ("both ends" is no count of two)
            items.cues.append((pos, *cue[1]))
            pos += cue[0]
            continue
        if t in ("one", "single") and pos + 1 < n and toks[pos + 1] in _ATTR:  # "one colour"
            items.cues.append((pos, "same", ""))
            pos += 1
            continue
        if t in _MORE_NUMBERS:
            items.numbers.append((pos, _MORE_NUMBERS[t]))
            pos += 1
            continue
        if (
            t.isdigit()
            or (t in NUMBERS and t not in ("one", "a_dozen"))
            or (t == "one" and _kind_at(toks, pos + 1))
        ):
            items.numbers.append((pos, int(t) if t.isdigit() else NUMBERS[t]))
            pos += 1
            continue
        if cue:
            items.cues.append((pos, *cue[1]))
            pos += cue[0]
            continue
        if t in _ATTR:
            items.attrs.append(_ATTR[t])
        elif t in _FILTER_WORDS:
            items.filter_word = True
        elif t not in GLUE and t not in ",.;:!?":
            return None
        pos += 1
    return items


def _attribute(items: _Items, values: tuple[Kind, ...] = ()) -> Attribute:
    if items.attrs:
        return cast(Attribute, items.attrs[0])
    if values and not all(v.color for v in values):
        return "shape"
    return "color"


def read_clause(toks: list[str]) -> list[Part] | None:
    """The parts a constraint clause reads as (None when the cues do not compose into one)."""
    items = _classify(toks)
    if items is None or not (items.kinds or items.cues or items.attrs):
        return None
    fam = items.families() - {"all"}
    kinds = [k for _, k in items.kinds]
    ranged = _between(toks, items)
    if ranged is not None:
        return ranged
    # counted kinds: a number right before a kind ("at most 2 white blocks", "three blue")
    counted = [(p, n) for p, n in items.numbers if _kind_after(toks, items, p) is not None]
    if counted and not (fam - {"op", "only"}):
        return _counts(toks, items, counted)
    if "dir" in fam:
        return _neighbour(items, fam)
    if fam & {"adj", "apart"}:
        return _near(items, kinds, fam, counted)
    if "place" in fam and kinds and not (fam - {"place", "neg"}) and "neg" not in fam:
        return _places(items)
    if "repeat" in fam:  # "no block repeats a colour"; "a repeating red, white pattern"
        if "neg" in fam and not kinds and not (fam - {"repeat", "neg", "same"}):
            return [("c", AllDifferent(_attribute(items)))]
        fam = (fam - {"repeat"}) | {"alt"}
    if "alt" in fam or _repeats(kinds):
        values = tuple(dict.fromkeys(kinds))
        if len(values) >= 2 and not (fam - {"alt"}) and not items.numbers:
            attr = _attribute(items, values)
            shapes = {v.shape for v in values} - {None}
            if attr == "color" and len(shapes) == 1 and all(v.color for v in values):
                # "red and blue cubes, alternating": the blocks are cubes, their colours alternate
                colours = tuple(dict.fromkeys(Kind(v.color) for v in values))
                return [("filter", Kind(None, shapes.pop())), ("c", Alternating(attr, colours))]
            return [("c", Alternating(attr, values))]
        if not values and items.attrs and not (fam - {"alt", "diff"}):
            return [("c", Alternating(_attribute(items)))]
        return None
    if fam & {"same", "diff"} and not kinds:
        if "diff" in fam or {"neg", "same"} <= fam:
            return [("c", AllDifferent(_attribute(items)))]
        if fam <= {"same", "only"}:
            return [("c", AllSame(_attribute(items)))]
        return None
    if "neg" in fam and kinds and not (fam - {"neg"}) and not items.numbers:
        return [("c", NoneOf(k)) for k in kinds]
    if kinds and not items.numbers and not (fam - {"only"}):
        if "only" in fam or any(f == "all" for _, f, _ in items.cues):
            if len(kinds) == 1:
                return [("c", Only(kinds[0]))]
            return [("c", Rest(kinds[-1], tuple(kinds[:-1])))]
        if items.filter_word and len(kinds) == 1:
            return [("filter", kinds[0])]
    return None


_BETWEEN = frozenset(
    "or more fewer less above and up of the which them whom are is be should must its their these those "
    "blocks block ones have has to will need needs shall can".split()
)


def _between(toks: list[str], items: _Items) -> list[Part] | None:
    """'between 1 and 2 green blocks': at least the one, at most the other."""
    if len(items.numbers) != 2 or len(items.kinds) != 1 or items.families() - {"all"}:
        return None
    (p, a), (q, b) = items.numbers
    k_at = items.kinds[0][0]
    if (
        p > 0
        and toks[p - 1] in ("between", "from")
        and toks[p + 1 : q] in (["and"], ["to"])
        and k_at == q + 1
    ):
        k = items.kinds[0][1]
        return [("c", CountOf("at least", min(a, b), k)), ("c", CountOf("at most", max(a, b), k))]
    return None


def _kind_after(toks: list[str], items: _Items, p: int) -> int | None:
    """The position of the kind a number at p counts: right after it, or after an op in between
    ("2 or more red blocks")."""
    for q, _ in items.kinds:
        if q > p:
            return q if all(t in _BETWEEN for t in toks[p + 1 : q]) else None
    return None


def _repeats(kinds: list[Kind]) -> bool:
    """'red, blue, red, blue': a list of kinds that comes back to its first one."""
    return len(kinds) >= 3 and kinds[0] in kinds[1:] and len(set(kinds)) >= 2


def _counts(toks: list[str], items: _Items, counted: list[tuple[int, int]]) -> list[Part] | None:
    at = dict(items.kinds)
    if len(counted) != len(items.kinds):
        return None
    kinds_at = {p: at[cast(int, _kind_after(toks, items, p))] for p, _ in counted}
    ops = items.values("op")
    if not ops and "only" not in items.families():
        if len(counted) == 1:
            p, n = counted[0]
            return [("c", NoneOf(kinds_at[p]))] if n == 0 else [("nkind", n, kinds_at[p])]
        shape = kinds_at[counted[-1][0]].shape
        pairs = tuple((n, Kind(kinds_at[p].color, kinds_at[p].shape or shape)) for p, n in counted)
        return [("counts", pairs)]
    out: list[Part] = []
    for p, n in counted:
        before = [v for q, v in ops if q < p]
        op = before[-1] if before else (ops[0][1] if ops else "exactly")
        if op == "fewer":
            op, n = "at most", n - 1
        elif op == "more":
            op, n = "at least", n + 1
        k = kinds_at[p]
        if n == 0 and op in ("exactly", "at most"):
            out.append(("c", NoneOf(k)))
        elif n >= 0:
            out.append(("c", CountOf(cast(CountOp, op), n, k)))
        else:
            return None
    return out


def _near(
    items: _Items, kinds: list[Kind], fam: set[str], counted: list[tuple[int, int]]
) -> list[Part] | None:
    negative = bool(fam & {"neg", "apart"})
    if negative and [n for _, n in counted] == [2]:  # "don't let two blue blocks touch": a pair, not a count
        counted = []
    if not negative and [n for _, n in counted] == [1] and {v for _, v in items.values("op")} <= {"at least"}:
        counted, fam = [], fam - {"op"}  # "touching at least one white block": some white block
    if fam - {"adj", "apart", "neg", "self", "same", "diff"} or counted:
        return None
    if not kinds:
        if items.attrs and ("diff" in fam or {"neg", "same"} <= fam):
            return [("c", AdjacentDiffer(_attribute(items)))]
        return None
    if fam & {"same", "diff"}:
        return None
    subject, others = kinds[0], tuple(dict.fromkeys(kinds[1:]))
    if not others:
        others = (subject,)
    if negative:
        return [("c", NotNear(subject, others))]
    return [("c", Near(subject, others))]


def _neighbour(items: _Items, fam: set[str]) -> list[Part] | None:
    """'every block has the colour of the block below it' (same as the neighbour in a direction;
    differ/no/not: a different one); 'any block to the left of a green block is yellow' (a block
    in that direction of the kind after the direction is of the other kind)."""
    dirs = items.values("dir")
    if len(dirs) != 1 or items.numbers:
        return None
    at, direction = dirs[0]
    kinds = items.kinds
    rest = fam - {"dir", "all"}
    if not kinds and rest <= {"same", "diff", "neg"}:
        same = not (rest & {"diff", "neg"})
        return [("c", SameAsNeighbour(_attribute(items), direction, same))]
    after = [k for p, k in kinds if p > at]
    if len(kinds) == 2 and len(after) >= 1 and not rest:
        condition = after[0]
        consequence = next(k for _, k in kinds if k is not condition)
        return [("c", NeighbourImplies(direction, condition, consequence))]
    return None


def _places(items: _Items) -> list[Part] | None:
    places = items.values("place")
    kinds = items.kinds
    if len(kinds) == 1 and len(places) > 1 and all(p < kinds[0][0] for p, _ in places):
        kinds = kinds * len(places)  # "the first and last blocks are red"
    if not places or len(places) != len(kinds):
        return None
    out: list[Part] = []
    for (_, v), (_, k) in zip(places, kinds):
        names: tuple[str, ...] = ("first", "last") if v == "ends" else (v,)  # "a blue block at each end"
        out += [("c", Position(cast(Place, place), k)) for place in names]
    return out

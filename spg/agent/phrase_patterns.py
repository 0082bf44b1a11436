"""The phrase patterns of everyday instructions, and what each one reads as.

Each pattern (spg.agent.word_patterns) builds a list of parts: ("size", values), ("total", n),
("base", n), ("filter", Kind), ("nkind", n, Kind) (a counted kind: a total and the filter, or a
count when a size is said), ("counts", ((n, Kind), ...)), ("c", constraint), ("concept", name),
("verb", concept or ""), ("filler",).
"""

from __future__ import annotations

from typing import Callable, cast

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
    SameSizeAs,
)
from spg.agent.word_patterns import Captures, Pattern, compile_pattern

Part = tuple[object, ...]
Build = Callable[[Captures], list[object]]

_MODAL = "?should|must|will|shall|can|has_to|have_to|needs_to|need_to|ought_to"
_BE = "?is|are|be|being"
_FPREP = (
    "using|with|of|from|in|out_of|made_of|made_from|made_with|made_out_of|made_up_of|built_from|built_with|"
    "built_out_of|consisting_of|composed_of|by_using|use"
)
_UNITS = "steps|step|levels|level|layers|layer|tiers|tier|floors|floor|storeys|storey|stories|story"
_ADJ = "high|tall|long|wide|big|large|deep|across"
_ALL = "all|every|each|all_the|all_of_the|each_of_the|every_one_of_the"
_OP = {
    "exactly": "exactly",
    "at_least": "at least",
    "no_fewer_than": "at least",
    "not_fewer_than": "at least",
    "no_less_than": "at least",
    "not_less_than": "at least",
    "at_most": "at most",
    "no_more_than": "at most",
    "not_more_than": "at most",
    "up_to": "at most",
}


def _k(c: Captures, name: str = "kind") -> Kind:
    return cast(Kind, c[name])


def _ks(c: Captures, name: str) -> tuple[Kind, ...]:
    return cast(tuple[Kind, ...], c[name])


def _noun_kind(c: Captures) -> Kind:
    """The colour said with the shape of the noun it is said of ("none of the cubes are blue")."""
    k, shape = _k(c, "ckind"), c.get("noun")
    return Kind(k.color, k.shape or (shape if isinstance(shape, str) else None))


def _attr(c: Captures) -> Attribute:
    return cast(Attribute, c.get("attr", "color"))


def _size(c: Captures) -> list[object]:
    return [("size", (c["num"],))]


def _size_noun(c: Captures) -> list[object]:
    """'5 cubes high': the size, and the shape its noun names."""
    shape = c.get("noun")
    return _size(c) + ([("filter", Kind(None, shape))] if isinstance(shape, str) else [])


def _shared_rest(c: Captures) -> list[object]:
    """'using red and blue cubes': Rest when the colours share the last one's noun; 'red cubes and
    blue dice' is two object filters (refused as such), not read here."""
    kinds = _ks(c, "kinds")
    if len({k.shape for k in kinds}) > 1:
        return [("filter", kinds[0]), ("filter", kinds[-1])]
    return [("c", Rest(kinds[-1], kinds[:-1]))]


def _count_op(words: str) -> Build:
    op = cast(CountOp, _OP[words])

    def build(c: Captures) -> list[object]:
        return [("c", CountOf(op, cast(int, c["num"]), _k(c)))]

    return build


def _counts(c: Captures) -> list[object]:
    kinds = _share([_k(c, "a"), _k(c, "b")] + ([_k(c, "d")] if "d" in c else []))
    nums = [cast(int, c["n1"]), cast(int, c["n2"])] + ([cast(int, c["n3"])] if "n3" in c else [])
    return [("counts", tuple(zip(nums, kinds)))]


def _share(kinds: list[Kind]) -> tuple[Kind, ...]:
    last = kinds[-1].shape
    return tuple(Kind(k.color, last) if k.shape is None else k for k in kinds)


def _alt(c: Captures) -> list[object]:
    values = tuple(dict.fromkeys(_ks(c, "kinds")))  # "red, blue, red, blue": red and blue
    attr: Attribute = "color" if all(v.color for v in values) else "shape"
    shapes = {v.shape for v in values}
    if attr == "color" and len(shapes) == 1 and None not in shapes:
        # "alternating white and red cubes": the blocks are cubes, their colours alternate
        return [
            ("filter", Kind(None, shapes.pop())),
            ("c", Alternating(attr, tuple(Kind(v.color) for v in values))),
        ]
    return [("c", Alternating(attr, values))]


def _pos(place: str | None = None) -> Build:
    def build(c: Captures) -> list[object]:
        return [("c", Position(cast(Place, place or c["place"]), _k(c, "ckind")))]

    return build


def _neighbour(same: bool) -> Build:
    return lambda c: [("c", SameAsNeighbour(_attr(c), cast(str, c["dir"]), same))]


def _filler(_: Captures) -> list[object]:
    return [("filler",)]


RULES: list[tuple[str, Build]] = [
    # ---- sizes ----
    (
        "?of|with|having|at ?a|an|the size|height|length|width|side_length|side ?parameter|value ?of|is|=|equal_to|: "
        "<num>",
        _size,
    ),
    ("?of|with|in <num> size|sized", _size),  # "a column of 5 size"
    ("sized|sized_at|size_of <num>", _size),
    ("?of|at ?size <num:a> by|x|times <num:b>", lambda c: [("size", (c["a"], c["b"]))]),
    ("?that|which ?is|are <num> ?<noun> " + _ADJ, _size_noun),
    ("?it|that|which " + _MODAL + " be|is|are <num> ?<noun> " + _ADJ, _size_noun),
    ("?of|with|having|in <num> " + _UNITS + " ?high|tall", _size),
    ("that|which ?is|are|has <num> " + _UNITS + " ?high|tall", _size),
    (
        "?whose|with|having|and ?a|an|its|the base|bottom_layer|bottom_row|bottom_level ?layer ?is|of ?<num> ?<noun> "
        "wide|across",
        lambda c: [("base", c["num"])],
    ),
    (
        "?with|and|having|whose|that_is ?a|an|its|the base ?layer ?is|of <num> ?<noun>",
        lambda c: [("base", c["num"])],
    ),
    (
        "?with|and|having|whose|that_is ?a|an|its|the base|bottom|lowest row|layer|level|tier ?has|holds|contains|of "
        "?exactly <num> <noun>",
        lambda c: [("base", c["num"])],
    ),
    (
        "?with|and|having|whose|that_is ?a|an|its|the base has|holds|contains ?exactly <num> <noun>",
        lambda c: [("base", c["num"])],
    ),
    (  # "a pyramid with a 5-wide base", "on a 7 block wide bottom row"
        "?with|and|having|on|over ?a|an|its|the <num> ?<noun> wide|across base|bottom ?layer|row|level",
        lambda c: [("base", c["num"])],
    ),
    (
        "?that|which ?is|are <num> ?<noun> wide|across at|on the|its base|bottom",
        lambda c: [("base", c["num"])],
    ),
    # ---- totals and counted kinds ----
    ("?of|with|using|in ?a|an|the total ?of|number_of <num> ?<noun>", lambda c: [("total", c["num"])]),
    ("in total <num> ?<noun>", lambda c: [("total", c["num"])]),
    ("of <num>", lambda c: [("total", c["num"])]),  # "a tower of 6"
    ("<num> <noun> in_total|total|altogether|overall|all_together|in_all", lambda c: [("total", c["num"])]),
    ("?" + _FPREP + " ?the|some|exactly <num> <kind>", lambda c: [("nkind", c["num"], _k(c))]),
    (
        "?" + _FPREP + " ?the <num> <kind> in_total|altogether|all_together|in_all",
        lambda c: [("total", c["num"]), ("filter", _k(c))],
    ),
    (
        "?" + _FPREP + "|containing|that_has|having ?exactly <num:n1> <ckind:a> and|, <num:n2> <ckind:b>",
        _counts,
    ),
    (
        "?"
        + _FPREP
        + "|containing|that_has|having ?exactly <num:n1> <ckind:a> , <num:n2> <ckind:b> and <num:n3> <ckind:d>",
        _counts,
    ),
    # ---- the object filter ----
    (_FPREP + " ?the|some <kind>", lambda c: [("filter", _k(c))]),
    (  # "made of red and blue cubes": every block is one of them (colours sharing one noun)
        "using|use|with|from|out_of|made_of|made_from|made_out_of|built_from|built_with|built_out_of "
        "?the|some ?a_mix_of|a_mixture_of|both <kinds>",
        _shared_rest,
    ),
    ("<kind> ?coloured|colored", lambda c: [("filter", _k(c))]),
    ("<kinds> ?coloured|colored", _shared_rest),  # "a red and white tower": every block one of them
    # ---- only / none ----
    ("?use|using|with|from|of|made_of|out_of only|just <skind:kind> ?only", lambda c: [("c", Only(_k(c)))]),
    ("<skind:kind> only", lambda c: [("c", Only(_k(c)))]),
    (_FPREP + " ?the <skind:kind> only", lambda c: [("c", Only(_k(c)))]),
    ("blocks|block|objects|pieces|bricks|any_blocks only", _filler),
    (  # "from whatever blocks are around", "with any blocks you like": no constraint
        "?from|with|using|of|out_of any|whatever|available|some|the_available blocks|block|pieces|bricks|ones "
        "?you_like|you_want|you_have|are_around|there_are|are_available|available|at_hand|you_can_find|are_there",
        _filler,
    ),
    (
        "?and|with|where|so_that|such_that "
        + _ALL
        + " ?of ?the|them ?<noun> "
        + _MODAL
        + " ?be|are|is|being <ckind>",
        lambda c: [("c", Only(_k(c, "ckind")))],
    ),
    ("all <ckind>", lambda c: [("c", Only(_k(c, "ckind")))]),
    (
        "?and|with|but|use|using no|without|without_any|not_any <skind:kind> ?at_all|allowed",
        lambda c: [("c", NoneOf(_k(c)))],
    ),
    (
        "everything|all_of_it ?is|in|should_be|must_be|be ?a|an <ckind>",
        lambda c: [("c", Only(_k(c, "ckind")))],
    ),
    ("dont|do_not|don't use ?any <skind:kind>", lambda c: [("c", NoneOf(_k(c)))]),
    (
        "?with|using|in|of anything|everything|all|any_colour|any_color|any_blocks but|except|other_than|apart_from "
        "<skind:kind>",
        lambda c: [("c", NoneOf(_k(c)))],
    ),
    (
        "?in|of|with|using any|whatever|every|all_kinds_of|any_kind_of|any_old colour|color|colours|colors|shape|"
        "shapes|kind|kinds|type|types ?of_block|of_blocks ?is_fine|will_do|you_like|is_ok|is_okay",
        _filler,
    ),
    ("make|paint|colour|color it|them|everything ?all ?in <ckind>", lambda c: [("c", Only(_k(c, "ckind")))]),
    ("no <noun> " + _MODAL + " " + _BE + " ?a|an <ckind>", lambda c: [("c", NoneOf(_noun_kind(c)))]),
    (
        "none of the <noun> " + _MODAL + " " + _BE + " ?a|an <ckind>",
        lambda c: [("c", NoneOf(_noun_kind(c)))],
    ),
    # ---- counts ----
    *[
        (
            "?with|where|and|having|so_that|such_that "
            + op
            + " <num> ?of ?the|them ?<noun> "
            + _MODAL
            + " "
            + _BE
            + " ?a|an <skind:kind>",
            _count_op(op),
        )
        for op in _OP
    ],
    *[
        (
            "?with|where|and|having|containing|that_has|which_has|that_have|that_contains|using "
            + op
            + " <num> <skind:kind>",
            _count_op(op),
        )
        for op in _OP
    ],
    (
        "?with|where|and <num> of_them|of_the_blocks " + _MODAL + " " + _BE + " <skind:kind>",
        _count_op("exactly"),
    ),
    (
        "?and ?the rest|others|remaining ?<noun> " + _MODAL + " " + _BE + " ?in|all_in|of ?a|an <skind:kind>",
        lambda c: [("c", Rest(_k(c), ()))],
    ),
    (
        "?and all|every other <noun> " + _MODAL + " " + _BE + " ?a|an <skind:kind>",
        lambda c: [("c", Rest(_k(c), ()))],
    ),
    # ---- positions ----
    (
        "?where|with|and|so_that|such_that|in_which|whose|that|but ?the|its <place> "
        "?layer|level|tier|floor|course|storey|row|part|section|bit|end ?<noun> ?of_it|of_them "
        + _MODAL
        + " ?is|are|be|being|=|=_to ?a|an <ckind>",
        _pos(),
    ),
    (
        "?that|which|and|so_that ?it "
        + _MODAL
        + " starts|start|begins|begin|starting|beginning with ?a|an <ckind>",
        _pos("first"),
    ),
    (
        "?that|which|and|so_that ?it "
        + _MODAL
        + " ends|end|ending|finishes|finish|finishing with|in|on ?a|an <ckind>",
        _pos("last"),
    ),
    ("?with|and|put ?a|an|the <ckind> first", _pos("first")),
    ("?with|and|put ?a|an|the <ckind> last", _pos("last")),
    ("?with|and|put ?a|an|the <ckind> at_the_bottom|on_the_bottom", _pos("bottom")),
    ("?with|and|put ?a|an|the <ckind> in_the_middle|in_the_centre|in_the_center", _pos("middle")),
    ("?with|and|put ?a|an|the <ckind> on_top|at_the_top", _pos("top")),
    # ---- all the same / all different ----
    (
        "?with|where|and|so_that|such_that ?all|every|each ?of ?the|them|its|their ?<noun> "
        + _MODAL
        + " ?are|is|be|in|of|have|has|sharing|share ?the same|one <attr>",
        lambda c: [("c", AllSame(_attr(c)))],
    ),
    (
        "?with|where|and|so_that|such_that ?all|every|each ?of ?the|them|its|their ?<noun> "
        + _MODAL
        + " ?are|is|be|in|of|have|has ?a|an single|one <attr>",
        lambda c: [("c", AllSame(_attr(c)))],
    ),
    (
        "?with|where|and|so_that|such_that ?make|give ?all|every|each ?of ?the|them|its|their ?<noun> "
        + _MODAL
        + " ?is|are|be|in|of|have|has ?a|an|all different|distinct|unique <attr>",
        lambda c: [("c", AllDifferent(_attr(c)))],
    ),
    (
        "?with|where|and|so_that|such_that no two ?<noun> "
        + _MODAL
        + " ?are|be|have|share|of|in|with ?the same <attr>",
        lambda c: [("c", AllDifferent(_attr(c)))],
    ),
    ("?with|in|of|using|in_which <num> different|distinct <attr>", lambda c: [("c", AllDifferent(_attr(c)))]),
    (
        "?whose|where|with|and ?the <noun> ?all|each "
        + _MODAL
        + " ?are|have|has|share|be ?all ?the same|one <attr>",
        lambda c: [("c", AllSame(_attr(c)))],
    ),
    ("?and|then|and_then call_it_a_day", _filler),
    (
        "?,|and|then|and_then stop|finish_up|be_done|youre_done|were_done|we_are_done|thats_it|thats_all ?.|!",
        _filler,
    ),
    (
        "?made_of|in|of|using|with|all_in|all_of ?just|only one|a_single|the_same <attr> ?only",
        lambda c: [("c", AllSame(_attr(c)))],
    ),
    # ---- alternation ----
    ("?using|with|in alternating|alternate|alternately ?between <kinds> ?<noun>", _alt),
    (
        "?with|using ?alternating|alternately|alternate <kinds> ?<noun> in_turns|taking_turns|in_turn|alternately|"
        "alternating|in_alternation|one_after_the_other",
        _alt,
    ),
    ("?with|using|in alternating|alternate <attr>", lambda c: [("c", Alternating(_attr(c)))]),
    (
        "?the|their ?<noun> <attr> " + _MODAL + " alternate|alternates",
        lambda c: [("c", Alternating(_attr(c)))],
    ),
    (
        "?where|so_that|such_that ?the <noun> " + _MODAL + " alternate|alternates ?in|between <attr>",
        lambda c: [("c", Alternating(_attr(c)))],
    ),
    ("?where|so_that|such_that ?the <noun> " + _MODAL + " alternate|alternates ?between|in <kinds>", _alt),
    # ---- near / not near ----
    (
        "?where|so_that|such_that|and no <kind:s> " + _MODAL + " " + _BE + " <adj> ?a|an|any <kindsor:o>",
        lambda c: [("c", NotNear(_k(c, "s"), _ks(c, "o")))],
    ),
    (
        "?where|so_that|such_that|and ?the <kind:s> "
        + _MODAL
        + " never|not "
        + _BE
        + " <adj> ?a|an|any <kindsor:o>",
        lambda c: [("c", NotNear(_k(c, "s"), _ks(c, "o")))],
    ),
    (
        "?where|so_that|such_that|and ?the <ckind:s> "
        + _MODAL
        + " ?never|not touch|be_next_to|be_adjacent|be_adjacent_to|be_beside ?each_other|one_another",
        lambda c: [("c", NotNear(_k(c, "s"), (_k(c, "s"),)))],
    ),
    (
        "?where|so_that|such_that|and ?the <ckind:s> "
        + _MODAL
        + " never|dont|do_not|dont_ever touch ?each_other|one_another",
        lambda c: [("c", NotNear(_k(c, "s"), (_k(c, "s"),)))],
    ),
    (
        "?where|so_that|such_that|and no two <ckind:s> "
        + _MODAL
        + " "
        + _BE
        + " ?ever <adj> ?each_other|one_another",
        lambda c: [("c", NotNear(_k(c, "s"), (_k(c, "s"),)))],
    ),
    (
        "?where|so_that|such_that|and no two <ckind:s> " + _MODAL + " touch|touches ?each_other|one_another",
        lambda c: [("c", NotNear(_k(c, "s"), (_k(c, "s"),)))],
    ),
    (
        "?where|so_that|such_that|and ?"
        + _ALL.replace("all|", "")
        + " <ckind:s> "
        + _MODAL
        + " "
        + _BE
        + " <adj> ?a|an|some|at_least_one <kindsor:o> ?one|block",
        lambda c: [("c", Near(_k(c, "s"), _ks(c, "o")))],
    ),
    # ---- more everyday phrasings of the kinds above ----
    (
        "?where|so_that|such_that|and ?the <kind:s> "
        + _MODAL
        + " "
        + _BE
        + " never|not <adj> ?a|an|any <kindsor:o>",
        lambda c: [("c", NotNear(_k(c, "s"), _ks(c, "o")))],
    ),
    (
        "?with|and|where no repeated|repeating|duplicate|duplicated <attr>",
        lambda c: [("c", AllDifferent(_attr(c)))],
    ),
    ("?where|so_that|such_that ?the|their <attr> " + _MODAL + " alternate|alternates ?between <kinds>", _alt),
    (
        "?where|so_that|such_that|and ?the <ckind:s> "
        + _MODAL
        + " "
        + _BE
        + " never|not <adj> each_other|one_another",
        lambda c: [("c", NotNear(_k(c, "s"), (_k(c, "s"),)))],
    ),
    (
        "?where|so_that|such_that|and every|each|any <ckind:s> "
        + _MODAL
        + " have|has ?a|an|at_least_one <kindsor:o> neighbour|neighbor",
        lambda c: [("c", Near(_k(c, "s"), _ks(c, "o")))],
    ),
    ("?with|where|and <num> <noun> " + _MODAL + " " + _BE + " ?a|an <ckind:kind>", _count_op("exactly")),
    ("next_to_each_other|next_to_one_another", lambda c: [("marker", "row")]),
    ("only use|using|take ?the <skind:kind>", lambda c: [("c", Only(_k(c)))]),
    (  # "only red and blue blocks": every block that is not red is blue
        "?use|using|with|from|of|made_of|out_of only|just <kinds>",
        lambda c: [("c", Rest(_ks(c, "kinds")[-1], _ks(c, "kinds")[:-1]))],
    ),
    (
        "?such_that|so_that|where|with|in_which no two neighbouring|neighboring|adjacent|touching|neighbour|neighbor"
        " <noun> " + _MODAL + " share|have ?a|the|one <attr>",
        lambda c: [("c", AdjacentDiffer(_attr(c)))],
    ),
    (
        "?such_that|so_that|where|with|in_which no two <noun> " + _MODAL + " share|have ?a|the|one <attr>",
        lambda c: [("c", AllDifferent(_attr(c)))],
    ),
    (
        "?where|so_that|such_that|with|and every|each|all ?the <noun> "
        + _MODAL
        + " have|has|is_in|in|are_in "
        "its|their own <attr>",
        lambda c: [("c", AllDifferent(_attr(c)))],
    ),
    ("?that|which|it goes|go|runs|run|reads ?like <kinds> ?and_so_on|etc|and_so_forth|and_on", _alt),
    (
        "?and|but|please keep ?the|all_the|any <ckind:s> away|apart from ?the|any <kindsor:o>",
        lambda c: [("c", NotNear(_k(c, "s"), _ks(c, "o")))],
    ),
    # ---- neighbour relations (the paper's phrasings) ----
    (
        "?such_that|so_that|where|with ?"
        + _ALL
        + " ?the <noun> "
        + _MODAL
        + " have|has|be|is ?the same <attr> as "
        "the|a <noun> <dir>",
        _neighbour(True),
    ),
    (
        "?such_that|so_that|where|with no <noun> "
        + _MODAL
        + " have|has|be|is the same <attr> as the|a <noun> <dir>",
        _neighbour(False),
    ),
    (
        "?such_that|so_that|where|with ?"
        + _ALL
        + " ?the <noun> "
        + _MODAL
        + " match|matches|shares|share ?the|its <attr> ?with|of the|a <noun> <dir>",
        _neighbour(True),
    ),
    (
        "?such_that|so_that|where|with ?the|a <noun> <rel> each|every|any|a|an <kind:c> "
        + _MODAL
        + " "
        + _BE
        + " ?a|an|always ?a|an <kind:q>",
        lambda c: [("c", NeighbourImplies(cast(str, c["rel"]), _k(c, "c"), _k(c, "q")))],
    ),
    (
        "?such_that|so_that|where|with "
        + _ALL
        + " ?the <noun> "
        + _MODAL
        + " have|has|be|is ?a different <attr> "
        "from|than|to the|a <noun> <dir>",
        _neighbour(False),
    ),
    (
        "?such_that|so_that|where|with no two ?neighbouring|neighboring|adjacent|touching|neighbour|neighbor <noun> "
        "?that_are|which_are <adj> each_other|one_another "
        + _MODAL
        + " have|share|be|are ?the same|of_the_same <attr>",
        lambda c: [("c", AdjacentDiffer(_attr(c)))],
    ),
    (
        "?such_that|so_that|where|with no two neighbouring|neighboring|adjacent|touching|neighbour|neighbor <noun> "
        + _MODAL
        + " have|share|be|are ?the same|of_the_same <attr>",
        lambda c: [("c", AdjacentDiffer(_attr(c)))],
    ),
    (
        "?such_that|so_that|where|with ?the neighbouring|neighboring|adjacent|touching|neighbour|neighbor <noun> "
        + _MODAL
        + " have|has|be|are different <attr>",
        lambda c: [("c", AdjacentDiffer(_attr(c)))],
    ),
    (
        "?such_that|so_that|where|with "
        + _ALL
        + "|any ?the <noun> ?that_is|which_is|lying|placed|sitting|that_sits <rel> "
        "a|an|the|any <kind:c> " + _MODAL + " " + _BE + " ?a|an <kind:q>",
        lambda c: [("c", NeighbourImplies(cast(str, c["rel"]), _k(c, "c"), _k(c, "q")))],
    ),
    # ---- sizes read off the scene ----
    ("?that|which ?is|are|has ?having ?the same <dim> as the ?existing <ref>", lambda c: [("ref", c["ref"])]),
    ("?that|which ?is|are ?just as " + _ADJ + " as the ?existing <ref>", lambda c: [("ref", c["ref"])]),
    ("?that|which ?is|are equal in <dim> to the ?existing <ref>", lambda c: [("ref", c["ref"])]),
    # ---- structure markers ----
    ("on_top_of|one_on_top_of ?each_other|one_another|the_other|another", lambda c: [("marker", "tower")]),
    ("stacked ?up ?on_top_of_each_other|on_top_of_one_another", lambda c: [("marker", "tower")]),
    ("in a line|row|straight_line", lambda c: [("marker", "row")]),
    ("side by side", lambda c: [("marker", "row")]),
    ("for_me|for_us|hi|hey|thanks|thank_you|cheers|if_you_can|if_possible", _filler),
    # ---- chat around the request: greetings, context, thanks (their words only as these phrases) ----
    (
        "hi|hello|hey|greetings|howdy|good_morning|good_afternoon|good_evening|good_day "
        "?robot|there|buddy|friend|mate|pal|again",
        _filler,
    ),
    (
        "?ok|okay|alright|so|now ?,|: ?for ?the next|next_one|another|one_more ?one|task|thing|up|please|time ?,|:",
        _filler,
    ),
    (
        "?today|now ?i_would_like|id_like|i_want|i_need|can|could|would ?you ?to help ?me ?out ?with_this",
        _filler,
    ),
    (
        "?that|it|this would_be|will_be|is ?really|so great|nice|lovely|perfect|awesome|good|wonderful|ideal|"
        "fantastic|amazing",
        _filler,
    ),
    (
        "thanks|thank_you|thx|many_thanks ?a_lot|so_much|very_much|a_million|in_advance|again ?!|.",
        _filler,
    ),
    ("please_and_thank_you|much_appreciated|appreciate_it|cheers_mate", _filler),
    ("nothing_fancy|keep_it_simple|nothing_special|just_a_simple_one|a_simple_one", _filler),
    (
        "subject_to|with|under|on|given ?the|a constraint|condition|requirement|rule|restriction ?that",
        _filler,
    ),
    (
        "if_you_can|if_possible|when_you_can|if_you_dont_mind|if_you_would|if_you_please|when_you_get_a_chance",
        _filler,
    ),
    ("this_time|for_now|right_now|again|today|buddy|friend|mate|pal|robot|yo", _filler),
    ("real_quick|quick|asap|right_away|straight_away", _filler),
]


def _same_size(c: Captures) -> list[object]:
    name, kind = cast(tuple[str, Kind], c["ref"])
    return [("c", SameSizeAs(name, kind))]


PATTERNS: list[Pattern] = [
    compile_pattern(src, _same_size if src.endswith("<ref>") else build) for src, build in RULES
]

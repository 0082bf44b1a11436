"""Helpers to write corpus entries: the expected reading of an instruction as JSON data.

An entry is ``{"text", "call", "constraints", "source"}``; `call` is the grounded call with the
size resolved (a total or a base width is solved by executing the concept's program at candidate
sizes, spg.agent.slots), `constraints` the typed constraints in RESULT.json's shape
(``{"kind", "args"}``, without the canonical text). A refusal entry is ``{"text", "refusal",
"words", "suggestion"}``. Nothing here reads instructions: the expected readings come from the
parameters the entries were written with.
"""

from __future__ import annotations

from functools import cache
from typing import Mapping

from spg.lang import ConceptDef

Json = dict[str, object]

# The words every part's generator fills its frames with (number words 0-10, the colours).
NUMBERS = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
COLOURS = ["red", "green", "blue", "yellow", "cyan", "magenta", "white", "orange", "purple", "gray"]
SHAPE_OF = {"cubes": "cube", "cube": "cube", "dice": "dice", "die": "dice", "lego": "lego", "legos": "lego"}


@cache
def _concepts() -> Mapping[str, ConceptDef]:
    from spg.concepts import paper_concepts

    return paper_concepts()


def kind(color: str | None = None, shape: str | None = None) -> Json:
    """A block kind as JSON."""
    return {"color": color, "shape": SHAPE_OF.get(shape, shape) if shape else None}


def total(n: int) -> Json:
    return {"kind": "total", "args": {"n": n}}


def base_width(n: int) -> Json:
    return {"kind": "base_width", "args": {"n": n}}


def position(place: str, color: str | None = None, shape: str | None = None) -> Json:
    return {"kind": "position", "args": {"place": place, "subject": kind(color, shape)}}


def all_same(attribute: str = "color") -> Json:
    return {"kind": "all_same", "args": {"attribute": attribute}}


def all_different(attribute: str = "color") -> Json:
    return {"kind": "all_different", "args": {"attribute": attribute}}


def count(op: str, n: int, color: str | None = None, shape: str | None = None) -> Json:
    return {"kind": "count", "args": {"op": op, "n": n, "subject": kind(color, shape)}}


def only(color: str | None = None, shape: str | None = None) -> Json:
    return {"kind": "only", "args": {"subject": kind(color, shape)}}


def none_of(color: str | None = None, shape: str | None = None) -> Json:
    return {"kind": "none", "args": {"subject": kind(color, shape)}}


def alternating(*colors: str, attribute: str = "color") -> Json:
    return {"kind": "alternating", "args": {"attribute": attribute, "values": [kind(c) for c in colors]}}


def not_near(subject: str, *others: str) -> Json:
    return {"kind": "not_near", "args": {"subject": kind(subject), "others": [kind(o) for o in others]}}


def near(subject: str, *others: str) -> Json:
    return {"kind": "near", "args": {"subject": kind(subject), "others": [kind(o) for o in others]}}


def neighbour(attribute: str, direction: str, same: bool) -> Json:
    return {"kind": "neighbour", "args": {"attribute": attribute, "direction": direction, "same": same}}


def adjacent_differ(attribute: str = "color") -> Json:
    return {"kind": "adjacent_differ", "args": {"attribute": attribute}}


def implies(pos: str, condition: str, consequence: str) -> Json:
    return {
        "kind": "neighbour_implies",
        "args": {"position": pos, "condition": kind(condition), "consequence": kind(consequence)},
    }


def rest(subject: str, *others: str) -> Json:
    return {"kind": "rest", "args": {"subject": kind(subject), "others": [kind(o) for o in others]}}


def same_size(concept: str, color: str | None, shape: str | None) -> Json:
    return {"kind": "same_size", "args": {"concept": concept, "subject": kind(color, shape)}}


def solved_size(concept: str, constraints: list[Json]) -> int | None:
    """The size a total or a base width asks for, by executing the concept at candidate sizes."""
    from spg.agent.slots import concept_slots

    for c in constraints:
        args = c["args"]
        assert isinstance(args, dict)
        if c["kind"] not in ("total", "base_width"):
            continue
        for size in range(1, 40):
            cells = [s.cell for s in concept_slots(_concepts(), concept, (size,), 0.05)]
            bottom = [x for x, _, z in cells if z == min(cz for _, _, cz in cells)]
            got = len(cells) if c["kind"] == "total" else max(bottom) - min(bottom) + 1
            if got == args["n"]:
                return size
        raise ValueError(f"no {concept} has {c['kind']} {args['n']}")
    return None


def call(concept: str, size: int | None, color: str | None, shape: str | None) -> str:
    """The grounded call text."""
    return f"{concept}({size}, filter('{color or 'any'}', '{SHAPE_OF.get(shape or '', shape) or 'any'}'))"


def entry(
    text: str,
    concept: str,
    size: int | None = None,
    color: str | None = None,
    shape: str | None = None,
    constraints: list[Json] | None = None,
    source: str = "hand",
) -> Json:
    """A reading entry; the size comes from a total or base width when not given."""
    cons = list(constraints or [])
    solved = solved_size(concept, cons)
    if size is None:
        size = solved
    return {"text": text, "call": call(concept, size, color, shape), "constraints": cons, "source": source}


def refusal(text: str, kind_: str, words: list[str], suggestion: str | None = None) -> Json:
    """A must-refuse entry: the refusal kind, the words it must name, and the suggestion (if any)."""
    return {"text": text, "refusal": kind_, "words": words, "suggestion": suggestion}

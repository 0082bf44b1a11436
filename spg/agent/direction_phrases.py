"""Directions said in words after a structure's name: "a row that runs from right to left" (an
inverted row), "a column going away from the camera" (an inverted column), "a staircase going up
to the left" (an inverted staircase), "a diagonal towards the back left" (diagonal_225).

Which direction each concept builds in is its program's (spg/concepts/paper_concepts.spg): row
right, inverted_row left, column front (towards the camera), inverted_column back, staircase
right, inverted_staircase left, diagonal_45 front+right, _135 front+left, _225 back+left, _315
back+right. A direction a structure cannot have ("a row towards the camera") is left as it is,
so the reader refuses its words.
"""

from __future__ import annotations

# the structure's word -> the directions said -> the tokens of the concept they name
_BY_DIRECTION: dict[str, dict[frozenset[str], tuple[str, ...]]] = {
    "row": {frozenset({"right"}): ("row",), frozenset({"left"}): ("inverted", "row")},
    "line": {frozenset({"right"}): ("row",), frozenset({"left"}): ("inverted", "row")},
    "column": {frozenset({"front"}): ("column",), frozenset({"back"}): ("inverted", "column")},
    "staircase": {frozenset({"right"}): ("staircase",), frozenset({"left"}): ("inverted", "staircase")},
    "stairs": {frozenset({"right"}): ("staircase",), frozenset({"left"}): ("inverted", "staircase")},
    "diagonal": {
        frozenset({"front", "right"}): ("diagonal_45",),
        frozenset({"front", "left"}): ("diagonal_135",),
        frozenset({"back", "left"}): ("diagonal_225",),
        frozenset({"back", "right"}): ("diagonal_315",),
    },
}
_LEADS = frozenset(
    "that which runs run goes go going running pointing points heading heads extending extends moving "
    "moves leading leads climbing climbs rising rises ascending ascends stepping sloping slopes facing "
    "comes come coming "
    "up out off".split()
)
_SIDES = {
    "left": "left",
    "right": "right",
    "front": "front",
    "back": "back",
    "rear": "back",
    "leftwards": "left",
    "rightwards": "right",
    "leftward": "left",
    "rightward": "right",
    "forwards": "front",
    "forward": "front",
    "backwards": "back",
    "backward": "back",
}
_VIEWER = frozenset("camera viewer".split())
_GLUE = frozenset("the and to toward towards into".split())


def _directions(toks: list[str], j: int) -> tuple[frozenset[str], int] | None:
    """The directions said from toks[j] on, and where they end (None if none is said there)."""
    while j < len(toks) and toks[j] in _LEADS:
        j += 1
    got: set[str] = set()
    if toks[j : j + 1] == ["from"]:  # "from right to left": where it goes is the second side
        k = j + 1 + (toks[j + 1 : j + 2] == ["the"])
        if k < len(toks) and toks[k] in _SIDES and toks[k + 1 : k + 2] == ["to"]:
            m = k + 2 + (toks[k + 2 : k + 3] == ["the"])
            if m < len(toks) and toks[m] in _SIDES and _SIDES[toks[m]] != _SIDES[toks[k]]:
                return frozenset({_SIDES[toks[m]]}), m + 1
        return None
    if toks[j : j + 2] == ["away", "from"]:
        k = j + 2 + (toks[j + 2 : j + 3] == ["the"])
        if k < len(toks) and toks[k] in _VIEWER:
            return frozenset({"back"}), k + 1
        return None
    k = j
    while k < len(toks) and (toks[k] in _GLUE or toks[k] in _SIDES or toks[k] in _VIEWER):
        if toks[k] in _SIDES:
            got.add(_SIDES[toks[k]])
        elif toks[k] in _VIEWER:  # "towards the camera"
            got.add("front")
        k += 1
    while k > j and toks[k - 1] in _GLUE:
        k -= 1
    return (frozenset(got), k) if got else None


def direction_to_concept(toks: list[str]) -> list[str]:
    """The tokens with a structure's word and the direction said after it replaced by the concept
    the two name; any other text is returned as it is."""
    for i, t in enumerate(toks):
        table = _BY_DIRECTION.get(t)
        if table is None or i > 0 and toks[i - 1] in ("inverted", "reversed", "backwards", "reverse"):
            continue
        got = _directions(toks, i + 1)
        if got is None:
            continue
        dirs, end = got
        name = table.get(dirs)
        if name is None:
            return toks
        return [*toks[:i], *name, *toks[end:]]
    return toks

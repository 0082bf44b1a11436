"""Every everyday name of the paper's 15 concepts, in one place.

Each concept is listed with the names a person might give it, read off what it builds (the
paper's programs, spg/concepts/paper_concepts.spg): a tower stacks blocks upwards, a row lays
them to the right and a column to the front, their inverted forms go the other way, a staircase
rises in steps, a pyramid narrows upwards, an arch bridge spans a gap, a boundary is the four
sides of a square, an x its two diagonals. The inverted concepts also take any of the words for
"the other way round" before a name of the plain one ("reversed row", "upside down stairs"), and
a name may be followed by a word for a shape ("an x shape", "a diagonal line", "a border
pattern"). Names that are also everyday verbs or units ("border", "frame", "steps", "cross") are
not a concept's name after a block noun or a number ("the red blocks border the blue ones",
"5 steps high"), where they are that verb or unit.
"""

from __future__ import annotations

# concept -> its everyday names (words separated by spaces)
NAMES: dict[str, tuple[str, ...]] = {
    "tower": ("tower", "stack", "pile", "pillar", "heap", "vertical stack", "stack of blocks"),
    "row": ("row", "line", "horizontal line", "straight line", "horizontal row"),
    "column": ("column",),
    "staircase": (
        "staircase",
        "stairs",
        "stair",
        "stair case",
        "stairway",
        "stairstep",
        "steps",
        "flight of stairs",
        "flight of steps",
        "set of stairs",
        "set of steps",
    ),
    "pyramid": ("pyramid", "triangle", "step pyramid", "ziggurat"),
    "arch_bridge": ("arch bridge", "bridge", "arch", "archway", "arched bridge", "archbridge"),
    "boundary": (
        "boundary",
        "border",
        "frame",
        "outline",
        "perimeter",
        "ring",
        "fence",
        "enclosure",
        "square",
        "hollow square",
        "square border",
        "square frame",
        "square outline",
        "square ring",
        "square boundary",
        "open square",
        "empty square",
        "square loop",
        "hollow box",
        "box outline",
    ),
    "x": ("x", "cross", "letter x", "x shaped structure", "diagonal cross", "saltire"),
}
# Words for "the other way round": before a name of row, column or staircase, the inverted concept.
INVERTED = (
    "inverted",
    "invert",
    "reversed",
    "reverse",
    "backwards",
    "backward",
    "flipped",
    "mirrored",
    "mirror",
    "upside down",
    "opposite",
    "inverse",
    "right to left",
    "leftward",
    "leftwards",
)
# Words for a shape after a concept's name ("an x shape"): part of the name.
SHAPE_TAILS = ("shape", "shaped", "structure", "formation", "figure", "pattern", "design", "thing", "line")
# Names that are also a verb or a unit: not a name after a block noun or a number.
AMBIGUOUS = frozenset("border frame ring fence cross square steps stair line outline heap".split())
ANGLES = ("45", "135", "225", "315")


def concept_names() -> dict[tuple[str, ...], str]:
    """Every name (as words) -> the concept it names."""
    out: dict[tuple[str, ...], str] = {}
    for concept, names in NAMES.items():
        for name in names:
            out[tuple(name.split())] = concept
    for base in ("row", "column", "staircase"):
        for name in NAMES[base]:
            for inv in INVERTED:
                out[(*inv.split(), *name.split())] = f"inverted_{base}"
    for angle in ANGLES:
        c = f"diagonal_{angle}"
        out[(c,)] = c
        for deg in ("degree", "degrees", "deg", "degree angle", "degrees angle"):
            d = deg.split()
            out[(angle, *d, "diagonal")] = c
            out[("diagonal", "at", angle, *d)] = c
            out[("diagonal", "at", "an", "angle", "of", angle, *d)] = c
            out[("diagonal", "of", angle, *d)] = c
            out[("diagonal", angle, *d)] = c
            out[("diagonal", "line", "at", angle, *d)] = c
            out[(angle, *d, "line")] = c
            out[("line", "at", angle, *d)] = c
            out[(angle, *d, "diagonal", "line")] = c
        out[("diagonal", angle)] = c
        out[(angle, "diagonal")] = c
    return out

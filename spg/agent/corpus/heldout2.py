"""The second held-out part of the paraphrase corpus (its own template set and hand-written
instructions), written after the first held-out part had been measured once and before the reader
was changed again; never used to tune the reader (see README.md)."""

from __future__ import annotations

import random

from spg.agent.corpus.entries import (
    COLOURS,
    NUMBERS,
    Json,
    all_different,
    all_same,
    alternating,
    base_width,
    count,
    entry,
    near,
    none_of,
    not_near,
    only,
    position,
    total,
)

SHAPES = [("cubes", "cube"), ("dice", "dice"), ("lego pieces", "lego"), ("blocks", None), ("bricks", None)]
NAMES = {
    "tower": ["tower", "pile"],
    "row": ["row", "line"],
    "column": ["column"],
    "inverted_row": ["inverted row"],
    "inverted_column": ["inverted column"],
    "staircase": ["staircase", "stairs"],
    "inverted_staircase": ["inverted staircase"],
    "pyramid": ["pyramid"],
    "arch_bridge": ["arch bridge", "bridge"],
    "boundary": ["boundary"],
    "x": ["x", "cross"],
    "diagonal_45": ["diagonal 45"],
    "diagonal_135": ["135 degree diagonal"],
    "diagonal_225": ["diagonal at 225 degrees"],
    "diagonal_315": ["315 degree diagonal"],
}


def _num(rng: random.Random, n: int) -> str:
    return NUMBERS[n] if n < len(NUMBERS) and rng.random() < 0.5 else str(n)


def _templates(rng: random.Random) -> list[Json]:
    out: list[Json] = []
    concepts = list(NAMES)
    for i in range(120):
        t = i % 12
        concept = concepts[(i * 4) % len(concepts)]
        name = rng.choice(NAMES[concept])
        art = "an" if name[0] in "aeiox" else "a"
        colour = rng.choice(COLOURS)
        other = rng.choice([c for c in COLOURS if c != colour])
        noun, shape = rng.choice(SHAPES)
        n = rng.randint(2, 5)
        src = f"heldout2-template-{t}"
        if t == 0:
            text = f"Hey, could you put together {art} {name} of size {_num(rng, n)} with {colour} {noun}?"
            out.append(entry(text, concept, n, colour, shape, source=src))
        elif t == 1:
            text = f"{art.capitalize()} {colour} {name}, {n} high, please."
            out.append(entry(text, concept, n, colour, None, source=src))
        elif t == 2:
            text = f"build {art} {name} of size {n}. Everything {colour}."
            out.append(entry(text, concept, n, None, None, [only(colour)], src))
        elif t == 3:
            text = f"make {art} {name} of size {n} and put {art_of(colour)} {colour} block at the bottom"
            out.append(entry(text, concept, n, None, None, [position("bottom", colour)], src))
        elif t == 4:
            text = f"Build {art} {name} of size {n}: the first block {colour}, the last block {other}."
            cons = [position("first", colour), position("last", other)]
            out.append(entry(text, concept, n, None, None, cons, src))
        elif t == 5:
            text = f"build {art} {name} of size {_num(rng, n)} where all blocks share the same colour"
            out.append(entry(text, concept, n, None, None, [all_same()], src))
        elif t == 6:
            text = f"I'd like {art} {name} of size {n} in which no two blocks have the same colour"
            out.append(entry(text, concept, n, None, None, [all_different()], src))
        elif t == 7:
            k = rng.randint(1, n)
            text = f"build {art} {name} of size {n} that has no more than {_num(rng, k)} {colour} blocks"
            out.append(entry(text, concept, n, None, None, [count("at most", k, colour)], src))
        elif t == 8:
            text = f"build {art} {name} of size {n}, alternating between {colour} and {other} blocks"
            out.append(entry(text, concept, n, None, None, [alternating(colour, other)], src))
        elif t == 9:
            text = (
                f"Please build {art} {name} of size {n} where a {colour} block never touches a {other} block."
            )
            out.append(entry(text, concept, n, None, None, [not_near(colour, other)], src))
        elif t == 10:
            text = f"can you make {art} {name} of size {n} whose last block is {colour}?"
            out.append(entry(text, concept, n, None, None, [position("last", colour)], src))
        else:
            text = f"{name} of size {n} out of {colour} {noun}, without any dice"
            cons = [none_of(None, "dice")]
            if shape == "dice":
                text = f"{name} of size {n} out of {colour} {noun}, without any cubes"
                cons = [none_of(None, "cube")]
            out.append(entry(text, concept, n, colour, shape, cons, src))
    return out


def art_of(word: str) -> str:
    """'a' or 'an' before a word."""
    return "an" if word[0] in "aeiou" else "a"


def _hand() -> list[Json]:
    e = entry
    return [
        e("pile up seven white cubes", "tower", None, "white", "cube", [total(7)]),
        e("Line up six dice, please.", "row", None, None, "dice", [total(6)]),
        e("could you stack two blue blocks and then call it a day?", "tower", None, "blue", None, [total(2)]),
        e("Can I get a tower 5 high in yellow?", "tower", 5, "yellow"),
        e("build a 2-step staircase from magenta lego", "staircase", 2, "magenta", "lego"),
        e("a staircase, 3 steps, out of white dice", "staircase", 3, "white", "dice"),
        e(
            "build a pyramid whose base is 3 blocks wide out of green cubes",
            "pyramid",
            None,
            "green",
            "cube",
            [base_width(3)],
        ),
        e("build a staircase of 15 blocks", "staircase", None, None, None, [total(15)]),
        e("I'd like a pyramid made of 4 blocks", "pyramid", None, None, None, [total(4)]),
        e("build a lovely little row of size 3", "row", 3),
        e("construct a fancy tower of size 4 using cyan dice", "tower", 4, "cyan", "dice"),
        e("build a row of size 4 in purple please", "row", 4, "purple"),
        e(
            "build a tower of size 4. Make the top block red.",
            "tower",
            4,
            None,
            None,
            [position("top", "red")],
        ),
        e(
            "build a tower of size 3 starting with a gray block",
            "tower",
            3,
            None,
            None,
            [position("first", "gray")],
        ),
        e(
            "build a row of size 5 ending with a white block",
            "row",
            5,
            None,
            None,
            [position("last", "white")],
        ),
        e(
            "build a tower of size 5 with a green block in the middle",
            "tower",
            5,
            None,
            None,
            [position("middle", "green")],
        ),
        e(
            "build a column of size 4 whose first block is blue",
            "column",
            4,
            None,
            None,
            [position("first", "blue")],
        ),
        e(
            "build a tower of size 3 with an orange block on the bottom",
            "tower",
            3,
            None,
            None,
            [position("bottom", "orange")],
        ),
        e(
            "build a row of size 4 where every block is a different colour",
            "row",
            4,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a tower of size 3 whose blocks all have the same colour",
            "tower",
            3,
            None,
            None,
            [all_same()],
        ),
        e("build a row of size 3 using three different colours", "row", 3, None, None, [all_different()]),
        e("build a tower of size 4, all one colour", "tower", 4, None, None, [all_same()]),
        e(
            "build a row of size 4 with two red and two green blocks",
            "row",
            4,
            None,
            None,
            [count("exactly", 2, "red"), count("exactly", 2, "green")],
        ),
        e(
            "build a tower of three yellow and two blue blocks",
            "tower",
            None,
            None,
            None,
            [count("exactly", 3, "yellow"), count("exactly", 2, "blue"), total(5)],
        ),
        e(
            "build a row of size 6 with blue and orange taking turns",
            "row",
            6,
            None,
            None,
            [alternating("blue", "orange")],
        ),
        e(
            "build a tower of size 4 alternating white and red",
            "tower",
            4,
            None,
            None,
            [alternating("white", "red")],
        ),
        e(
            "build a row of size 5 so that green blocks never touch each other",
            "row",
            5,
            None,
            None,
            [not_near("green", "green")],
        ),
        e(
            "build a row of size 4 where no yellow block is next to a purple block",
            "row",
            4,
            None,
            None,
            [not_near("yellow", "purple")],
        ),
        e(
            "build a pyramid of size 2 so that each blue block is next to a white block",
            "pyramid",
            2,
            None,
            None,
            [near("blue", "white")],
        ),
        e(
            "build a row of size 4 in which every red block is beside a green one",
            "row",
            4,
            None,
            None,
            [near("red", "green")],
        ),
        e("build a tower of size 3 with no lego", "tower", 3, None, None, [none_of(None, "lego")]),
        e("build a row of size 4, cubes only", "row", 4, None, None, [only(None, "cube")]),
        e(
            "Build a boundary of size 3. Only use yellow cubes.",
            "boundary",
            3,
            None,
            None,
            [only("yellow", "cube")],
        ),
        e(
            "build a row of size 5 with at least 3 red blocks",
            "row",
            5,
            None,
            None,
            [count("at least", 3, "red")],
        ),
        e(
            "build a tower of size 4 with exactly one green block",
            "tower",
            4,
            None,
            None,
            [count("exactly", 1, "green")],
        ),
        e("Would you build me an arch bridge of size 2? Thank you!", "arch_bridge", 2),
        e("please, a 45 degree diagonal with 3 blocks", "diagonal_45", None, None, None, [total(3)]),
        e("build an inverted staircase 4 high with orange lego", "inverted_staircase", 4, "orange", "lego"),
        e("I want an inverted column of length 3", "inverted_column", 3),
        e("make a cross of size 3 from red dice", "x", 3, "red", "dice"),
    ]


def heldout2_entries() -> list[Json]:
    """Every entry of the second held-out part, templates first (a repeated instruction kept once)."""
    seen: set[object] = set()
    out = []
    for e in _templates(random.Random(2029)) + _hand():
        if e["text"] not in seen:
            seen.add(e["text"])
            out.append(e)
    return out

"""The held-out part of the paraphrase corpus: its own template set and hand-written instructions.

Written before the reader was broadened, and never used to tune it (see README.md): the
templates here share no sentence frame with spg/agent/corpus/dev.py.
"""

from __future__ import annotations

import random

from spg.agent.corpus.entries import (
    COLOURS,
    NUMBERS,
    Json,
    adjacent_differ,
    all_different,
    all_same,
    alternating,
    base_width,
    count,
    entry,
    implies,
    near,
    neighbour,
    none_of,
    not_near,
    only,
    position,
    rest,
    same_size,
    total,
)

SHAPES = [("cubes", "cube"), ("dice", "dice"), ("lego bricks", "lego"), ("blocks", None)]
NAMES = {
    "tower": ["tower", "stack"],
    "row": ["row", "line"],
    "column": ["column"],
    "inverted_row": ["inverted row"],
    "inverted_column": ["inverted column"],
    "staircase": ["staircase", "set of stairs"],
    "inverted_staircase": ["inverted staircase"],
    "pyramid": ["pyramid"],
    "arch_bridge": ["arch bridge"],
    "boundary": ["boundary"],
    "x": ["x", "cross"],
    "diagonal_45": ["45 degree diagonal"],
    "diagonal_135": ["diagonal at 135 degrees"],
    "diagonal_225": ["225 degree diagonal"],
    "diagonal_315": ["diagonal at 315 degrees"],
}


def _num(rng: random.Random, n: int) -> str:
    return NUMBERS[n] if n < len(NUMBERS) and rng.random() < 0.5 else str(n)


def _templates(rng: random.Random) -> list[Json]:
    out: list[Json] = []
    concepts = list(NAMES)
    for i in range(120):
        t = i % 12
        concept = concepts[i % len(concepts)]
        name = rng.choice(NAMES[concept])
        art = "an" if name[0] in "aeiox" else "a"
        colour = rng.choice(COLOURS)
        other = rng.choice([c for c in COLOURS if c != colour])
        noun, shape = rng.choice(SHAPES)
        n = rng.randint(2, 5)
        src = f"heldout-template-{t}"
        if t == 0:
            text = f"Would you mind building {art} {name} {_num(rng, n)} high out of {colour} {noun}?"
            out.append(entry(text, concept, n, colour, shape, source=src))
        elif t == 1:
            text = f"I'd love {art} {name}, size {_num(rng, n)}, in {colour}."
            out.append(entry(text, concept, n, colour, None, source=src))
        elif t == 2:
            text = f"{name.capitalize()} of size {n}. Only {colour} {noun} please."
            out.append(entry(text, concept, n, None, None, [only(colour, shape)], src))
        elif t == 3:
            text = f"build {art} {name} of size {n}; the bottom block has to be {colour}"
            out.append(entry(text, concept, n, None, None, [position("bottom", colour)], src))
        elif t == 4:
            text = (
                f"Can you make {art} {name} of size {n} whose first block is {colour} "
                f"and whose last block is {other}?"
            )
            cons = [position("first", colour), position("last", other)]
            out.append(entry(text, concept, n, None, None, cons, src))
        elif t == 5:
            text = (
                f"please put together {art} {name} of size {_num(rng, n)} with every block in the same colour"
            )
            out.append(entry(text, concept, n, None, None, [all_same()], src))
        elif t == 6:
            text = f"build {art} {name} of height {n} where each block has its own colour"
            out.append(entry(text, concept, n, None, None, [all_different()], src))
        elif t == 7:
            k = rng.randint(1, n)
            text = f"{art.capitalize()} {name} of size {n} using {noun}, with at least {_num(rng, k)} of them {colour}"
            out.append(entry(text, concept, n, None, shape, [count("at least", k, colour)], src))
        elif t == 8:
            text = f"I need {art} {name} of size {n} that goes {colour}, {other}, {colour}, {other} and so on"
            out.append(entry(text, concept, n, None, None, [alternating(colour, other)], src))
        elif t == 9:
            text = (
                f"Make me {art} {name} of size {n}, and keep the {colour} blocks away from the {other} ones."
            )
            out.append(entry(text, concept, n, None, None, [not_near(colour, other)], src))
        elif t == 10:
            text = f"build {art} {name} of size {n} in which the top block is {colour}, thanks"
            out.append(entry(text, concept, n, None, None, [position("top", colour)], src))
        else:
            text = f"could you assemble {art} {name} of size {n} from {colour} {noun} but no dice"
            cons = [none_of(None, "dice")]
            if shape == "dice":
                text = f"could you assemble {art} {name} of size {n} from {colour} {noun} but no lego"
                cons = [none_of(None, "lego")]
            out.append(entry(text, concept, n, colour, shape, cons, src))
    return out


def _hand() -> list[Json]:
    e = entry
    return [
        e("Stack up four red cubes for me.", "tower", None, "red", "cube", [total(4)]),
        e("pile six blue dice on top of each other", "tower", None, "blue", "dice", [total(6)]),
        e("could you lay out 5 green blocks in a row?", "row", None, "green", None, [total(5)]),
        e("I'd like a tower three blocks tall, all yellow please", "tower", 3, None, None, [only("yellow")]),
        e("Build a 3-step staircase out of orange lego.", "staircase", 3, "orange", "lego"),
        e("a staircase with four steps, made from purple cubes", "staircase", 4, "purple", "cube"),
        e("make a pyramid whose bottom row is 5 blocks wide", "pyramid", None, None, None, [base_width(5)]),
        e(
            "build a pyramid with a base 9 blocks wide using white cubes",
            "pyramid",
            None,
            "white",
            "cube",
            [base_width(9)],
        ),
        e("Build a staircase of 6 blocks.", "staircase", None, None, None, [total(6)]),
        e("please build a staircase using 15 cubes", "staircase", None, None, "cube", [total(15)]),
        e("build a beautiful tower of size 4 with green dice", "tower", 4, "green", "dice"),
        e("build a really tall tower of size 5", "tower", 5),
        e("make a simple row of size 3 in blue", "row", 3, "blue"),
        e(
            "make a tower of size 3. The top one should be white.",
            "tower",
            3,
            None,
            None,
            [position("top", "white")],
        ),
        e(
            "build a row of size 4 that starts with a red block and ends with a blue block",
            "row",
            4,
            None,
            None,
            [position("first", "red"), position("last", "blue")],
        ),
        e("Tower of size 5, middle block yellow.", "tower", 5, None, None, [position("middle", "yellow")]),
        e(
            "build a column of size 3 with a green block first",
            "column",
            3,
            None,
            None,
            [position("first", "green")],
        ),
        e(
            "build a tower of size 4, the lowest block red",
            "tower",
            4,
            None,
            None,
            [position("bottom", "red")],
        ),
        e(
            "build a tower of size 4 with the highest block cyan",
            "tower",
            4,
            None,
            None,
            [position("top", "cyan")],
        ),
        e(
            "Build a row of size 5 and make every block a different colour.",
            "row",
            5,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a tower of size 3 with no two blocks of the same colour",
            "tower",
            3,
            None,
            None,
            [all_different()],
        ),
        e("build a row of size 4, all blocks one colour", "row", 4, None, None, [all_same()]),
        e(
            "I want a tower of size 3 where all the blocks have the same shape",
            "tower",
            3,
            None,
            None,
            [all_same("shape")],
        ),
        e(
            "build a row of size 3 with three different shapes",
            "row",
            3,
            None,
            None,
            [all_different("shape")],
        ),
        e(
            "build a tower of two green and two red blocks",
            "tower",
            None,
            None,
            None,
            [count("exactly", 2, "green"), count("exactly", 2, "red"), total(4)],
        ),
        e(
            "build a row of size 6 containing three blue and three yellow blocks",
            "row",
            6,
            None,
            None,
            [count("exactly", 3, "blue"), count("exactly", 3, "yellow")],
        ),
        e(
            "build a tower of size 6, red and white taking turns",
            "tower",
            6,
            None,
            None,
            [alternating("red", "white")],
        ),
        e(
            "make a row of size 4 alternating green and yellow",
            "row",
            4,
            None,
            None,
            [alternating("green", "yellow")],
        ),
        e(
            "build a row of size 5. Red blocks must never touch.",
            "row",
            5,
            None,
            None,
            [not_near("red", "red")],
        ),
        e(
            "build a row of size 5 where no two blue blocks are next to each other",
            "row",
            5,
            None,
            None,
            [not_near("blue", "blue")],
        ),
        e(
            "build a pyramid of size 2 so that every red block touches a green one",
            "pyramid",
            2,
            None,
            None,
            [near("red", "green")],
        ),
        e(
            "build a row of size 4 where each yellow block is beside a blue block",
            "row",
            4,
            None,
            None,
            [near("yellow", "blue")],
        ),
        e("build a tower of size 4; no cubes", "tower", 4, None, None, [none_of(None, "cube")]),
        e("build a tower of size 4, lego only", "tower", 4, None, None, [only(None, "lego")]),
        e("build a row of size 3 from dice only", "row", 3, None, None, [only(None, "dice")]),
        e("Build a staircase of size 3. Use only white blocks.", "staircase", 3, None, None, [only("white")]),
        e("Build an x of size 3. Only magenta ones.", "x", 3, None, None, [only("magenta")]),
        e(
            "make a boundary of size 3, exactly two of the blocks purple",
            "boundary",
            3,
            None,
            None,
            [count("exactly", 2, "purple")],
        ),
        e(
            "make a row of size 5 with at most 2 red blocks",
            "row",
            5,
            None,
            None,
            [count("at most", 2, "red")],
        ),
        e(
            "Build a row of size 5 with exactly 2 blue blocks and the rest red.",
            "row",
            5,
            None,
            None,
            [count("exactly", 2, "blue"), rest("red", "blue")],
        ),
        e(
            "build a tower as tall as the existing tower of white dice, using green cubes",
            "tower",
            None,
            "green",
            "cube",
            [same_size("tower", "white", "dice")],
        ),
        e(
            "build a staircase of size 4 such that every block has the same colour as the block to its left",
            "staircase",
            4,
            None,
            None,
            [neighbour("color", "left", True)],
        ),
        e(
            "build a tower of size 4 where no two touching blocks have the same colour",
            "tower",
            4,
            None,
            None,
            [adjacent_differ()],
        ),
        e(
            "build a tower of size 4 such that every block on top of a red block is blue",
            "tower",
            4,
            None,
            None,
            [implies("top", "red", "blue")],
        ),
        e("Hey, can you build an arch bridge of height 2? Thanks!", "arch_bridge", 2),
        e("Please, a diagonal at 45 degrees with 4 blocks.", "diagonal_45", None, None, None, [total(4)]),
        e("make an inverted staircase 3 high out of cyan cubes", "inverted_staircase", 3, "cyan", "cube"),
        e("build an inverted row of length 4 in orange", "inverted_row", 4, "orange"),
        e("build an inverted column of 3 purple dice", "inverted_column", None, "purple", "dice", [total(3)]),
        e("build a boundary of size 4 with yellow lego", "boundary", 4, "yellow", "lego"),
        e("create a cross of size 2 with white blocks", "x", 2, "white"),
        e("build a 135 degree diagonal of size 3", "diagonal_135", 3),
        e("a 5 block tower in gray, please", "tower", None, "gray", None, [total(5)]),
        e("set up a line of four cubes", "row", None, None, "cube", [total(4)]),
        e(
            "I would like you to build a pyramid of height 3 using only green cubes",
            "pyramid",
            3,
            None,
            None,
            [only("green", "cube")],
        ),
    ]


def heldout_entries() -> list[Json]:
    """Every held-out entry, templates first."""
    return _templates(random.Random(29)) + _hand()

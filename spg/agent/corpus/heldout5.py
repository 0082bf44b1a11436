"""The fifth held-out part, written blind: by an engineer who never read the reader or the other parts.

148 hand-written instructions (each typed as a different person might: terse, chatty, polite,
questions, two or three sentences, capitals) and a seeded template generator with 13 sentence
frames of its own, 8 instances each. The expected readings come from the parameters each entry
was written with (entries.py), never from the reader; sizes said as a total or a base width are
solved by entries.py by executing the concept's paper program.
"""

from __future__ import annotations

import random
from typing import Callable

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

SEED = 5029
PER_FRAME = 8


def _hand() -> list[Json]:
    e = entry
    return [
        # towers
        e("stack six green legos on top of each other", "tower", None, "green", "lego", [total(6)]),
        e("can u make a tower 4 high out of blue cubes", "tower", 4, "blue", "cube"),
        e("Tower, 3 tall, purple dice.", "tower", 3, "purple", "dice"),
        e("I'd love a tower of height seven, any blocks will do", "tower", 7),
        e(
            "please build me a tower of 5 blocks where the bottom one is orange",
            "tower",
            None,
            constraints=[total(5), position("bottom", "orange")],
        ),
        e(
            "make a tower of size 6 with alternating white and red cubes",
            "tower",
            6,
            None,
            "cube",
            [alternating("white", "red")],
        ),
        e(
            "Could you put together a tower four tall? The top block should be green.",
            "tower",
            4,
            constraints=[position("top", "green")],
        ),
        e(
            "a tower with 8 levels, every level a different colour",
            "tower",
            8,
            constraints=[all_different()],
        ),
        e(
            "I need a tower of height 5 and every block in it the same colour",
            "tower",
            5,
            constraints=[all_same()],
        ),
        e(
            "stack 3 red and 2 blue blocks",
            "tower",
            None,
            constraints=[count("exactly", 3, "red"), count("exactly", 2, "blue"), total(5)],
        ),
        e(
            "Build a tower of height 6 with exactly two magenta blocks",
            "tower",
            6,
            constraints=[count("exactly", 2, "magenta")],
        ),
        e("a 5-high tower with no cyan in it", "tower", 5, constraints=[none_of("cyan")]),
        e(
            "tower of height 4 using dice, the first block must be white",
            "tower",
            4,
            None,
            "dice",
            [position("first", "white")],
        ),
        e(
            "Build a tower that is as tall as the existing tower of yellow cubes, using red cubes",
            "tower",
            None,
            "red",
            "cube",
            [same_size("tower", "yellow", "cube")],
        ),
        e("A tower of gray legos, height 3.", "tower", 3, "gray", "lego"),
        e("stack up a dozen blocks", "tower", None, constraints=[total(12)]),
        e("TOWER OF 5 BLUE DICE PLEASE", "tower", None, "blue", "dice", [total(5)]),
        e(
            "Make a tower of height 6 where red and green take turns",
            "tower",
            6,
            constraints=[alternating("red", "green")],
        ),
        e(
            "i want a tower of height five, every red block next to a blue one",
            "tower",
            5,
            constraints=[near("red", "blue")],
        ),
        e(
            "Build a 7-high tower where no block is the same colour as the one on top of it.",
            "tower",
            7,
            constraints=[neighbour("color", "top", False)],
        ),
        # rows
        e("line up seven cubes side by side", "row", None, None, "cube", [total(7)]),
        e("Could you lay out a row of length 5 using orange blocks?", "row", 5, "orange"),
        e("row of 4 green dice pls", "row", None, "green", "dice", [total(4)]),
        e("I'd like a row, six long, in purple", "row", 6, "purple"),
        e(
            "put eight blocks in a row, the first one red and the last one blue",
            "row",
            None,
            constraints=[total(8), position("first", "red"), position("last", "blue")],
        ),
        e(
            "Make a row of size 5 where the middle block is yellow.",
            "row",
            5,
            constraints=[position("middle", "yellow")],
        ),
        e(
            "a row of length 6 with red and white alternating",
            "row",
            6,
            constraints=[alternating("red", "white")],
        ),
        e(
            "Build a row of length 6. Each block should have the same colour as the block to its left.",
            "row",
            6,
            constraints=[neighbour("color", "left", True)],
        ),
        e(
            "build a row of size 5 in which no two neighbouring blocks share a colour",
            "row",
            5,
            constraints=[adjacent_differ()],
        ),
        e(
            "a row of 9 blocks with three green ones, three blue ones and three red ones",
            "row",
            None,
            constraints=[
                total(9),
                count("exactly", 3, "green"),
                count("exactly", 3, "blue"),
                count("exactly", 3, "red"),
            ],
        ),
        e("a row of length 5, only yellow blocks", "row", 5, constraints=[only("yellow")]),
        e(
            "Please build a row of length 6 and keep the green blocks away from the red ones.",
            "row",
            6,
            constraints=[not_near("green", "red")],
        ),
        e("row: size 4, white cubes", "row", 4, "white", "cube"),
        e("A row made of 10 dice.", "row", None, None, "dice", [total(10)]),
        e(
            "lay down a row of size 5 without using any lego",
            "row",
            5,
            constraints=[none_of(shape="lego")],
        ),
        e(
            "Build a row of red cubes as long as the row of green cubes already on the table.",
            "row",
            None,
            "red",
            "cube",
            [same_size("row", "green", "cube")],
        ),
        # columns
        e("build a column of 4 cyan cubes", "column", None, "cyan", "cube", [total(4)]),
        e("a column, length 6, magenta", "column", 6, "magenta"),
        e(
            "Could you make a column of size 5 that starts with a white block and ends with a purple block",
            "column",
            5,
            constraints=[position("first", "white"), position("last", "purple")],
        ),
        e("column of length 3 using legos", "column", 3, None, "lego"),
        e(
            "I need a column of length 7 with every block a different colour",
            "column",
            7,
            constraints=[all_different()],
        ),
        e("make a column running towards the camera, 5 long, in blue", "column", 5, "blue"),
        # inverted rows
        e("build an inverted row of length 5 with green cubes", "inverted_row", 5, "green", "cube"),
        e("a row that runs from right to left, length 4, red dice", "inverted_row", 4, "red", "dice"),
        e("inverted row of six orange blocks", "inverted_row", None, "orange", None, [total(6)]),
        e(
            "Make a reversed row of size 3 with lego pieces, all of them the same colour",
            "inverted_row",
            3,
            None,
            "lego",
            [all_same()],
        ),
        # inverted columns
        e(
            "an inverted column of length 5 using yellow dice",
            "inverted_column",
            5,
            "yellow",
            "dice",
        ),
        e(
            "a column going away from the camera, 4 long, made of white cubes",
            "inverted_column",
            4,
            "white",
            "cube",
        ),
        e(
            "inverted column, 6 blocks, alternating cyan and magenta",
            "inverted_column",
            None,
            constraints=[total(6), alternating("cyan", "magenta")],
        ),
        # diagonals
        e("make a 45 degree diagonal of 4 red cubes", "diagonal_45", None, "red", "cube", [total(4)]),
        e("diagonal_135 with length 5, blue blocks", "diagonal_135", 5, "blue"),
        e(
            "Could you build a diagonal at 225 degrees, size 3, out of green lego?",
            "diagonal_225",
            3,
            "green",
            "lego",
        ),
        e("a 315° diagonal line of six dice", "diagonal_315", None, None, "dice", [total(6)]),
        e(
            "build diagonal 45 of length 6 where the first block is yellow",
            "diagonal_45",
            6,
            constraints=[position("first", "yellow")],
        ),
        e(
            "I want a diagonal 135 of size 4 with all blocks the same colour",
            "diagonal_135",
            4,
            constraints=[all_same()],
        ),
        e(
            "the 225 diagonal, 5 long, every block a different colour",
            "diagonal_225",
            5,
            constraints=[all_different()],
        ),
        e("diagonal 315 made of 7 purple cubes", "diagonal_315", None, "purple", "cube", [total(7)]),
        e(
            "make a diagonal that goes toward the front and to the right, length 4, white dice",
            "diagonal_45",
            4,
            "white",
            "dice",
        ),
        e("a diagonal towards the back left, 3 long, orange", "diagonal_225", 3, "orange"),
        # staircases
        e("build a staircase with 4 steps out of red cubes", "staircase", 4, "red", "cube"),
        e("can you make me some stairs? 3 steps, blue", "staircase", 3, "blue"),
        e("a staircase of 15 blocks", "staircase", None, constraints=[total(15)]),
        e(
            "Build a 5-step staircase in which no block has the same colour as the block on top of it.",
            "staircase",
            5,
            constraints=[neighbour("color", "top", False)],
        ),
        e("stairs, six steps, only green blocks", "staircase", 6, constraints=[only("green")]),
        e("I'd like a flight of stairs with four steps, in lego", "staircase", 4, None, "lego"),
        e("make a staircase using 10 yellow dice", "staircase", None, "yellow", "dice", [total(10)]),
        e(
            "staircase, 3 steps, where every block has the same colour as the block to its left",
            "staircase",
            3,
            constraints=[neighbour("color", "left", True)],
        ),
        e("Build a staircase whose base is 6 blocks wide.", "staircase", None, constraints=[base_width(6)]),
        e(
            "a staircase of size 4 with exactly three white blocks",
            "staircase",
            4,
            constraints=[count("exactly", 3, "white")],
        ),
        e(
            "Please build a staircase with 3 steps; the top block should be magenta.",
            "staircase",
            3,
            constraints=[position("top", "magenta")],
        ),
        e(
            "Build me a staircase of height 4, but don't put any blue block next to a red one.",
            "staircase",
            4,
            constraints=[not_near("blue", "red")],
        ),
        e(
            "staircase of 6 blocks: three red, two green and one yellow",
            "staircase",
            None,
            constraints=[
                total(6),
                count("exactly", 3, "red"),
                count("exactly", 2, "green"),
                count("exactly", 1, "yellow"),
            ],
        ),
        # inverted staircases
        e(
            "build an inverted staircase with 3 steps using orange cubes",
            "inverted_staircase",
            3,
            "orange",
            "cube",
        ),
        e(
            "a staircase going up to the left, 4 steps, purple dice",
            "inverted_staircase",
            4,
            "purple",
            "dice",
        ),
        e(
            "inverted staircase made of 10 blocks, all the same colour",
            "inverted_staircase",
            None,
            constraints=[total(10), all_same()],
        ),
        e(
            "Could you build an inverted staircase of size 5 whose bottom layer is cyan?",
            "inverted_staircase",
            5,
            constraints=[position("bottom", "cyan")],
        ),
        e("a reverse staircase with 3 steps in green lego", "inverted_staircase", 3, "green", "lego"),
        # pyramids
        e("build a pyramid of height 3 with blue cubes", "pyramid", 3, "blue", "cube"),
        e("I need a pyramid whose base is 7 blocks wide", "pyramid", None, constraints=[base_width(7)]),
        e("make a pyramid out of 9 dice", "pyramid", None, None, "dice", [total(9)]),
        e(
            "pyramid, 4 levels, the top block white",
            "pyramid",
            4,
            constraints=[position("top", "white")],
        ),
        e(
            "Could you stack a pyramid with 2 layers? red blocks only",
            "pyramid",
            2,
            constraints=[only("red")],
        ),
        e(
            "a pyramid of size 3 with a bottom layer of green blocks",
            "pyramid",
            3,
            constraints=[position("bottom", "green")],
        ),
        e(
            "build a pyramid with 16 blocks, without any yellow ones",
            "pyramid",
            None,
            constraints=[total(16), none_of("yellow")],
        ),
        e("A pyramid with a 5-wide base, made of lego.", "pyramid", None, None, "lego", [base_width(5)]),
        # arch bridges
        e("build an arch bridge of height 3 with white cubes", "arch_bridge", 3, "white", "cube"),
        e("can you make a bridge, size 2, in cyan", "arch_bridge", 2, "cyan"),
        e("an arch bridge made of 12 blocks", "arch_bridge", None, constraints=[total(12)]),
        e(
            "Build an arch bridge 8 blocks wide at the base.",
            "arch_bridge",
            None,
            constraints=[base_width(8)],
        ),
        e(
            "arch bridge, height 4, alternating green and yellow",
            "arch_bridge",
            4,
            constraints=[alternating("green", "yellow")],
        ),
        e(
            "I want an arch of size 3 with exactly 4 red blocks in it",
            "arch_bridge",
            3,
            constraints=[count("exactly", 4, "red")],
        ),
        # boundaries
        e("build a square border of size 4 with blue cubes", "boundary", 4, "blue", "cube"),
        e("make a boundary of 12 blocks", "boundary", None, constraints=[total(12)]),
        e("a square frame, size 5, out of orange dice", "boundary", 5, "orange", "dice"),
        e("Could you outline a square of size 3 in red?", "boundary", 3, "red"),
        e("boundary size 4, every block the same colour", "boundary", 4, constraints=[all_same()]),
        e(
            "a square outline made of 16 lego bricks with nothing green in it",
            "boundary",
            None,
            None,
            "lego",
            [total(16), none_of("green")],
        ),
        # x
        e("build an X of size 3 with purple cubes", "x", 3, "purple", "cube"),
        e("make an x shape with 8 blocks", "x", None, constraints=[total(8)]),
        e("could you build the letter X, size 4, using white dice?", "x", 4, "white", "dice"),
        e("X shape of size 2 with no two blocks the same colour", "x", 2, constraints=[all_different()]),
        e("an X made of 12 yellow cubes", "x", None, "yellow", "cube", [total(12)]),
        e(
            "Build a big X, size 5, and keep red blocks away from blue blocks.",
            "x",
            5,
            constraints=[not_near("red", "blue")],
        ),
        # chatty, several sentences, politeness, questions
        e("Hi robot! I'd like a tower. Height 4. Green dice, if you have them.", "tower", 4, "green", "dice"),
        e("We need stairs for the model. Five steps, white cubes.", "staircase", 5, "white", "cube"),
        e(
            "hey, build a row of length 8. Use blue and green blocks in turns.",
            "row",
            8,
            constraints=[alternating("blue", "green")],
        ),
        e(
            "Build a tower of height 5. The middle block must be red.",
            "tower",
            5,
            constraints=[position("middle", "red")],
        ),
        e(
            "i need a row of 3 cubes. they must all be different colours",
            "row",
            None,
            None,
            "cube",
            [total(3), all_different()],
        ),
        e(
            "Make a pyramid of height 2. Use only yellow blocks.",
            "pyramid",
            2,
            constraints=[only("yellow")],
        ),
        e(
            "How about a column of length 4 whose first block is purple?",
            "column",
            4,
            constraints=[position("first", "purple")],
        ),
        e("Would you mind building an X of size 3? Thanks!", "x", 3),
        e("Please, a staircase with 2 steps made of magenta lego.", "staircase", 2, "magenta", "lego"),
        e(
            "can i get a 6 high tower, red and yellow alternating",
            "tower",
            6,
            constraints=[alternating("red", "yellow")],
        ),
        e("Tower. 3 high. Cyan.", "tower", 3, "cyan"),
        e(
            "a tower of height 5, only red and blue blocks",
            "tower",
            5,
            constraints=[rest("blue", "red")],
        ),
        e(
            "a row of length 6: only green and white blocks please",
            "row",
            6,
            constraints=[rest("white", "green")],
        ),
        e(
            "pyramid of height 3, only blue and yellow blocks",
            "pyramid",
            3,
            constraints=[rest("yellow", "blue")],
        ),
        e(
            "Build a tower of height 6 with 2 red blocks and 2 green blocks",
            "tower",
            6,
            constraints=[count("exactly", 2, "red"), count("exactly", 2, "green")],
        ),
        e(
            "I want an inverted row of length 5 where every blue block is next to a white block",
            "inverted_row",
            5,
            constraints=[near("blue", "white")],
        ),
        e(
            "make a column of size 6 in which each orange block touches a purple one",
            "column",
            6,
            constraints=[near("orange", "purple")],
        ),
        e(
            "Could you build a row of size 7 where green blocks never sit next to yellow blocks?",
            "row",
            7,
            constraints=[not_near("green", "yellow")],
        ),
        e(
            "a staircase with 4 steps and no magenta block near a cyan or white one",
            "staircase",
            4,
            constraints=[not_near("magenta", "cyan", "white")],
        ),
        e(
            "build a boundary of size 4 that has exactly 3 red blocks",
            "boundary",
            4,
            constraints=[count("exactly", 3, "red")],
        ),
        e(
            "a row of length 5 where each block has the same shape as the block to its left",
            "row",
            5,
            constraints=[neighbour("shape", "left", True)],
        ),
        e(
            "Build a row of length 4. No block should have the same colour as the block to its right.",
            "row",
            4,
            constraints=[neighbour("color", "right", False)],
        ),
        e("stack a tower of grey cubes, height 4", "tower", 4, "gray", "cube"),
        e(
            "I'd like a tower 5 tall, all blocks of one colour, made of dice",
            "tower",
            5,
            None,
            "dice",
            [all_same()],
        ),
        e(
            "build a tower of height 4 where all the blocks are the same shape",
            "tower",
            4,
            constraints=[all_same("shape")],
        ),
        e("a row of length 3, each block a different shape", "row", 3, constraints=[all_different("shape")]),
        e("Could you build a tower of half a dozen blue cubes?", "tower", None, "blue", "cube", [total(6)]),
        e(
            "A staircase of three steps. Red on the bottom layer.",
            "staircase",
            3,
            constraints=[position("bottom", "red")],
        ),
        e(
            "Build a tower of height 5 that ends with a green block",
            "tower",
            5,
            constraints=[position("last", "green")],
        ),
        e(
            "Build an X of size 2 that begins with a blue block",
            "x",
            2,
            constraints=[position("first", "blue")],
        ),
        e(
            "Pls build an arch bridge of height 2, none of the blocks cyan",
            "arch_bridge",
            2,
            constraints=[none_of("cyan")],
        ),
        e(
            "build a diagonal_315 of size 5 with exactly one red block",
            "diagonal_315",
            5,
            constraints=[count("exactly", 1, "red")],
        ),
        e(
            "Make a tower of green dice as tall as the tower of white dice that is already there.",
            "tower",
            None,
            "green",
            "dice",
            [same_size("tower", "white", "dice")],
        ),
        e("inverted column of size 3, purple lego", "inverted_column", 3, "purple", "lego"),
        e(
            "An inverted column of length 4. Nothing yellow, please.",
            "inverted_column",
            4,
            constraints=[none_of("yellow")],
        ),
        e("give me a diagonal 135 out of 3 cyan dice", "diagonal_135", None, "cyan", "dice", [total(3)]),
        e("Diagonal 315, length 2, white.", "diagonal_315", 2, "white"),
        e(
            "a 135 degree diagonal of length 5 that ends with an orange block",
            "diagonal_135",
            5,
            constraints=[position("last", "orange")],
        ),
        e("arch bridge with 6 blocks", "arch_bridge", None, constraints=[total(6)]),
        e("tower of height 6, lego only", "tower", 6, constraints=[only(shape="lego")]),
        e(
            "Could you make a column of size 4? Cubes only, please.",
            "column",
            4,
            constraints=[only(shape="cube")],
        ),
        e("blue blocks only, a row of length 4", "row", 4, constraints=[only("blue")]),
        e(
            "a tower of height 5 where neighbouring blocks always differ in colour",
            "tower",
            5,
            constraints=[adjacent_differ()],
        ),
        e(
            "build an inverted column of length 6 with no two adjacent blocks in the same colour",
            "inverted_column",
            6,
            constraints=[adjacent_differ()],
        ),
        e(
            "a staircase of 10 blocks, only white and purple ones",
            "staircase",
            None,
            constraints=[total(10), rest("purple", "white")],
        ),
    ]


# Per concept: everyday names and the ways its size is said ({n} the size).
NAMES: dict[str, list[str]] = {
    "row": ["row", "row of blocks"],
    "column": ["column"],
    "tower": ["tower", "stack"],
    "inverted_row": ["inverted row"],
    "inverted_column": ["inverted column"],
    "diagonal_45": ["45-degree diagonal", "diagonal 45"],
    "diagonal_135": ["135-degree diagonal", "diagonal 135"],
    "diagonal_225": ["225-degree diagonal", "diagonal 225"],
    "diagonal_315": ["315-degree diagonal", "diagonal 315"],
    "staircase": ["staircase", "set of stairs"],
    "inverted_staircase": ["inverted staircase"],
    "pyramid": ["pyramid"],
    "arch_bridge": ["arch bridge"],
    "boundary": ["square boundary", "square border"],
    "x": ["X shape", "big X"],
}
SIZE_SAID: dict[str, list[str]] = {
    "row": ["{n} long", "of length {n}"],
    "column": ["{n} long", "of length {n}"],
    "tower": ["{n} high", "{n} tall", "of height {n}"],
    "inverted_row": ["of length {n}", "of size {n}"],
    "inverted_column": ["of length {n}", "of size {n}"],
    "diagonal_45": ["of length {n}"],
    "diagonal_135": ["of length {n}"],
    "diagonal_225": ["of length {n}"],
    "diagonal_315": ["of length {n}"],
    "staircase": ["with {n} steps", "of {n} steps"],
    "inverted_staircase": ["with {n} steps"],
    "pyramid": ["with {n} layers", "of height {n}"],
    "arch_bridge": ["of height {n}", "of size {n}"],
    "boundary": ["of size {n}"],
    "x": ["of size {n}"],
}
TOTAL_OF: dict[str, Callable[[int], int]] = {
    "staircase": lambda n: n * (n + 1) // 2,
    "inverted_staircase": lambda n: n * (n + 1) // 2,
    "pyramid": lambda n: n * n,
    "arch_bridge": lambda n: n * (n + 1),
    "boundary": lambda n: 4 * (n - 1),
    "x": lambda n: 4 * n,
}
TALL = ("tower", "staircase", "inverted_staircase", "pyramid", "arch_bridge")
LINEAR = ("row", "column", "tower", "inverted_row", "inverted_column")
SHAPES = [("cubes", "cube"), ("dice", "dice"), ("legos", "lego"), ("blocks", None)]


def _blocks(concept: str, size: int) -> int:
    return TOTAL_OF.get(concept, lambda n: n)(size)


class _Gen:
    """One frame's instance maker: picks concept, size, colours; returns (text, entry kwargs)."""

    def __init__(self, rng: random.Random) -> None:
        self.rng = rng

    def concept(self, among: tuple[str, ...] | None = None) -> str:
        return self.rng.choice(sorted(among or NAMES))

    def size(self, concept: str, hi: int = 6) -> int:
        lo = 3 if concept in ("boundary",) else 2
        top = 4 if concept in ("pyramid", "arch_bridge", "boundary", "x") else hi
        return self.rng.randint(lo, top)

    def name(self, concept: str) -> str:
        return self.rng.choice(NAMES[concept])

    def said(self, concept: str, n: int) -> str:
        return self.rng.choice(SIZE_SAID[concept]).format(n=n)

    def colours(self, k: int) -> list[str]:
        return self.rng.sample(COLOURS, k)

    def a(self, word: str) -> str:
        return ("an " if word[0] in "aeiouX" else "a ") + word


def _f_filter(g: _Gen) -> Json:
    c = g.concept()
    n = g.size(c)
    col = g.colours(1)[0]
    word, shape = g.rng.choice(SHAPES[:3])
    text = f"my little one wants {g.a(g.name(c))} {g.said(c, n)}, in {col} {word}"
    return entry(text, c, n, col, shape, source="template")


def _f_total(g: _Gen) -> Json:
    c = g.concept()
    n = g.size(c)
    m = _blocks(c, n)
    col = g.colours(1)[0]
    word, shape = g.rng.choice(SHAPES)
    text = f"I have {NUMBERS[m] if m <= 10 else m} {col} {word}; turn them into {g.a(g.name(c))}"
    got = entry(text, c, None, col, shape, [total(m)], source="template")
    assert got["call"] == entry(text, c, n, col, shape)["call"], text
    return got


def _f_place(g: _Gen) -> Json:
    c = g.concept(LINEAR + TALL)
    n = g.size(c)
    places = ["first", "last"] + (["bottom", "top"] if c in TALL else [])
    if c in LINEAR and n % 2 == 1:
        places.append("middle")
    place = g.rng.choice(places)
    col = g.colours(1)[0]
    text = f"{g.a(g.name(c))} {g.said(c, n)}, and make sure the {place} block is {col}"
    if place in ("bottom", "top") and c not in ("tower",):
        text = f"{g.a(g.name(c))} {g.said(c, n)}, and make sure the {place} layer is {col}"
    return entry(text, c, n, constraints=[position(place, col)], source="template")


def _f_ends(g: _Gen) -> Json:
    c = g.concept()
    n = g.size(c)
    c1, c2 = g.colours(2)
    ends = f"begins with {g.a(c1)} block and finishes with {g.a(c2)} one"
    text = f"could you do {g.a(g.name(c))} {g.said(c, n)} that {ends}?"
    return entry(text, c, n, constraints=[position("first", c1), position("last", c2)], source="template")


def _f_same(g: _Gen) -> Json:
    c = g.concept()
    n = g.size(c)
    text = f"{g.name(c).capitalize()} {g.said(c, n)}; keep every block one colour."
    return entry(text, c, n, constraints=[all_same()], source="template")


def _f_different(g: _Gen) -> Json:
    c = g.concept(tuple(k for k in NAMES if k not in ("pyramid", "arch_bridge", "boundary", "x")))
    n = g.size(c, 4 if c in TALL else 6)
    text = f"put up {g.a(g.name(c))} {g.said(c, n)} where no colour is used twice"
    return entry(text, c, n, constraints=[all_different()], source="template")


def _f_count(g: _Gen) -> Json:
    c = g.concept()
    n = g.size(c)
    k = g.rng.randint(1, min(4, _blocks(c, n) - 1))
    col = g.colours(1)[0]
    noun = "block" if k == 1 else "blocks"
    text = f"Please build {g.a(g.name(c))} {g.said(c, n)} containing exactly {NUMBERS[k]} {col} {noun}."
    return entry(text, c, n, constraints=[count("exactly", k, col)], source="template")


def _f_counts(g: _Gen) -> Json:
    c = g.concept(("tower", "row", "column", "inverted_row", "staircase", "inverted_staircase"))
    n = g.rng.randint(3, 4) if c in TALL else g.rng.randint(3, 7)
    m = _blocks(c, n)
    k1 = g.rng.randint(1, m - 1)
    c1, c2 = g.colours(2)
    text = f"build {g.a(g.name(c))} from {NUMBERS[k1]} {c1} and {NUMBERS[m - k1]} {c2} blocks"
    cons = [count("exactly", k1, c1), count("exactly", m - k1, c2), total(m)]
    got = entry(text, c, None, constraints=cons, source="template")
    assert got["call"] == entry(text, c, n)["call"], text
    return got


def _f_alternate(g: _Gen) -> Json:
    c = g.concept(LINEAR + ("staircase", "diagonal_45", "diagonal_315"))
    n = g.size(c)
    c1, c2 = g.colours(2)
    text = f"{g.a(g.name(c))} {g.said(c, n)}, switching between {c1} and {c2} block by block"
    return entry(text, c, n, constraints=[alternating(c1, c2)], source="template")


def _f_apart(g: _Gen) -> Json:
    c = g.concept(tuple(k for k in NAMES if not k.startswith("diagonal")))
    n = g.size(c)
    c1, c2 = g.colours(2)
    text = f"I'd like {g.a(g.name(c))} {g.said(c, n)}, and {c1} must never touch {c2}"
    return entry(text, c, n, constraints=[not_near(c1, c2)], source="template")


def _f_near(g: _Gen) -> Json:
    c = g.concept(tuple(k for k in NAMES if not k.startswith("diagonal")))
    n = g.size(c)
    c1, c2 = g.colours(2)
    text = f"make {g.a(g.name(c))} {g.said(c, n)} in which every {c1} block has {g.a(c2)} neighbour"
    return entry(text, c, n, constraints=[near(c1, c2)], source="template")


def _f_leave_out(g: _Gen) -> Json:
    c = g.concept()
    n = g.size(c)
    col = g.colours(1)[0]
    word, shape = g.rng.choice(SHAPES[:3])
    text = f"{g.a(g.name(c)).capitalize()} {g.said(c, n)} made of {word}, but leave out anything {col}."
    return entry(text, c, n, None, shape, [none_of(col)], source="template")


def _f_base(g: _Gen) -> Json:
    c = g.concept(("staircase", "inverted_staircase", "pyramid", "arch_bridge"))
    n = g.rng.randint(2, 6)
    width = {"pyramid": 2 * n - 1, "arch_bridge": 2 * n}.get(c, n)
    col = g.colours(1)[0]
    said = NUMBERS[width] if width <= 10 else str(width)
    text = f"Can you give me {g.a(col)} {g.name(c)} with a base {said} blocks across?"
    got = entry(text, c, None, col, None, [base_width(width)], source="template")
    assert got["call"] == entry(text, c, n, col)["call"], text
    return got


FRAMES: list[Callable[[_Gen], Json]] = [
    _f_filter,
    _f_total,
    _f_place,
    _f_ends,
    _f_same,
    _f_different,
    _f_count,
    _f_counts,
    _f_alternate,
    _f_apart,
    _f_near,
    _f_leave_out,
    _f_base,
]


def _templates() -> list[Json]:
    rng = random.Random(SEED)
    g = _Gen(rng)
    out: list[Json] = []
    seen: set[str] = set()
    for frame in FRAMES:
        made = 0
        while made < PER_FRAME:
            got = frame(g)
            if got["text"] in seen:
                continue
            seen.add(str(got["text"]))
            out.append(got)
            made += 1
    return out


def heldout5_entries() -> list[Json]:
    """The fifth held-out part: the hand-written entries, then the template ones."""
    return _hand() + _templates()

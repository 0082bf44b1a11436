"""The fourth held-out part of the corpus: hand-written instructions and instructions from this
part's own sentence frames, each with its expected reading.

Written by a separate session that had not read the reader's code, its patterns or grammars, the
dev part or the other parts' generators; the expected readings follow the README's conventions
and come from the parameters below (spg.agent.corpus.entries), never from the reader.
"""

from __future__ import annotations

import random
from typing import Callable

from spg.agent.corpus.entries import (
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

# Everyday names of the 15 concepts.
NAMES: dict[str, tuple[str, ...]] = {
    "tower": ("tower", "stack"),
    "row": ("row", "line"),
    "column": ("column",),
    "inverted_row": ("inverted row", "reversed row"),
    "inverted_column": ("inverted column", "reversed column"),
    "diagonal_45": ("45 degree diagonal", "diagonal at 45 degrees"),
    "diagonal_135": ("135 degree diagonal", "diagonal at 135 degrees"),
    "diagonal_225": ("225 degree diagonal", "diagonal at 225 degrees"),
    "diagonal_315": ("315 degree diagonal", "diagonal at 315 degrees"),
    "staircase": ("staircase", "set of stairs"),
    "inverted_staircase": ("inverted staircase", "reversed staircase"),
    "pyramid": ("pyramid",),
    "arch_bridge": ("arch bridge", "bridge"),
    "boundary": ("boundary", "square border"),
    "x": ("cross", "x"),
}
SIZES: dict[str, tuple[int, ...]] = {
    "pyramid": (2, 3, 4),
    "arch_bridge": (2, 3),
    "boundary": (3, 4, 5),
    "x": (2, 3, 4),
}
COLOURS = ("red", "green", "blue", "yellow", "cyan", "magenta", "white", "orange", "purple", "gray")
PLURAL = {"cube": "cubes", "dice": "dice", "lego": "lego blocks"}
NUMBER_WORDS = {1: "one", 2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}
SOURCE = "heldout4-template-{}"


def _a(name: str) -> str:
    """The name with its indefinite article."""
    return ("an " if name[0] in "aeiox" else "a ") + name


def hand_entries() -> list[Json]:
    """Instructions written by hand, as different people would type them."""
    e = entry
    return [
        e("can you stack five red cubes for me?", "tower", None, "red", "cube", [total(5)]),
        e("line up three green dice", "row", None, "green", "dice", [total(3)]),
        e(
            "I'd like a pyramid whose base is 5 blocks wide, please",
            "pyramid",
            None,
            None,
            None,
            [base_width(5)],
        ),
        e("put together a staircase with 15 blocks in it", "staircase", None, None, None, [total(15)]),
        e("Make a tower 4 high out of blue lego.", "tower", 4, "blue", "lego"),
        e("a 3-step staircase in yellow", "staircase", 3, "yellow"),
        e("Could you build an arch bridge of height 2 with white cubes?", "arch_bridge", 2, "white", "cube"),
        e(
            "build a tower of size 5. The bottom block is red.",
            "tower",
            5,
            None,
            None,
            [position("bottom", "red")],
        ),
        e(
            "Build a tower of size 4 whose top block is green.",
            "tower",
            4,
            None,
            None,
            [position("top", "green")],
        ),
        e(
            "I want a row of size 5 that starts with a blue block and ends with a red block",
            "row",
            5,
            None,
            None,
            [position("first", "blue"), position("last", "red")],
        ),
        e(
            "make a row of size 5 with a yellow block in the middle",
            "row",
            5,
            None,
            None,
            [position("middle", "yellow")],
        ),
        e(
            "build a column of size 4 where every block is a different colour",
            "column",
            4,
            None,
            None,
            [all_different()],
        ),
        e("build a pyramid of size 2, all blocks the same colour", "pyramid", 2, None, None, [all_same()]),
        e(
            "Please build a tower of size 6 using alternating red and white blocks.",
            "tower",
            6,
            None,
            None,
            [alternating("red", "white")],
        ),
        e(
            "stack six blocks, red and blue in turns",
            "tower",
            None,
            None,
            None,
            [total(6), alternating("red", "blue")],
        ),
        e(
            "build a staircase of size 3 where no green block is next to a blue one",
            "staircase",
            3,
            None,
            None,
            [not_near("green", "blue")],
        ),
        e(
            "Build a boundary of size 4. Blue blocks must never touch.",
            "boundary",
            4,
            None,
            None,
            [not_near("blue", "blue")],
        ),
        e(
            "make an x of size 3 in which every red block is next to a white block",
            "x",
            3,
            None,
            None,
            [near("red", "white")],
        ),
        e(
            "build a row of size 6 with exactly 2 green blocks and the rest yellow",
            "row",
            6,
            None,
            None,
            [count("exactly", 2, "green"), rest("yellow", "green")],
        ),
        e(
            "build a tower of size 4 with at least 2 purple blocks",
            "tower",
            4,
            None,
            None,
            [count("at least", 2, "purple")],
        ),
        e(
            "build a pyramid of size 3 with at most 4 orange blocks",
            "pyramid",
            3,
            None,
            None,
            [count("at most", 4, "orange")],
        ),
        e(
            "build a tower of two green and three red blocks",
            "tower",
            None,
            None,
            None,
            [count("exactly", 2, "green"), count("exactly", 3, "red"), total(5)],
        ),
        e("build a row of size 4 with no dice", "row", 4, None, None, [none_of(shape="dice")]),
        e(
            "Build an inverted staircase of size 3. Use only cubes.",
            "inverted_staircase",
            3,
            None,
            None,
            [only(shape="cube")],
        ),
        e(
            "build a set of stairs of size 4 so that every block has the same colour as the block to its left",
            "staircase",
            4,
            None,
            None,
            [neighbour("color", "left", True)],
        ),
        e(
            "build a tower of size 5 where no block has the same colour as the block below it",
            "tower",
            5,
            None,
            None,
            [neighbour("color", "below", False)],
        ),
        e(
            "make a staircase of size 3 where every block on top of a red block is blue",
            "staircase",
            3,
            None,
            None,
            [implies("top", "red", "blue")],
        ),
        e(
            "build a pyramid of size 3 in which no two neighbouring blocks have the same colour",
            "pyramid",
            3,
            None,
            None,
            [adjacent_differ("color")],
        ),
        e(
            "Construct a tower of white dice as tall as the existing tower of green cubes.",
            "tower",
            None,
            "white",
            "dice",
            [same_size("tower", "green", "cube")],
        ),
        e("hey, build me a row of size 3 using orange cubes", "row", 3, "orange", "cube"),
        e("tower, size 2, magenta dice", "tower", 2, "magenta", "dice"),
        e(
            "would you mind building a 45 degree diagonal of size 4 with cyan blocks?",
            "diagonal_45",
            4,
            "cyan",
        ),
        e(
            "build a diagonal at 135 degrees of length 3 made of purple lego",
            "diagonal_135",
            3,
            "purple",
            "lego",
        ),
        e("I need a 225 degree diagonal of size 5.", "diagonal_225", 5),
        e("Let's do a diagonal at 315 degrees, size 2, in gray.", "diagonal_315", 2, "gray"),
        e("build an inverted row of size 4 using red dice", "inverted_row", 4, "red", "dice"),
        e(
            "can you make an inverted column of size 3 out of green cubes?",
            "inverted_column",
            3,
            "green",
            "cube",
        ),
        e("a cross of size 2 made of white lego, please", "x", 2, "white", "lego"),
        e("build a border of size 5 with yellow blocks", "boundary", 5, "yellow"),
        e("put four blocks on top of one another", "tower", None, None, None, [total(4)]),
        e("pile up three purple dice please", "tower", None, "purple", "dice", [total(3)]),
        e("Build a pyramid of 9 blocks.", "pyramid", None, None, None, [total(9)]),
        e("make a bridge out of 12 blocks", "arch_bridge", None, None, None, [total(12)]),
        e("build a border using 16 blocks", "boundary", None, None, None, [total(16)]),
        e("I'd like an x made of 8 cubes", "x", None, None, "cube", [total(8)]),
        e("build a staircase whose base is 4 blocks wide", "staircase", None, None, None, [base_width(4)]),
        e(
            "Could you build a pyramid with a base 9 blocks wide?",
            "pyramid",
            None,
            None,
            None,
            [base_width(9)],
        ),
        e("Build a row of size 4. Only red blocks, please.", "row", 4, None, None, [only("red")]),
        e("build a tower of size 3, lego only", "tower", 3, None, None, [only(shape="lego")]),
        e("build a row of size 5 without any green blocks", "row", 5, None, None, [none_of("green")]),
        e(
            "Make a tower of size 4 where all the blocks are the same shape.",
            "tower",
            4,
            None,
            None,
            [all_same("shape")],
        ),
        e(
            "build a row of size 3 in which every block is a different shape",
            "row",
            3,
            None,
            None,
            [all_different("shape")],
        ),
        e(
            "build a column of size 4 where every block has the same shape as the block behind it",
            "column",
            4,
            None,
            None,
            [neighbour("shape", "back", True)],
        ),
        e(
            "build a row of size 4 where no block has the same colour as the block to its right",
            "row",
            4,
            None,
            None,
            [neighbour("color", "right", False)],
        ),
        e(
            "build a tower of size 5 whose first block is white and whose last block is gray",
            "tower",
            5,
            None,
            None,
            [position("first", "white"), position("last", "gray")],
        ),
        e(
            "Build a staircase of size 3. The top block is orange.",
            "staircase",
            3,
            None,
            None,
            [position("top", "orange")],
        ),
        e(
            "build a pyramid of size 3 whose bottom layer is green",
            "pyramid",
            3,
            None,
            None,
            [position("bottom", "green")],
        ),
        e(
            "build an arch bridge of size 2 where every yellow block touches a blue block",
            "arch_bridge",
            2,
            None,
            None,
            [near("yellow", "blue")],
        ),
        e(
            "make a tower of size 6 where red blocks are never next to green or white blocks",
            "tower",
            6,
            None,
            None,
            [not_near("red", "green", "white")],
        ),
        e(
            "build a row of size 5 containing two white and three cyan blocks",
            "row",
            5,
            None,
            None,
            [count("exactly", 2, "white"), count("exactly", 3, "cyan")],
        ),
        e(
            "Build a tower of size 4 that alternates between green and yellow.",
            "tower",
            4,
            None,
            None,
            [alternating("green", "yellow")],
        ),
        e(
            "Could you make a boundary of size 3 where no two blocks next to each other share a colour?",
            "boundary",
            3,
            None,
            None,
            [adjacent_differ("color")],
        ),
        e(
            "build a tower of size 4 such that every block below a blue block is yellow",
            "tower",
            4,
            None,
            None,
            [implies("below", "blue", "yellow")],
        ),
        e(
            "I'd like a staircase of size 3 where every block to the right of a green block is red",
            "staircase",
            3,
            None,
            None,
            [implies("right", "green", "red")],
        ),
        e(
            "Build a row of green cubes as long as the existing row of blue dice",
            "row",
            None,
            "green",
            "cube",
            [same_size("row", "blue", "dice")],
        ),
        e(
            "build a tower the same height as the existing tower of red cubes, using yellow lego",
            "tower",
            None,
            "yellow",
            "lego",
            [same_size("tower", "red", "cube")],
        ),
        e("Is it possible to build a tower of size 3 with red cubes?", "tower", 3, "red", "cube"),
        e("Can you line up 6 cyan cubes?", "row", None, "cyan", "cube", [total(6)]),
        e(
            "build a tower of size 5 with exactly one white block",
            "tower",
            5,
            None,
            None,
            [count("exactly", 1, "white")],
        ),
        e(
            "build a staircase of size 3 with no more than two red blocks",
            "staircase",
            3,
            None,
            None,
            [count("at most", 2, "red")],
        ),
        e(
            "make a pyramid of size 2 with at least one green block and at least one blue block",
            "pyramid",
            2,
            None,
            None,
            [count("at least", 1, "green"), count("at least", 1, "blue")],
        ),
        e(
            "build a row of size 4. The first block is red, the last one is blue.",
            "row",
            4,
            None,
            None,
            [position("first", "red"), position("last", "blue")],
        ),
        e(
            "I want a tower of size 4 with only red and blue blocks",
            "tower",
            4,
            None,
            None,
            [rest("blue", "red")],
        ),
        e(
            "build a tower of size 3 that starts with a green cube",
            "tower",
            3,
            None,
            None,
            [position("first", "green", "cube")],
        ),
        e(
            "make a column of size 5 where the middle block is purple",
            "column",
            5,
            None,
            None,
            [position("middle", "purple")],
        ),
        e(
            "Build an inverted staircase of 6 blocks with all blocks the same colour.",
            "inverted_staircase",
            None,
            None,
            None,
            [total(6), all_same()],
        ),
        e(
            "stack 4 blocks so that no two of them have the same colour",
            "tower",
            None,
            None,
            None,
            [total(4), all_different()],
        ),
        e(
            "build a column of size 5 where every block in front of a white block is red",
            "column",
            5,
            None,
            None,
            [implies("front", "white", "red")],
        ),
        e(
            "build an inverted staircase of size 3 where every block to the left of a yellow block is blue",
            "inverted_staircase",
            3,
            None,
            None,
            [implies("left", "yellow", "blue")],
        ),
        e(
            "build a pyramid of size 2 so that blocks that touch each other never have the same colour",
            "pyramid",
            2,
            None,
            None,
            [adjacent_differ("color")],
        ),
        e(
            "Build a row of size 5 where neighbouring blocks always differ in shape.",
            "row",
            5,
            None,
            None,
            [adjacent_differ("shape")],
        ),
        e(
            "make a tower of size 5 with exactly three yellow blocks and the rest green",
            "tower",
            5,
            None,
            None,
            [count("exactly", 3, "yellow"), rest("green", "yellow")],
        ),
        e(
            "build a stack of size 3 with a white block at the bottom",
            "tower",
            3,
            None,
            None,
            [position("bottom", "white")],
        ),
        e(
            "make a tower of size 5, the bottom one blue and the top one yellow",
            "tower",
            5,
            None,
            None,
            [position("bottom", "blue"), position("top", "yellow")],
        ),
        e(
            "build an inverted row of size 3 whose middle block is green",
            "inverted_row",
            3,
            None,
            None,
            [position("middle", "green")],
        ),
        e(
            "Could you build a column of size 3 ending with a red block?",
            "column",
            3,
            None,
            None,
            [position("last", "red")],
        ),
        e(
            "build a row of size 3 that begins with a cube",
            "row",
            3,
            None,
            None,
            [position("first", None, "cube")],
        ),
        e(
            "can you build a pyramid that is 7 blocks wide at the base?",
            "pyramid",
            None,
            None,
            None,
            [base_width(7)],
        ),
        e(
            "make a stack of blue cubes just as high as the existing stack of yellow dice",
            "tower",
            None,
            "blue",
            "cube",
            [same_size("tower", "yellow", "dice")],
        ),
    ]


def _frames() -> list[tuple[int, list[str], Callable[[random.Random, str], Json]]]:
    """(frame number, concepts it is filled with, filler(rng, concept) -> entry)."""
    every = list(NAMES)
    vertical = ["tower", "staircase", "inverted_staircase", "pyramid"]
    totals = ["tower", "row", "staircase", "inverted_staircase", "pyramid", "arch_bridge", "boundary", "x"]

    def size(rng: random.Random, concept: str) -> int:
        return rng.choice(SIZES.get(concept, (2, 3, 4, 5)))

    def name(rng: random.Random, concept: str) -> str:
        return rng.choice(NAMES[concept])

    def two(rng: random.Random) -> tuple[str, str]:
        c1, c2 = rng.sample(COLOURS, 2)
        return c1, c2

    def f0(rng: random.Random, c: str) -> Json:
        n, col = size(rng, c), rng.choice(COLOURS)
        return entry(f"could you put together {_a(name(rng, c))} of size {n} in {col}?", c, n, col)

    def f1(rng: random.Random, c: str) -> Json:
        n, col, sh = size(rng, c), rng.choice(COLOURS), rng.choice(list(PLURAL))
        text = f"{name(rng, c).capitalize()} of size {n}, {col} {PLURAL[sh]} only."
        return entry(text, c, n, None, None, [only(col, sh)])

    def f2(rng: random.Random, c: str) -> Json:
        n, (c1, c2) = size(rng, c), two(rng)
        text = f"I'd like {_a(name(rng, c))} of size {n} where every {c1} block sits next to {_a(c2)} block"
        return entry(text, c, n, None, None, [near(c1, c2)])

    def f3(rng: random.Random, c: str) -> Json:
        n, (c1, c2) = size(rng, c), two(rng)
        text = f"build {_a(name(rng, c))} of size {n}; the first block should be {c1} and the last one {c2}"
        return entry(text, c, n, None, None, [position("first", c1), position("last", c2)])

    def f4(rng: random.Random, c: str) -> Json:
        n = size(rng, c)
        k, col = rng.randint(1, 2), rng.choice(COLOURS)
        blocks = "blocks" if k > 1 else "block"
        text = f"make {_a(name(rng, c))} of size {n} that contains at least {NUMBER_WORDS[k]} {col} {blocks}"
        return entry(text, c, n, None, None, [count("at least", k, col)])

    def f5(rng: random.Random, c: str) -> Json:
        n, (c1, c2) = size(rng, c), two(rng)
        text = f"please build {_a(name(rng, c))} of size {n} and make sure the {c1} blocks never touch the {c2} ones"
        return entry(text, c, n, None, None, [not_near(c1, c2)])

    def f6(rng: random.Random, c: str) -> Json:
        n = size(rng, c)
        return entry(
            f"build {_a(name(rng, c))} of size {n} where all the blocks are one colour",
            c,
            n,
            None,
            None,
            [all_same()],
        )

    def f7(rng: random.Random, c: str) -> Json:
        n = size(rng, c)
        text = f"Build {_a(name(rng, c))} of size {n}. No two blocks may have the same colour."
        return entry(text, c, n, None, None, [all_different()])

    def f8(rng: random.Random, c: str) -> Json:
        n, (c1, c2) = size(rng, c), two(rng)
        text = f"can you build {_a(name(rng, c))} of size {n} with {c1} and {c2} blocks taking turns?"
        return entry(text, c, n, None, None, [alternating(c1, c2)])

    def f9(rng: random.Random, c: str) -> Json:
        n, col = size(rng, c), rng.choice(COLOURS)
        text = f"build {_a(name(rng, c))} of size {n} without using any {col} blocks"
        return entry(text, c, n, None, None, [none_of(col)])

    def f10(rng: random.Random, c: str) -> Json:
        sizes = {
            "tower": (3, 5, 6),
            "row": (4, 5, 6),
            "staircase": (2, 3, 4),
            "inverted_staircase": (2, 3, 4),
        }
        s = rng.choice(sizes.get(c, SIZES.get(c, (2, 3))))
        n = {
            "tower": s,
            "row": s,
            "staircase": s * (s + 1) // 2,
            "inverted_staircase": s * (s + 1) // 2,
            "pyramid": s * s,
            "arch_bridge": s * (s + 1),
            "boundary": 4 * (s - 1),
            "x": 4 * s,
        }[c]
        words = NUMBER_WORDS.get(n, str(n))
        return entry(f"make {_a(name(rng, c))} from exactly {words} blocks", c, None, None, None, [total(n)])

    directions = [
        ("to its left", "left"),
        ("to its right", "right"),
        ("on top of it", "top"),
        ("below it", "below"),
        ("behind it", "back"),
        ("in front of it", "front"),
    ]

    def f11(rng: random.Random, c: str) -> Json:
        n = size(rng, c)
        phrase, d = rng.choice(directions)
        text = (
            f"build {_a(name(rng, c))} of size {n} where each block has the same colour as the one {phrase}"
        )
        return entry(text, c, n, None, None, [neighbour("color", d, True)])

    def f12(rng: random.Random, c: str) -> Json:
        n, col = size(rng, c), rng.choice(COLOURS)
        text = f"Build {_a(name(rng, c))} of size {n}. Its top block has to be {col}."
        return entry(text, c, n, None, None, [position("top", col)])

    return [
        (0, every, f0),
        (1, every, f1),
        (2, every, f2),
        (3, every, f3),
        (4, every, f4),
        (5, every, f5),
        (6, every, f6),
        (7, every, f7),
        (8, every, f8),
        (9, every, f9),
        (10, totals, f10),
        (11, every, f11),
        (12, vertical, f12),
    ]


def template_entries(per_frame: int = 6) -> list[Json]:
    """Every frame filled `per_frame` times with different concepts, colours, shapes and sizes."""
    rng = random.Random(2904)
    out: list[Json] = []
    seen: set[str] = set()
    for number, concepts, fill in _frames():
        pool = list(concepts)
        rng.shuffle(pool)
        made = 0
        i = 0
        while made < per_frame:
            concept = pool[i % len(pool)]
            i += 1
            e = fill(rng, concept)
            if e["text"] in seen:
                continue
            seen.add(str(e["text"]))
            e["source"] = SOURCE.format(number)
            out.append(e)
            made += 1
    return out


def heldout4_entries() -> list[Json]:
    """The fourth held-out part: hand-written entries, then the template entries."""
    return hand_entries() + template_entries()

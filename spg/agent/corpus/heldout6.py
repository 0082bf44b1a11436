"""The sixth held-out part: written blind to the reader (issue 29), by another engineer.

The writer read only the corpus README, entries.py, build.py, the paper's concepts and the program
syntax, never the reader or the other parts. The expected readings come from the parameters each
entry is written with (entries.py), totals and base widths solved by executing the paper's programs.
"""

from __future__ import annotations

import random

from spg.agent.corpus.entries import (
    Json,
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
from spg.agent.corpus.entries import (
    adjacent_differ as adj_differ,
)


def _hand() -> list[Json]:
    e = entry
    ex = "exactly"
    return [
        # towers, under their everyday names
        e("stack five red cubes", "tower", color="red", shape="cube", constraints=[total(5)]),
        e("Could you build me a tower 4 high?", "tower", 4),
        e("i need a pile of 6 blocks", "tower", constraints=[total(6)]),
        e("Make a pillar of size 3 out of green lego.", "tower", 3, "green", "lego"),
        e("tower, height 7, blue", "tower", 7, "blue"),
        e(
            "Please stack up three yellow dice.",
            "tower",
            color="yellow",
            shape="dice",
            constraints=[total(3)],
        ),
        e(
            "build a tower of height 5 where the bottom block is white",
            "tower",
            5,
            constraints=[position("bottom", "white")],
        ),
        e(
            "I'd like a stack of size 4 with a red block on top.",
            "tower",
            4,
            constraints=[position("top", "red")],
        ),
        e(
            "Can you pile up 6 blocks so that they are all different colours?",
            "tower",
            constraints=[total(6), all_different("color")],
        ),
        e("A 5 high tower, all blocks the same colour please.", "tower", 5, constraints=[all_same("color")]),
        e("BUILD A TOWER OF SIZE 3 USING ORANGE CUBES", "tower", 3, "orange", "cube"),
        e(
            "hey robot, put together a tower that's 6 tall, alternating purple and white blocks",
            "tower",
            6,
            constraints=[alternating("purple", "white")],
        ),
        e("Build a tower of height 4 with no dice in it.", "tower", 4, constraints=[none_of(shape="dice")]),
        e(
            "stack 8 blocks, exactly three of them green",
            "tower",
            constraints=[total(8), count(ex, 3, "green")],
        ),
        e(
            "Make a tower as tall as the existing tower of white dice.",
            "tower",
            None,
            constraints=[same_size("tower", "white", "dice")],
        ),
        e(
            "could you build a tower just as high as the red tower over there?",
            "tower",
            None,
            constraints=[same_size("tower", "red", None)],
        ),
        e(
            "I want a tower of size 5 whose top block is cyan and whose bottom block is magenta.",
            "tower",
            5,
            constraints=[position("top", "cyan"), position("bottom", "magenta")],
        ),
        e("A tower of height 6. Only red and blue blocks.", "tower", 6, constraints=[rest("blue", "red")]),
        e(
            "tower of size 4, the blue blocks must never be next to the yellow ones",
            "tower",
            4,
            constraints=[not_near("blue", "yellow")],
        ),
        e("Would you stack seven lego bricks for me? Thanks!", "tower", shape="lego", constraints=[total(7)]),
        e(
            "Build a 5-block tower that starts with a green block.",
            "tower",
            constraints=[total(5), position("first", "green")],
        ),
        e(
            "pile up two red and three blue blocks",
            "tower",
            constraints=[count(ex, 2, "red"), count(ex, 3, "blue"), total(5)],
        ),
        e(
            "Tower, size 6: exactly 2 blue blocks and the rest red.",
            "tower",
            6,
            constraints=[count(ex, 2, "blue"), rest("red", "blue")],
        ),
        # rows and columns
        e("make a row of 5 blocks", "row", constraints=[total(5)]),
        e("Please line up four purple cubes.", "row", color="purple", shape="cube", constraints=[total(4)]),
        e(
            "a row of length 6, alternating red and green",
            "row",
            6,
            constraints=[alternating("red", "green")],
        ),
        e(
            "Can you build a row of size 5 where no two neighbouring blocks have the same colour?",
            "row",
            5,
            constraints=[adj_differ("color")],
        ),
        e(
            "I need a row 7 long that ends with a yellow block.",
            "row",
            7,
            constraints=[position("last", "yellow")],
        ),
        e(
            "build a row of length 5 with a white block in the middle",
            "row",
            5,
            constraints=[position("middle", "white")],
        ),
        e("Row of 4 blue dice please", "row", color="blue", shape="dice", constraints=[total(4)]),
        e(
            "Lay out a row of size 6 made of gray blocks, but keep it free of lego.",
            "row",
            6,
            "gray",
            constraints=[none_of(shape="lego")],
        ),
        e(
            "could u make a row of length 8 with exactly 4 orange blocks",
            "row",
            8,
            constraints=[count(ex, 4, "orange")],
        ),
        e(
            "A row of size 5 where every block is a different shape.",
            "row",
            5,
            constraints=[all_different("shape")],
        ),
        e(
            "Build a row of size 6. Every green block should be next to a blue block.",
            "row",
            6,
            constraints=[near("green", "blue")],
        ),
        e("row of length 4, all the same shape", "row", 4, constraints=[all_same("shape")]),
        e("I would love a row 5 long, in cyan.", "row", 5, "cyan"),
        e(
            "Make a row of size 6 in which each block differs in colour from the block to its left.",
            "row",
            6,
            constraints=[neighbour("color", "left", False)],
        ),
        e(
            "make a row of length 5 where any block to the right of a red block is white",
            "row",
            5,
            constraints=[implies("right", "red", "white")],
        ),
        e("build a column of size 4", "column", 4),
        e("Could you make a column of length 6 using magenta lego?", "column", 6, "magenta", "lego"),
        e(
            "a column of length 5 that begins with a red block and ends with a blue one",
            "column",
            5,
            constraints=[position("first", "red"), position("last", "blue")],
        ),
        e("Line up 3 green blocks in a column.", "column", color="green", constraints=[total(3)]),
        e("Column of size 7; only cubes.", "column", 7, constraints=[only(shape="cube")]),
        e(
            "build a column of length 6 with exactly one yellow block and exactly two purple blocks",
            "column",
            6,
            constraints=[count(ex, 1, "yellow"), count(ex, 2, "purple")],
        ),
        e("I need a reversed row of size 5.", "inverted_row", 5),
        e("make an inverted row of length 4 out of blue cubes", "inverted_row", 4, "blue", "cube"),
        e(
            "Could you build a backwards row of size 6, alternating white and orange?",
            "inverted_row",
            6,
            constraints=[alternating("white", "orange")],
        ),
        e("an inverted column of length 5 please", "inverted_column", 5),
        e(
            "Build a reversed column of size 4 where all the blocks are different colours.",
            "inverted_column",
            4,
            constraints=[all_different("color")],
        ),
        e("reverse column, 6 long, red dice", "inverted_column", 6, "red", "dice"),
        # diagonals
        e("build a diagonal of length 4 at 45 degrees", "diagonal_45", 4),
        e("Please make a 45 degree diagonal of size 5 using green blocks.", "diagonal_45", 5, "green"),
        e("Could you lay a diagonal line of length 3 at 135 degrees?", "diagonal_135", 3),
        e(
            "a diagonal at 135 degrees, size 6, ending with a red block",
            "diagonal_135",
            6,
            constraints=[position("last", "red")],
        ),
        e(
            "I want a diagonal of length 5 at 225 degrees made of yellow cubes.",
            "diagonal_225",
            5,
            "yellow",
            "cube",
        ),
        e(
            "diagonal, 225 degrees, length 4, no blue blocks",
            "diagonal_225",
            4,
            constraints=[none_of("blue")],
        ),
        e("Make a diagonal line at 315 degrees of size 4.", "diagonal_315", 4),
        e(
            "Build a 315 degree diagonal of length 6 whose first block is white.",
            "diagonal_315",
            6,
            constraints=[position("first", "white")],
        ),
        e(
            "Can you make a diagonal at 45 degrees of length 7 with every block the same colour?",
            "diagonal_45",
            7,
            constraints=[all_same("color")],
        ),
        # staircases
        e("build a staircase with 4 steps", "staircase", 4),
        e("Could you make some stairs 3 steps high out of orange lego?", "staircase", 3, "orange", "lego"),
        e("I need a staircase of 10 blocks.", "staircase", constraints=[total(10)]),
        e(
            "make a flight of stairs with 5 steps, the top block purple",
            "staircase",
            5,
            constraints=[position("top", "purple")],
        ),
        e("A 3-step staircase in white, please.", "staircase", 3, "white"),
        e("Build a staircase whose bottom row is 4 blocks wide.", "staircase", constraints=[base_width(4)]),
        e(
            "staircase, 4 steps, exactly 3 red blocks, the rest gray",
            "staircase",
            4,
            constraints=[count(ex, 3, "red"), rest("gray", "red")],
        ),
        e(
            "Can you build steps of size 5, all of them the same colour?",
            "staircase",
            5,
            constraints=[all_same("color")],
        ),
        e(
            "Please build a staircase with 3 steps and keep the red blocks away from the green ones.",
            "staircase",
            3,
            constraints=[not_near("red", "green")],
        ),
        e("an inverted staircase with 4 steps", "inverted_staircase", 4),
        e("Make a reversed staircase of size 3 using blue dice.", "inverted_staircase", 3, "blue", "dice"),
        e("Could you build an upside down staircase with 5 steps?", "inverted_staircase", 5),
        e("build an inverted staircase of 6 blocks", "inverted_staircase", constraints=[total(6)]),
        e(
            "Backwards stairs with 4 steps, every block a different colour.",
            "inverted_staircase",
            4,
            constraints=[all_different("color")],
        ),
        # pyramids
        e("build a pyramid of height 3", "pyramid", 3),
        e("Could you make me a pyramid 2 high out of red cubes?", "pyramid", 2, "red", "cube"),
        e("I want a pyramid whose base is 7 blocks wide.", "pyramid", constraints=[base_width(7)]),
        e("make a pyramid with a base of 5 blocks", "pyramid", constraints=[base_width(5)]),
        e("A pyramid of 9 blocks, please.", "pyramid", constraints=[total(9)]),
        e("pyramid, height 3, yellow on top", "pyramid", 3, constraints=[position("top", "yellow")]),
        e(
            "Build a pyramid of size 3 whose top block is green.",
            "pyramid",
            3,
            constraints=[position("top", "green")],
        ),
        e("Can you build a triangle of height 2, lego only?", "pyramid", 2, constraints=[only(shape="lego")]),
        e(
            "Please build a pyramid of height 3 with exactly 2 white blocks.",
            "pyramid",
            3,
            constraints=[count(ex, 2, "white")],
        ),
        e(
            "a pyramid 4 high, and I don't want any cyan blocks in it",
            "pyramid",
            4,
            constraints=[none_of("cyan")],
        ),
        # arch bridges
        e("build an arch bridge of height 3", "arch_bridge", 3),
        e("Could you build a bridge 2 high using purple blocks?", "arch_bridge", 2, "purple"),
        e("Make an arch of size 4.", "arch_bridge", 4),
        e(
            "i'd like a bridge of height 3 where the blocks alternate blue and yellow",
            "arch_bridge",
            3,
            constraints=[alternating("blue", "yellow")],
        ),
        e(
            "Build an archway of height 2 with exactly 2 red blocks and the rest white.",
            "arch_bridge",
            2,
            constraints=[count(ex, 2, "red"), rest("white", "red")],
        ),
        e("An arch bridge 3 high, all the same shape.", "arch_bridge", 3, constraints=[all_same("shape")]),
        e("bridge, height 4, green cubes", "arch_bridge", 4, "green", "cube"),
        # boundaries
        e("build a boundary of size 4", "boundary", 4),
        e("Can you make a square border of size 5 out of gray blocks?", "boundary", 5, "gray"),
        e("I need a fence of size 3 made of lego.", "boundary", 3, shape="lego"),
        e(
            "make a square frame of size 4 where no two neighbouring blocks share a colour",
            "boundary",
            4,
            constraints=[adj_differ("color")],
        ),
        e("A boundary of 12 blocks, please.", "boundary", constraints=[total(12)]),
        e(
            "Build a border of size 6 with exactly 4 orange blocks.",
            "boundary",
            6,
            constraints=[count(ex, 4, "orange")],
        ),
        e(
            "Could you put up an enclosure of size 4, alternating red and blue?",
            "boundary",
            4,
            constraints=[alternating("red", "blue")],
        ),
        e(
            "outline of size 5, starting with a white block, no dice",
            "boundary",
            5,
            constraints=[position("first", "white"), none_of(shape="dice")],
        ),
        e(
            "Make a perimeter of size 3. The magenta blocks should never touch the green blocks.",
            "boundary",
            3,
            constraints=[not_near("magenta", "green")],
        ),
        # crosses
        e("build an x of size 3", "x", 3),
        e("Could you make a cross of size 2 with red dice?", "x", 2, "red", "dice"),
        e(
            "I'd like an X shape of size 4, every block a different colour.",
            "x",
            4,
            constraints=[all_different("color")],
        ),
        e("make a big X of size 3 out of yellow blocks", "x", 3, "yellow"),
        e("An x of size 2 that ends with a blue block.", "x", 2, constraints=[position("last", "blue")]),
        e("Cross, size 3, only green and white blocks.", "x", 3, constraints=[rest("white", "green")]),
        e(
            "please build an x shape of size 4 where each yellow block touches a purple block",
            "x",
            4,
            constraints=[near("yellow", "purple")],
        ),
        # more styles, mixed
        e("tower 5 red", "tower", 5, "red"),
        e(
            "Good morning! I've got a bunch of blocks here. Could you stack six of them into a tower?",
            "tower",
            constraints=[total(6)],
        ),
        e(
            "Is it possible to build a row of length 4? Only blue blocks.",
            "row",
            4,
            constraints=[only("blue")],
        ),
        e("What I need is a staircase with 3 steps, made of cyan cubes.", "staircase", 3, "cyan", "cube"),
        e("Kindly construct a pyramid of height 2 using white lego.", "pyramid", 2, "white", "lego"),
        e(
            "ROW OF SIZE 6 ALTERNATING ORANGE AND PURPLE",
            "row",
            6,
            constraints=[alternating("orange", "purple")],
        ),
        e(
            "build me a column of size 5, all the blocks the same colour, thanks",
            "column",
            5,
            constraints=[all_same("color")],
        ),
        e(
            "I want a tower of height 4. Make sure the top block is green.",
            "tower",
            4,
            constraints=[position("top", "green")],
        ),
        e(
            "Could you make a row of size 5 in which the first block is red and the last block is red too?",
            "row",
            5,
            constraints=[position("first", "red"), position("last", "red")],
        ),
        e(
            "a tower of height 6 with exactly two yellow blocks and exactly two blue blocks",
            "tower",
            6,
            constraints=[count(ex, 2, "yellow"), count(ex, 2, "blue")],
        ),
        e(
            "make a row of size 6 where the red blocks are next to the blue blocks",
            "row",
            6,
            constraints=[near("red", "blue")],
        ),
        e("Build a boundary of size 4. No lego, please.", "boundary", 4, constraints=[none_of(shape="lego")]),
        e("stack 4 green lego bricks", "tower", color="green", shape="lego", constraints=[total(4)]),
        e(
            "Would it be possible to get a staircase with 4 steps where every block is a different shape?",
            "staircase",
            4,
            constraints=[all_different("shape")],
        ),
        e("Line up six dice in a row.", "row", shape="dice", constraints=[total(6)]),
        e(
            "please build a pyramid of height 3 with magenta on top",
            "pyramid",
            3,
            constraints=[position("top", "magenta")],
        ),
        # the thinner families once more, in other words
        e(
            "make a row of size 5 where every block matches the colour of the one to its left",
            "row",
            5,
            constraints=[neighbour("color", "left", True)],
        ),
        e(
            "row of length 6: each block must have a different shape from the block on its right",
            "row",
            6,
            constraints=[neighbour("shape", "right", False)],
        ),
        e(
            "Build a column of size 6 where no two adjacent blocks are the same colour.",
            "column",
            6,
            constraints=[adj_differ("color")],
        ),
        e(
            "I need a tower of height 5 in which neighbouring blocks never share a shape.",
            "tower",
            5,
            constraints=[adj_differ("shape")],
        ),
        e(
            "make a row of size 6 where every block to the left of a blue block is orange",
            "row",
            6,
            constraints=[implies("left", "blue", "orange")],
        ),
        e(
            "Build a row of size 5; whatever sits to the right of a green block must be yellow.",
            "row",
            5,
            constraints=[implies("right", "green", "yellow")],
        ),
        e(
            "Could you build a diagonal at 135 degrees of length 5 where every red block is next to a white block?",
            "diagonal_135",
            5,
            constraints=[near("red", "white")],
        ),
        e(
            "a square border of size 5 where each blue block is adjacent to a green one",
            "boundary",
            5,
            constraints=[near("blue", "green")],
        ),
        e("Build a pyramid of height 3, only red blocks.", "pyramid", 3, constraints=[only("red")]),
        e("tower of height 5, dice only", "tower", 5, constraints=[only(shape="dice")]),
        e("Make a row as long as the blue row.", "row", None, constraints=[same_size("row", "blue", None)]),
        e(
            "Please build a staircase as big as the existing staircase of yellow cubes.",
            "staircase",
            None,
            constraints=[same_size("staircase", "yellow", "cube")],
        ),
        e(
            "An inverted column of length 4, alternating cyan and red.",
            "inverted_column",
            4,
            constraints=[alternating("cyan", "red")],
        ),
        e(
            "build an inverted column of 5 green dice",
            "inverted_column",
            color="green",
            shape="dice",
            constraints=[total(5)],
        ),
        e("Could you make a pyramid with 16 blocks in total?", "pyramid", constraints=[total(16)]),
        e(
            "I need an arch bridge of height 3 that ends with a yellow block.",
            "arch_bridge",
            3,
            constraints=[position("last", "yellow")],
        ),
        e(
            "Make a column of size 5 with no cyan blocks and no lego.",
            "column",
            5,
            constraints=[none_of("cyan"), none_of(shape="lego")],
        ),
        e(
            "Build a tower of height 6 with exactly 3 red cubes.",
            "tower",
            6,
            constraints=[count(ex, 3, "red", "cube")],
        ),
    ]


# Everyday names for the template frames: (name, concept); _MAX caps the size a frame picks.
_NAMES: list[tuple[str, str]] = [
    ("tower", "tower"),
    ("stack", "tower"),
    ("row", "row"),
    ("column", "column"),
    ("reversed row", "inverted_row"),
    ("inverted column", "inverted_column"),
    ("diagonal at 45 degrees", "diagonal_45"),
    ("diagonal at 135 degrees", "diagonal_135"),
    ("diagonal at 225 degrees", "diagonal_225"),
    ("diagonal at 315 degrees", "diagonal_315"),
    ("staircase", "staircase"),
    ("inverted staircase", "inverted_staircase"),
    ("pyramid", "pyramid"),
    ("arch bridge", "arch_bridge"),
    ("square border", "boundary"),
    ("cross", "x"),
]
_MAX = {"pyramid": 4, "arch_bridge": 4, "boundary": 6, "x": 4, "staircase": 5, "inverted_staircase": 5}
_COLS = ["red", "green", "blue", "yellow", "cyan", "magenta", "white", "orange", "purple", "gray"]
_SHAPES = [("cubes", "cube"), ("dice", "dice"), ("lego blocks", "lego")]


def _article(word: str) -> str:
    return "an" if word[0] in "aeiou" else "a"


def _templates() -> list[Json]:
    rng = random.Random(20261223)
    out: list[Json] = []

    def pick() -> tuple[str, str, int]:
        name, concept = rng.choice(_NAMES)
        size = rng.randint(2, _MAX.get(concept, 7))
        return name, concept, size

    def two_colours() -> tuple[str, str]:
        a, b = rng.sample(_COLS, 2)
        return a, b

    def add(
        text: str,
        concept: str,
        size: int | None,
        color: str | None = None,
        shape: str | None = None,
        constraints: list[Json] | None = None,
    ) -> None:
        out.append(entry(text, concept, size, color, shape, constraints, source="template"))

    for _ in range(9):  # frame 1: a polite ask with a size and a colour and shape
        name, concept, size = pick()
        c = rng.choice(_COLS)
        sw, s = rng.choice(_SHAPES)
        add(
            f"Would you mind building {_article(name)} {name} of size {size} from {c} {sw}?",
            concept,
            size,
            c,
            s,
        )
    for _ in range(9):  # frame 2: alternation after a colon
        name, concept, size = pick()
        a, b = two_colours()
        add(
            f"{name} of size {size}: {a}, {b}, {a}, {b} and so on",
            concept,
            size,
            constraints=[alternating(a, b)],
        )
    for _ in range(9):  # frame 3: a count, with "exactly"
        name, concept, size = pick()
        c = rng.choice(_COLS)
        n = rng.randint(1, 2)
        add(
            f"I need {_article(name)} {name} of size {size} containing exactly {n} {c} "
            f"block{'s' if n > 1 else ''}.",
            concept,
            size,
            constraints=[count("exactly", n, c)],
        )
    for _ in range(9):  # frame 4: first and last in build order
        name, concept, size = pick()
        a, b = two_colours()
        add(
            f"make {_article(name)} {name} of size {size}; the first block should be {a} and the last one {b}",
            concept,
            size,
            constraints=[position("first", a), position("last", b)],
        )
    for _ in range(9):  # frame 5: never next to
        name, concept, size = pick()
        a, b = two_colours()
        add(
            f"Please build {_article(name)} {name} of size {size} in which {a} blocks are never next to {b} blocks.",
            concept,
            size,
            constraints=[not_near(a, b)],
        )
    for _ in range(9):  # frame 6: every block a different colour, with a shape
        name, concept, size = pick()
        sw, s = rng.choice(_SHAPES)
        add(
            f"Can I get {_article(name)} {name} of size {size} made of {sw}, with no two blocks of the same colour?",
            concept,
            size,
            shape=s,
            constraints=[all_different("color")],
        )
    for _ in range(9):  # frame 7: the only-two-colours rest
        name, concept, size = pick()
        a, b = two_colours()
        add(
            f"Build {_article(name)} {name} of size {size} using nothing but {a} and {b} blocks.",
            concept,
            size,
            constraints=[rest(b, a)],
        )
    for _ in range(9):  # frame 8: exclusion of a colour, material said with "in"
        name, concept, size = pick()
        a, b = two_colours()
        add(
            f"{name} of size {size} in {a} - and no {b} blocks at all",
            concept,
            size,
            a,
            constraints=[none_of(b)],
        )
    for _ in range(9):  # frame 9: a total said as "using N blocks in all"
        concept, name, n = rng.choice(
            [
                ("tower", "tower", rng.randint(3, 9)),
                ("row", "row", rng.randint(3, 9)),
                ("staircase", "staircase", rng.choice([3, 6, 10, 15])),
                ("pyramid", "pyramid", rng.choice([4, 9, 16])),
                ("boundary", "square border", rng.choice([8, 12, 16])),
                ("column", "column", rng.randint(3, 9)),
            ]
        )
        c = rng.choice(_COLS)
        add(
            f"could you make {_article(name)} {name} using {n} {c} blocks in all",
            concept,
            None,
            c,
            constraints=[total(n)],
        )
    for _ in range(9):  # frame 10: all the same colour, said second
        name, concept, size = pick()
        add(
            f"Build {_article(name)} {name} of size {size}. Every block has to be the same colour.",
            concept,
            size,
            constraints=[all_same("color")],
        )
    for _ in range(9):  # frame 11: a pyramid or staircase by its base width
        concept, name, w = rng.choice(
            [
                ("pyramid", "pyramid", rng.choice([3, 5, 7])),
                ("staircase", "staircase", rng.randint(2, 6)),
                ("staircase", "set of stairs", rng.randint(2, 6)),
            ]
        )
        c = rng.choice(_COLS)
        add(
            f"I'd like {_article(name)} {name} in {c}, {w} blocks wide at the base",
            concept,
            None,
            c,
            constraints=[base_width(w)],
        )
    # drop template duplicates (seeded, so the same ones every time)
    seen: set[str] = set()
    kept: list[Json] = []
    for item in out:
        if str(item["text"]) not in seen:
            seen.add(str(item["text"]))
            kept.append(item)
    return kept


def heldout6_entries() -> list[Json]:
    """Every entry of the sixth held-out part: hand-written first, then the template set."""
    return _hand() + _templates()

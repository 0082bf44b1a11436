"""The development part of the paraphrase corpus: the template set the reader is tuned on, plus
hand-written instructions (the issue's examples among them)."""

from __future__ import annotations

import random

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

NUMBERS = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
COLOURS = ["red", "green", "blue", "yellow", "cyan", "magenta", "white", "orange", "purple", "gray"]
SHAPES = [("cubes", "cube"), ("dice", "dice"), ("lego", "lego"), ("blocks", None), ("lego blocks", "lego")]
NAMES = {
    "tower": ["tower", "tower", "pile"],
    "row": ["row", "row", "line"],
    "column": ["column"],
    "inverted_row": ["inverted row"],
    "inverted_column": ["inverted column"],
    "staircase": ["staircase", "stairs"],
    "inverted_staircase": ["inverted staircase"],
    "pyramid": ["pyramid"],
    "arch_bridge": ["arch bridge", "bridge"],
    "boundary": ["boundary"],
    "x": ["x", "x shape"],
    "diagonal_45": ["diagonal 45", "45 degree diagonal"],
    "diagonal_135": ["diagonal 135"],
    "diagonal_225": ["diagonal 225", "225 degree diagonal"],
    "diagonal_315": ["diagonal 315"],
}
POLITE = ["", "please ", "could you ", "can you please ", "I'd like you to ", "kindly "]


def _num(rng: random.Random, n: int) -> str:
    return NUMBERS[n] if n < len(NUMBERS) and rng.random() < 0.5 else str(n)


def _templates(rng: random.Random) -> list[Json]:
    out: list[Json] = []
    concepts = list(NAMES)
    for i in range(240):
        t = i % 16
        concept = concepts[(i * 7) % len(concepts)]
        name = rng.choice(NAMES[concept])
        art = "an" if name[0] in "aeiox" else "a"
        colour = rng.choice(COLOURS)
        other = rng.choice([c for c in COLOURS if c != colour])
        noun, shape = rng.choice(SHAPES)
        n = rng.randint(2, 5)
        k = rng.randint(1, n)
        pre = rng.choice(POLITE)
        q = "?" if pre.startswith(("could", "can")) else ""
        src = f"dev-template-{t}"
        if t == 0:
            text = f"{pre}build {art} {name} of size {_num(rng, n)} using {colour} {noun}{q}"
            out.append(entry(text, concept, n, colour, shape, source=src))
        elif t == 1:
            text = f"{pre}make {art} {name} {n} high made of {colour} {noun}{q}"
            out.append(entry(text, concept, n, colour, shape, source=src))
        elif t == 2:
            text = f"{pre}build {art} {n}-step {name} out of {colour} {noun}{q}"
            out.append(entry(text, concept, n, colour, shape, source=src))
        elif t == 3:
            text = f"{pre}construct {art} {name} with {_num(rng, n)} steps in {colour}{q}"
            out.append(entry(text, concept, n, colour, None, source=src))
        elif t == 4:
            text = f"build {art} {name} of size {n}. Use only {colour} {noun}."
            out.append(entry(text, concept, n, None, None, [only(colour, shape)], src))
        elif t == 5:
            text = f"{pre}build {art} {name} of size {n} where the bottom block is {colour}{q}"
            out.append(entry(text, concept, n, None, None, [position("bottom", colour)], src))
        elif t == 6:
            text = f"make {art} {name} of size {n} that starts with {art_of(colour)} {colour} block"
            out.append(entry(text, concept, n, None, None, [position("first", colour)], src))
        elif t == 7:
            text = f"build {art} {name} of size {n} that ends with {art_of(colour)} {colour} block"
            out.append(entry(text, concept, n, None, None, [position("last", colour)], src))
        elif t == 8:
            text = f"{pre}build {art} {name} of size {n} with all blocks the same colour{q}"
            out.append(entry(text, concept, n, None, None, [all_same()], src))
        elif t == 9:
            text = f"build {art} {name} of size {n}, every block a different colour"
            out.append(entry(text, concept, n, None, None, [all_different()], src))
        elif t == 10:
            text = f"build {art} {name} of size {n} with {colour} and {other} in turns"
            out.append(entry(text, concept, n, None, None, [alternating(colour, other)], src))
        elif t == 11:
            text = f"build {art} {name} of size {n}. {colour.capitalize()} blocks never touch."
            out.append(entry(text, concept, n, None, None, [not_near(colour, colour)], src))
        elif t == 12:
            text = (
                f"build {art} {name} of size {n} such that every {colour} block is next to "
                f"{art_of(other)} {other} one"
            )
            out.append(entry(text, concept, n, None, None, [near(colour, other)], src))
        elif t == 13:
            text = f"{pre}build {art} {name} of size {n} with exactly {_num(rng, k)} {colour} blocks{q}"
            out.append(entry(text, concept, n, None, None, [count("exactly", k, colour)], src))
        elif t == 14:
            text = f"build {art} {name} of size {n}, the top one {colour}"
            out.append(entry(text, concept, n, None, None, [position("top", colour)], src))
        else:
            text = f"build {art} {name} of size {n} in {colour}, {noun} only"
            out.append(entry(text, concept, n, colour, None, [only(None, shape)] if shape else [], src))
    return out


def art_of(word: str) -> str:
    """'a' or 'an' before a word."""
    return "an" if word[0] in "aeiou" else "a"


def _hand() -> list[Json]:
    e = entry
    return [
        e("pile up five yellow dice", "tower", None, "yellow", "dice", [total(5)]),
        e("line up 4 purple cubes", "row", None, "purple", "cube", [total(4)]),
        e("put three blocks on top of one another", "tower", None, None, None, [total(3)]),
        e("stack 4 red cubes", "tower", None, "red", "cube", [total(4)]),
        e("put five green blocks in a line", "row", None, "green", None, [total(5)]),
        e("build a tower 3 high", "tower", 3),
        e("make a 4-step staircase", "staircase", 4),
        e("build a staircase with 5 steps", "staircase", 5),
        e("build a row of 5 blocks in a line", "row", None, None, None, [total(5)]),
        e("build a pyramid whose base is 7 blocks wide", "pyramid", None, None, None, [base_width(7)]),
        e("build a staircase of 10 blocks", "staircase", None, None, None, [total(10)]),
        e("build a tower of size 3 made of red cubes", "tower", 3, "red", "cube"),
        e("build a tower of size 3 out of blue dice", "tower", 3, "blue", "dice"),
        e("build a tower of size 3 in green", "tower", 3, "green"),
        e("build a row of size 4, only orange ones", "row", 4, None, None, [only("orange")]),
        e("build a tower of size 5, lego only", "tower", 5, None, None, [only(None, "lego")]),
        e("Build a tower of size 4. Use only white blocks.", "tower", 4, None, None, [only("white")]),
        e("could you build a tower of size 3 using red cubes?", "tower", 3, "red", "cube"),
        e("build a tower of size 3 using red cubes please", "tower", 3, "red", "cube"),
        e("I'd like a tower of size 3 using red cubes", "tower", 3, "red", "cube"),
        e("build a nice tower of size 3 using red cubes", "tower", 3, "red", "cube"),
        e("build a big pyramid of size 3", "pyramid", 3),
        e("build a tower of size 4 all the same colour", "tower", 4, None, None, [all_same()]),
        e(
            "build a row of size 4 with every block a different colour",
            "row",
            4,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a row of two green and three red blocks",
            "row",
            None,
            None,
            None,
            [count("exactly", 2, "green"), count("exactly", 3, "red"), total(5)],
        ),
        e(
            "build a tower of size 6 with red and blue in turns",
            "tower",
            6,
            None,
            None,
            [alternating("red", "blue")],
        ),
        e(
            "build a row of size 5 where blue blocks never touch",
            "row",
            5,
            None,
            None,
            [not_near("blue", "blue")],
        ),
        e(
            "build a tower of size 4 where the bottom block is white",
            "tower",
            4,
            None,
            None,
            [position("bottom", "white")],
        ),
        e("build a tower of size 4 and the top one is red", "tower", 4, None, None, [position("top", "red")]),
        e(
            "build a row of size 4 that starts with a green block",
            "row",
            4,
            None,
            None,
            [position("first", "green")],
        ),
        e(
            "build a tower of size 3 where the middle block is yellow",
            "tower",
            3,
            None,
            None,
            [position("middle", "yellow")],
        ),
        e(
            "build a row of size 3 where every green block is next to a blue one",
            "row",
            3,
            None,
            None,
            [near("green", "blue")],
        ),
        e(
            "build a row of size 4 where the first block is red and the last block is green",
            "row",
            4,
            None,
            None,
            [position("first", "red"), position("last", "green")],
        ),
        e(
            "Construct a staircase of size 5 such that all blocks have the same color as the block to their left. "
            "No block should have the same color as the block on top of it.",
            "staircase",
            5,
            None,
            None,
            [neighbour("color", "left", True), neighbour("color", "top", False)],
        ),
        e(
            "Construct a tower of green die having the same height as the existing tower of white die.",
            "tower",
            None,
            "green",
            "dice",
            [same_size("tower", "white", "dice")],
        ),
        e(
            "Construct a tower of total 6 blocks using alternating blue and red blocks.",
            "tower",
            None,
            None,
            None,
            [total(6), alternating("blue", "red")],
        ),
        e(
            "make a tower of height 5 where no two neighbouring blocks have the same color",
            "tower",
            5,
            None,
            None,
            [adjacent_differ()],
        ),
        e(
            "build a row of size 4 such that every block on top of a red block is blue",
            "row",
            4,
            None,
            None,
            [implies("top", "red", "blue")],
        ),
        e(
            "build a row of size 3 where no red cube is next to a green cube",
            "row",
            3,
            None,
            None,
            [
                {
                    "kind": "not_near",
                    "args": {
                        "subject": {"color": "red", "shape": "cube"},
                        "others": [{"color": "green", "shape": "cube"}],
                    },
                }
            ],
        ),
        e("build a tower of size 4. Use no dice.", "tower", 4, None, None, [none_of(None, "dice")]),
        e(
            "Build a row of size 4 with exactly 1 green block and the rest yellow.",
            "row",
            4,
            None,
            None,
            [count("exactly", 1, "green"), rest("yellow", "green")],
        ),
        e(
            "build a row of size 5 where at least 2 blocks are red",
            "row",
            5,
            None,
            None,
            [count("at least", 2, "red")],
        ),
        e("build a tower with a total of 5 blocks", "tower", None, None, None, [total(5)]),
        e(
            "build a row as long as the row of red cubes using green blocks",
            "row",
            None,
            "green",
            None,
            [same_size("row", "red", "cube")],
        ),
        e("can you stack six cubes on top of each other?", "tower", None, None, "cube", [total(6)]),
        e("I'd like an x of size 3 with white dice, please", "x", 3, "white", "dice"),
        e(
            "build a boundary of size 4. The blocks should all be the same colour.",
            "boundary",
            4,
            None,
            None,
            [all_same()],
        ),
        e("build an arch bridge of size 2 made of lego", "arch_bridge", 2, None, "lego"),
        e(
            "build a pyramid of size 2 with three red and one blue block",
            "pyramid",
            2,
            None,
            None,
            [count("exactly", 3, "red"), count("exactly", 1, "blue")],
        ),
        e(
            "build a tower of size 5 that ends with a yellow block",
            "tower",
            5,
            None,
            None,
            [position("last", "yellow")],
        ),
        e("please stack up 3 green cubes for me", "tower", None, "green", "cube", [total(3)]),
        e("can you put 4 blue dice in a row?", "row", None, "blue", "dice", [total(4)]),
        e("make a line of six white cubes", "row", None, "white", "cube", [total(6)]),
        e("I want a staircase that is 4 steps high", "staircase", 4),
        e("build stairs with three steps using lego", "staircase", 3, None, "lego"),
        e("make a pyramid 3 levels high in red", "pyramid", 3, "red"),
        e("build a 5 block tall tower", "tower", 5),
        e("build a three level pyramid", "pyramid", 3),
        e("construct a tower, size 4, green cubes only", "tower", 4, None, None, [only("green", "cube")]),
        e("build a tower of size 3. make it all red.", "tower", 3, None, None, [only("red")]),
        e("build a tower of size 3. All blocks should be blue.", "tower", 3, None, None, [only("blue")]),
        e(
            "build a tower of size 4 with a red block at the bottom",
            "tower",
            4,
            None,
            None,
            [position("bottom", "red")],
        ),
        e(
            "build a tower of size 4 with a blue block on top",
            "tower",
            4,
            None,
            None,
            [position("top", "blue")],
        ),
        e(
            "build a row of size 5 beginning with a yellow block",
            "row",
            5,
            None,
            None,
            [position("first", "yellow")],
        ),
        e("build a row of size 5 ending in a red block", "row", 5, None, None, [position("last", "red")]),
        e(
            "build a tower of size 5 where the top block is orange and the bottom block is cyan",
            "tower",
            5,
            None,
            None,
            [position("top", "orange"), position("bottom", "cyan")],
        ),
        e("build a row of size 4 using blocks of the same colour", "row", 4, None, None, [all_same()]),
        e(
            "build a row of size 4 using blocks that all have different colours",
            "row",
            4,
            None,
            None,
            [all_different()],
        ),
        e("build a tower of size 3 made of one colour only", "tower", 3, None, None, [all_same()]),
        e(
            "build a row of size 5 with 2 red, 2 blue and 1 green block",
            "row",
            5,
            None,
            None,
            [count("exactly", 2, "red"), count("exactly", 2, "blue"), count("exactly", 1, "green")],
        ),
        e(
            "build a row of size 6 alternating red and blue",
            "row",
            6,
            None,
            None,
            [alternating("red", "blue")],
        ),
        e(
            "build a tower of size 4 in alternating colours",
            "tower",
            4,
            None,
            None,
            [{"kind": "alternating", "args": {"attribute": "color", "values": []}}],
        ),
        e(
            "build a row of size 5 where the red blocks do not touch each other",
            "row",
            5,
            None,
            None,
            [not_near("red", "red")],
        ),
        e(
            "build a row of size 5 where no red block touches a blue block",
            "row",
            5,
            None,
            None,
            [not_near("red", "blue")],
        ),
        e(
            "build a row of size 4 where every red block touches a green block",
            "row",
            4,
            None,
            None,
            [near("red", "green")],
        ),
        e("build a pyramid with a base of 5 blocks", "pyramid", None, None, None, [base_width(5)]),
        e("build a pyramid that is 7 blocks wide at the base", "pyramid", None, None, None, [base_width(7)]),
        e("build a staircase using exactly 10 blocks", "staircase", None, None, None, [total(10)]),
        e("Hi! Build an arch bridge of height 3, thanks.", "arch_bridge", 3),
        e("build a pretty red tower of size 3", "tower", 3, "red"),
        e("build a tall tower of 5 blocks", "tower", None, None, None, [total(5)]),
        e("build a row of size 3 without lego", "row", 3, None, None, [none_of(None, "lego")]),
        e(
            "build a tower of size 4 with no more than two blue blocks",
            "tower",
            4,
            None,
            None,
            [count("at most", 2, "blue")],
        ),
        e(
            "build a column of size 4 whose bottom block is red",
            "column",
            4,
            None,
            None,
            [position("bottom", "red")],
        ),
        e("create a row of size 4 out of cubes only", "row", 4, None, None, [only(None, "cube")]),
        e("build a tower of size 3; use red cubes only", "tower", 3, None, None, [only("red", "cube")]),
        e("build a tower of four red blocks", "tower", None, "red", None, [total(4)]),
        e("build a 4 high tower of blue cubes", "tower", 4, "blue", "cube"),
        e("make a tower that is five blocks high", "tower", 5),
        e("I would like a row of 3 green lego bricks, please.", "row", None, "green", "lego", [total(3)]),
        e("Could you make me a pyramid of height 2?", "pyramid", 2),
        e("Put 6 cubes in a line.", "row", None, None, "cube", [total(6)]),
        e("Build a row that is 4 long.", "row", 4),
        e(
            "build a tower of size 3 and make the top block green",
            "tower",
            3,
            None,
            None,
            [position("top", "green")],
        ),
        e("build a tower of size 4 with green on top", "tower", 4, None, None, [position("top", "green")]),
        e(
            "build a tower of size 4 with the first block red and the last one blue",
            "tower",
            4,
            None,
            None,
            [position("first", "red"), position("last", "blue")],
        ),
        e(
            "the bottom block should be red. build a tower of size 3.",
            "tower",
            3,
            None,
            None,
            [position("bottom", "red")],
        ),
        e("build a row of size 5 with all different colors", "row", 5, None, None, [all_different()]),
        e("build a row of size 5 with no repeated colours", "row", 5, None, None, [all_different()]),
        e(
            "build a row of size 4 with each block a different shape",
            "row",
            4,
            None,
            None,
            [all_different("shape")],
        ),
        e(
            "build a tower of size 3 where all blocks are the same shape",
            "tower",
            3,
            None,
            None,
            [all_same("shape")],
        ),
        e(
            "build a row of size 4 where the colours alternate between red and green",
            "row",
            4,
            None,
            None,
            [alternating("red", "green")],
        ),
        e(
            "build a tower of 6 blocks alternating between yellow and purple",
            "tower",
            None,
            None,
            None,
            [total(6), alternating("yellow", "purple")],
        ),
        e(
            "build a row of size 6 where green blocks are never next to each other",
            "row",
            6,
            None,
            None,
            [not_near("green", "green")],
        ),
        e(
            "build a row of size 5 where no two red blocks touch",
            "row",
            5,
            None,
            None,
            [not_near("red", "red")],
        ),
        e(
            "build a row of size 4 where each blue block has a red neighbour",
            "row",
            4,
            None,
            None,
            [near("blue", "red")],
        ),
        e(
            "build a row of size 5 where 2 blocks are orange",
            "row",
            5,
            None,
            None,
            [count("exactly", 2, "orange")],
        ),
        e("build a staircase of 6 red cubes", "staircase", None, "red", "cube", [total(6)]),
        e("build a pyramid with 16 blocks", "pyramid", None, None, None, [total(16)]),
        e("build a pyramid with a bottom layer 5 blocks wide", "pyramid", None, None, None, [base_width(5)]),
        e("stack five blocks on top of each other", "tower", None, None, None, [total(5)]),
        e("put four red cubes next to each other in a row", "row", None, "red", "cube", [total(4)]),
        e("make an x of size 2 out of orange cubes", "x", 2, "orange", "cube"),
        e("build a 315 degree diagonal of size 3", "diagonal_315", 3),
        e("build a bridge of size 2", "arch_bridge", 2),
        e(
            "build a tower of size 3 using red cubes. the middle one should be blue.",
            "tower",
            3,
            "red",
            "cube",
            [position("middle", "blue")],
        ),
        e("build a tower of size 3. Only use green blocks.", "tower", 3, None, None, [only("green")]),
        e(
            "build a row of size 3 using only red and blue blocks",
            "row",
            3,
            None,
            None,
            [rest("blue", "red")],
        ),
        e("build a tower with 4 levels out of red dice", "tower", 4, "red", "dice"),
        e("build a staircase that has 3 steps", "staircase", 3),
        e("build a tower of size 3, nice and tall", "tower", 3),
        e("build a size 4 tower using green lego", "tower", 4, "green", "lego"),
        e("please create a stack of 3 blue cubes", "tower", None, "blue", "cube", [total(3)]),
        e("Build me a row of size 3 where no block is green.", "row", 3, None, None, [none_of("green")]),
        e(
            "build a row of size 4 in which no two adjacent blocks share a colour",
            "row",
            4,
            None,
            None,
            [adjacent_differ()],
        ),
        e(
            "build a row of size 4 where adjacent blocks have different colours",
            "row",
            4,
            None,
            None,
            [adjacent_differ()],
        ),
        e(
            "build a tower of size 5 such that exactly 2 blocks are red and the others are blue",
            "tower",
            5,
            None,
            None,
            [count("exactly", 2, "red"), rest("blue", "red")],
        ),
        e(
            "build a row of size 5 where the first block is red and all other blocks are green",
            "row",
            5,
            None,
            None,
            [position("first", "red"), rest("green", "red")],
        ),
        e(
            "make a tower 4 blocks tall with a white block at the top",
            "tower",
            4,
            None,
            None,
            [position("top", "white")],
        ),
        e(
            "build a column of size 3 using yellow lego and make sure the last block is red",
            "column",
            3,
            "yellow",
            "lego",
            [position("last", "red")],
        ),
        e("arrange 5 cubes in a row", "row", None, None, "cube", [total(5)]),
        e("Build a tower. It should be 4 blocks high and made of cyan cubes.", "tower", 4, "cyan", "cube"),
        e("Build a tower. Size 3. Red cubes.", "tower", 3, "red", "cube"),
        e("I want a pyramid of size 3. Make it out of gray blocks.", "pyramid", 3, "gray"),
        e(
            "I need a row of five blocks with alternating colors",
            "row",
            None,
            None,
            None,
            [total(5), {"kind": "alternating", "args": {"attribute": "color", "values": []}}],
        ),
        e("build a staircase of size 3 with no blue blocks", "staircase", 3, None, None, [none_of("blue")]),
        e(
            "build a row of size 4 with at least two blue cubes",
            "row",
            4,
            None,
            None,
            [count("at least", 2, "blue", "cube")],
        ),
        e(
            "build a tower of size 3 with blocks of three different colours",
            "tower",
            3,
            None,
            None,
            [all_different()],
        ),
        e(
            "Build a row of size 6 where the blocks alternate between red, green and blue.",
            "row",
            6,
            None,
            None,
            [alternating("red", "green", "blue")],
        ),
    ]


def _unseen_frames() -> list[Json]:
    """Paraphrases in frames none of the parts had, written to test that the reader reads
    constraint clauses by their cue words rather than by whole-sentence frames."""
    e = entry
    return [
        e(
            "build a tower of size 4 and let each block be a different colour",
            "tower",
            4,
            None,
            None,
            [all_different()],
        ),
        e("make a row of size 3; no two blocks may share a colour", "row", 3, None, None, [all_different()]),
        e(
            "build a column of size 5, every block in its own colour",
            "column",
            5,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a staircase of size 3 and paint everything the same colour",
            "staircase",
            3,
            None,
            None,
            [all_same()],
        ),
        e("a pyramid of size 2, keep all the blocks one colour", "pyramid", 2, None, None, [all_same()]),
        e(
            "build a row of size 6 going blue, yellow, blue, yellow",
            "row",
            6,
            None,
            None,
            [alternating("blue", "yellow")],
        ),
        e(
            "make a tower of size 4 in a red then white pattern",
            "tower",
            4,
            None,
            None,
            [alternating("red", "white")],
        ),
        e(
            "build a boundary of size 3 that switches between green and orange",
            "boundary",
            3,
            None,
            None,
            [alternating("green", "orange")],
        ),
        e(
            "build a column of size 4 with colours that take turns between cyan and gray",
            "column",
            4,
            None,
            None,
            [alternating("cyan", "gray")],
        ),
        e(
            "build a tower of size 3 and make sure red blocks stay apart from blue blocks",
            "tower",
            3,
            None,
            None,
            [not_near("red", "blue")],
        ),
        e(
            "build a row of size 5; green blocks should never sit beside yellow blocks",
            "row",
            5,
            None,
            None,
            [not_near("green", "yellow")],
        ),
        e(
            "make an x of size 3 where purple blocks must not touch white ones",
            "x",
            3,
            None,
            None,
            [not_near("purple", "white")],
        ),
        e(
            "build a row of size 4, don't put orange next to cyan",
            "row",
            4,
            None,
            None,
            [not_near("orange", "cyan")],
        ),
        e(
            "build a row of size 5 where every red block sits next to a blue block",
            "row",
            5,
            None,
            None,
            [near("red", "blue")],
        ),
        e("build a tower of size 3. All blue please.", "tower", 3, None, None, [only("blue")]),
        e("make a staircase of size 2, entirely in magenta", "staircase", 2, None, None, [only("magenta")]),
        e("build a column of size 3 with nothing but white blocks", "column", 3, None, None, [only("white")]),
        e("build a row of size 4 and leave out the dice", "row", 4, None, None, [none_of(None, "dice")]),
        e("build a tower of size 5, avoid green blocks", "tower", 5, None, None, [none_of("green")]),
        e("build a pyramid of size 3 with zero red blocks", "pyramid", 3, None, None, [none_of("red")]),
        e(
            "make a row of size 5 that uses at most two orange blocks",
            "row",
            5,
            None,
            None,
            [count("at most", 2, "orange")],
        ),
        e(
            "build a tower of size 4, a maximum of 2 white blocks",
            "tower",
            4,
            None,
            None,
            [count("at most", 2, "white")],
        ),
        e(
            "build a column of size 5 including at least three cyan blocks",
            "column",
            5,
            None,
            None,
            [count("at least", 3, "cyan")],
        ),
        e(
            "build a boundary of size 3 and put in exactly two gray blocks",
            "boundary",
            3,
            None,
            None,
            [count("exactly", 2, "gray")],
        ),
        e(
            "build a tower of size 4 where the lowest block is yellow",
            "tower",
            4,
            None,
            None,
            [position("bottom", "yellow")],
        ),
        e("build a tower of size 3, red on the very top", "tower", 3, None, None, [position("top", "red")]),
        e(
            "build a row of size 5 that begins with a white block and finishes with a blue one",
            "row",
            5,
            None,
            None,
            [position("first", "white"), position("last", "blue")],
        ),
        e(
            "build a tower of size 5 and the block in the centre should be orange",
            "tower",
            5,
            None,
            None,
            [position("middle", "orange")],
        ),
        e(
            "build a row of size 3 whose first block is green",
            "row",
            3,
            None,
            None,
            [position("first", "green")],
        ),
        e("put up a tower that is four blocks high", "tower", 4),
        e("build a staircase that has 3 steps using red cubes", "staircase", 3, "red", "cube"),
        e("build a row of length 4 built out of purple dice", "row", 4, "purple", "dice"),
        # a second batch, measured before the reader was changed for it (35/40)
        e(
            "build a tower of size 4 where no block repeats a colour",
            "tower",
            4,
            None,
            None,
            [all_different()],
        ),
        e(
            "make a row of size 3 and give the blocks different colours",
            "row",
            3,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a column of size 4; the colours must all differ",
            "column",
            4,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a staircase of size 2, colour every block differently",
            "staircase",
            2,
            None,
            None,
            [all_different()],
        ),
        e("build a row of size 5 with matching colours throughout", "row", 5, None, None, [all_same()]),
        e("make a tower of size 3 that is all one colour", "tower", 3, None, None, [all_same()]),
        e(
            "build a pyramid of size 2 where the blocks share one colour",
            "pyramid",
            2,
            None,
            None,
            [all_same()],
        ),
        e(
            "build a row of size 4 colored green, purple, green, purple",
            "row",
            4,
            None,
            None,
            [alternating("green", "purple")],
        ),
        e(
            "make a tower of size 6 with red and white blocks taking turns",
            "tower",
            6,
            None,
            None,
            [alternating("red", "white")],
        ),
        e(
            "build a column of size 5 where the colours keep switching between blue and orange",
            "column",
            5,
            None,
            None,
            [alternating("blue", "orange")],
        ),
        e(
            "build a boundary of size 4 in a repeating yellow, cyan pattern",
            "boundary",
            4,
            None,
            None,
            [alternating("yellow", "cyan")],
        ),
        e(
            "build a row of size 4 but the red blocks can't be beside the green ones",
            "row",
            4,
            None,
            None,
            [not_near("red", "green")],
        ),
        e(
            "build a staircase of size 3, magenta blocks must stay away from white blocks",
            "staircase",
            3,
            None,
            None,
            [not_near("magenta", "white")],
        ),
        e(
            "make a tower of size 4 where blue never touches yellow",
            "tower",
            4,
            None,
            None,
            [not_near("blue", "yellow")],
        ),
        e(
            "build an x of size 3 where the gray blocks are kept apart from the orange ones",
            "x",
            3,
            None,
            None,
            [not_near("gray", "orange")],
        ),
        e(
            "build a row of size 5 and make every cyan block touch a red one",
            "row",
            5,
            None,
            None,
            [near("cyan", "red")],
        ),
        e("build a tower of size 3. Make it all purple.", "tower", 3, None, None, [only("purple")]),
        e("build a row of size 4 that is completely orange", "row", 4, None, None, [only("orange")]),
        e("build a column of size 2 using only cubes", "column", 2, None, None, [only(None, "cube")]),
        e(
            "build a staircase of size 3 and skip the lego",
            "staircase",
            3,
            None,
            None,
            [none_of(None, "lego")],
        ),
        e("build a row of size 4, no yellow at all", "row", 4, None, None, [none_of("yellow")]),
        e("make a tower of size 5 without using any red blocks", "tower", 5, None, None, [none_of("red")]),
        e(
            "build a tower of size 5 with two white blocks at most",
            "tower",
            5,
            None,
            None,
            [count("at most", 2, "white")],
        ),
        e(
            "build a row of size 6 having a minimum of 3 green blocks",
            "row",
            6,
            None,
            None,
            [count("at least", 3, "green")],
        ),
        e(
            "build a column of size 4 that includes exactly one blue block",
            "column",
            4,
            None,
            None,
            [count("exactly", 1, "blue")],
        ),
        e(
            "build a pyramid of size 3 and use no more than four cyan blocks",
            "pyramid",
            3,
            None,
            None,
            [count("at most", 4, "cyan")],
        ),
        e(
            "build a tower of size 4 with 2 or more red blocks",
            "tower",
            4,
            None,
            None,
            [count("at least", 2, "red")],
        ),
        e(
            "build a tower of size 4 and put a green block at the base",
            "tower",
            4,
            None,
            None,
            [position("bottom", "green")],
        ),
        e(
            "build a tower of size 3 topped with a white block",
            "tower",
            3,
            None,
            None,
            [position("top", "white")],
        ),
        e(
            "build a row of size 4 that opens with a red block",
            "row",
            4,
            None,
            None,
            [position("first", "red")],
        ),
        e("build a row of size 5, the final block blue", "row", 5, None, None, [position("last", "blue")]),
        e(
            "build a tower of size 5 and make the centre block purple",
            "tower",
            5,
            None,
            None,
            [position("middle", "purple")],
        ),
        e(
            "build a tower of size 3 whose top block is orange",
            "tower",
            3,
            None,
            None,
            [position("top", "orange")],
        ),
        e("build a row of size 3 with red at the start", "row", 3, None, None, [position("first", "red")]),
        e("build me a staircase 4 steps tall", "staircase", 4),
        e("construct a tower of height four with yellow dice", "tower", 4, "yellow", "dice"),
        e("a row of size 3 made entirely from gray lego", "row", 3, None, None, [only("gray", "lego")]),
        e(
            "build a tower of size 3 from red cubes and keep every block the same colour",
            "tower",
            3,
            "red",
            "cube",
            [all_same()],
        ),
        e(
            "build a row of size 4 where each block differs in colour from the others",
            "row",
            4,
            None,
            None,
            [all_different()],
        ),
        e(
            "build a row of size 6 where the blocks go blue then green then blue then green",
            "row",
            6,
            None,
            None,
            [alternating("blue", "green")],
        ),
    ]


def dev_entries() -> list[Json]:
    """Every development entry, templates first."""
    return _templates(random.Random(7)) + _hand() + _unseen_frames()

"""Paraphrase batches of the development part written in the reader's third pass (issue 29):
each batch in frames and names none of the parts had, scored *before* the reader was changed
for it (the figure is in the batch's docstring and in README.md), then added to the dev part."""

from __future__ import annotations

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
    kind,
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


def batch10() -> list[Json]:
    """Politeness and questions, everyday names of the concepts, typed the way people type.
    Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("Is it possible to make a staircase of size 4 out of blue cubes?", "staircase", 4, "blue", "cube"),
        e("would it be possible to build a pyramid of size 3 with green blocks", "pyramid", 3, "green"),
        e("can I get a tower of size 5 in red", "tower", 5, "red"),
        e("how about a row of size 6 using dice", "row", 6, None, "dice"),
        e("I need a square frame of size 4 made of purple lego", "boundary", 4, "purple", "lego"),
        e("make me an outline of size 5 with white cubes", "boundary", 5, "white", "cube"),
        e("build a reversed line of size 3 in orange", "inverted_row", 3, "orange"),
        e("backwards column of size 4, yellow blocks", "inverted_column", 4, "yellow"),
        e("an upside down staircase of size 3 please", "inverted_staircase", 3),
        e("build some steps of size 4 using gray cubes", "staircase", 4, "gray", "cube"),
        e("Build a flight of stairs of size 3.", "staircase", 3),
        e("put up an archway of size 4 with cyan dice", "arch_bridge", 4, "cyan", "dice"),
        e("build a pillar of size 6 from magenta cubes", "tower", 6, "magenta", "cube"),
        e("construct a triangle of size 3 out of lego", "pyramid", 3, None, "lego"),
        e(
            "create a cross of size 3 where every block is a different colour",
            "x",
            3,
            constraints=[all_different()],
        ),
        e("build an X-shaped structure of size 2 using red cubes", "x", 2, "red", "cube"),
        e("go ahead and build a 135 degree diagonal line of size 4", "diagonal_135", 4),
        e("build a diagonal at 315 degrees of size 3 with blue lego", "diagonal_315", 3, "blue", "lego"),
        e("tower, size 4, green cubes, thanks", "tower", 4, "green", "cube"),
        e("TOWER OF SIZE 3 USING RED CUBES!!!", "tower", 3, "red", "cube"),
        e(
            "build a tower of size 4. make sure the bottom block is white.",
            "tower",
            4,
            constraints=[position("bottom", "white")],
        ),
        e(
            "build a row of size 5; the block in the middle has to be red",
            "row",
            5,
            constraints=[position("middle", "red")],
        ),
        e(
            "build a column of size 4 and don't let two blue blocks touch",
            "column",
            4,
            constraints=[not_near("blue", "blue")],
        ),
        e(
            "build a staircase of size 3 where no two touching blocks are the same colour",
            "staircase",
            3,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a pyramid of size 3 with every block the same colour",
            "pyramid",
            3,
            constraints=[all_same()],
        ),
        e("line up eleven green cubes", "row", None, "green", "cube", [total(11)]),
        e(
            "build a row of size 7 with no more than two yellow blocks",
            "row",
            7,
            constraints=[count("at most", 2, "yellow")],
        ),
        e(
            "build a boundary of size 4 using at least three red blocks",
            "boundary",
            4,
            constraints=[count("at least", 3, "red")],
        ),
        e(
            "build a tower of size 4 with red and blue blocks taking turns",
            "tower",
            4,
            constraints=[alternating("red", "blue")],
        ),
        e("in a tower of size 3, use only white cubes", "tower", 3, constraints=[only("white", "cube")]),
        e("using only green dice, build a row of size 4", "row", 4, constraints=[only("green", "dice")]),
        e(
            "Without any red blocks, build a staircase of size 3.",
            "staircase",
            3,
            constraints=[none_of("red")],
        ),
        e("I'd like a pyramid of size 4, all of it in blue", "pyramid", 4, constraints=[only("blue")]),
        e(
            "build a boundary of size 3 and keep every block the same shape",
            "boundary",
            3,
            constraints=[all_same("shape")],
        ),
        e(
            "make a tower of size 5 whose top block is orange",
            "tower",
            5,
            constraints=[position("top", "orange")],
        ),
        e(
            "build a row of size 4 that starts with a blue block and ends with a red one",
            "row",
            4,
            constraints=[position("first", "blue"), position("last", "red")],
        ),
        e(
            "build an inverted row of size 5 where the yellow blocks sit next to the green ones",
            "inverted_row",
            5,
            constraints=[near("yellow", "green")],
        ),
        e("please build me a tower of size three out of cubes, thank you!", "tower", 3, None, "cube"),
        e("hey, could u make a row of size 3 with red blocks", "row", 3, "red"),
        e("build a tower of size 4 wiht blue cubes", "tower", 4, "blue", "cube"),
        e("build teh pyramid of size 2 using red dice", "pyramid", 2, "red", "dice"),
        e("a twelve block tower of yellow cubes", "tower", None, "yellow", "cube", [total(12)]),
        e(
            "build a row of size 3 so that no two blocks have the same shape",
            "row",
            3,
            constraints=[all_different("shape")],
        ),
        e(
            "build a staircase of size 3 where none of the blocks share a colour",
            "staircase",
            3,
            constraints=[all_different()],
        ),
        e(
            "build a tower of size 3 where no colour appears twice",
            "tower",
            3,
            constraints=[all_different()],
        ),
        e("build an x of size 2, no lego", "x", 2, constraints=[none_of(None, "lego")]),
        e(
            "build a row of size 5 with exactly two cyan blocks and the rest white",
            "row",
            5,
            constraints=[count("exactly", 2, "cyan"), rest("white", "cyan")],
        ),
    ]


def batch11() -> list[Json]:
    """Constraints before the structure, two sentences, terse and chatty, number words up to
    twenty, sizes and totals said other ways. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("I need a pile of seven red dice", "tower", None, "red", "dice", [total(7)]),
        e("make me a line of fifteen blocks", "row", constraints=[total(15)]),
        e("stack twenty cubes", "tower", None, None, "cube", [total(20)]),
        e("How about a tower 6 blocks tall?", "tower", 6),
        e("A row, 8 long, all magenta.", "row", 8, constraints=[only("magenta")]),
        e("Red cubes only. Tower of size 4.", "tower", 4, constraints=[only("red", "cube")]),
        e("No green blocks please. Build a pyramid of size 3.", "pyramid", 3, constraints=[none_of("green")]),
        e("Use blue lego for a staircase of size 5", "staircase", 5, "blue", "lego"),
        e(
            "i want a boundary of size 6, every block a different colour",
            "boundary",
            6,
            constraints=[all_different()],
        ),
        e("could you stack up nine yellow blocks for me?", "tower", None, "yellow", None, [total(9)]),
        e(
            "build an arch of size 3 where none of the blocks are red",
            "arch_bridge",
            3,
            constraints=[none_of("red")],
        ),
        e("make a tower of size 4 but don't use any dice", "tower", 4, constraints=[none_of(None, "dice")]),
        e(
            "build a row of size 6 where any two neighbouring blocks differ in colour",
            "row",
            6,
            constraints=[adjacent_differ()],
        ),
        e("build a pyramid of size 3 where every block is green", "pyramid", 3, constraints=[only("green")]),
        e(
            "build a row of size 4 that begins with a yellow cube",
            "row",
            4,
            constraints=[position("first", "yellow", "cube")],
        ),
        e(
            "build an inverted column of size 3 finishing with a white block",
            "inverted_column",
            3,
            constraints=[position("last", "white")],
        ),
        e("build a tower of size 3: top block purple", "tower", 3, constraints=[position("top", "purple")]),
        e(
            "build a row of size 5 \u2014 middle one green",
            "row",
            5,
            constraints=[position("middle", "green")],
        ),
        e(
            "boundary of size 4, 2 red blocks, rest blue",
            "boundary",
            4,
            constraints=[count("exactly", 2, "red"), rest("blue", "red")],
        ),
        e(
            "tower of size 6 alternating green and white",
            "tower",
            6,
            constraints=[alternating("green", "white")],
        ),
        e(
            "a row of size 6 going red white red white",
            "row",
            6,
            constraints=[alternating("red", "white")],
        ),
        e(
            "build a column of size 4 with orange and cyan alternating",
            "column",
            4,
            constraints=[alternating("orange", "cyan")],
        ),
        e(
            "build a tower of size 4 where every block is a different shape",
            "tower",
            4,
            constraints=[all_different("shape")],
        ),
        e(
            "build a pyramid of size 3 with all blocks of one shape",
            "pyramid",
            3,
            constraints=[all_same("shape")],
        ),
        e(
            "build a staircase of size 3 where the red blocks aren't next to the blue blocks",
            "staircase",
            3,
            constraints=[not_near("red", "blue")],
        ),
        e(
            "build a row of size 6 keeping the yellow blocks apart",
            "row",
            6,
            constraints=[not_near("yellow", "yellow")],
        ),
        e(
            "build a tower of size 5 with at most one red block",
            "tower",
            5,
            constraints=[count("at most", 1, "red")],
        ),
        e(
            "build a row of size 8 with between two and four green blocks",
            "row",
            8,
            constraints=[count("at least", 2, "green"), count("at most", 4, "green")],
        ),
        e(
            "build a boundary of size 5 containing exactly four purple blocks",
            "boundary",
            5,
            constraints=[count("exactly", 4, "purple")],
        ),
        e("Build me a staircase whose base is 4 blocks wide.", "staircase", constraints=[base_width(4)]),
        e("build me a pyramid with a base of 7 blocks", "pyramid", constraints=[base_width(7)]),
        e("build a staircase out of 10 blocks", "staircase", constraints=[total(10)]),
        e(
            "please build a reversed staircase of size 4 with yellow dice",
            "inverted_staircase",
            4,
            "yellow",
            "dice",
        ),
        e("put together a backwards row of size 3 using cyan cubes", "inverted_row", 3, "cyan", "cube"),
        e("build a square of size 4 with gray lego", "boundary", 4, "gray", "lego"),
        e("make a cross shape of size 3 from red blocks", "x", 3, "red"),
        e("build a 45\u00b0 diagonal of size 5 with blue cubes", "diagonal_45", 5, "blue", "cube"),
        e("build a diagonal line of size 4 at 225 degrees", "diagonal_225", 4),
        e("Build A Tower Of Size 3 Using Green Cubes Please.", "tower", 3, "green", "cube"),
        e("build a tower of size 4 . use red cubes", "tower", 4, "red", "cube"),
        e(
            "build a pyramid of size 2 and make every block yellow",
            "pyramid",
            2,
            constraints=[only("yellow")],
        ),
        e(
            "build a row of size 3 and no two blocks should be the same colour",
            "row",
            3,
            constraints=[all_different()],
        ),
        e(
            "build a row of size 4 where each green block touches a blue block",
            "row",
            4,
            constraints=[near("green", "blue")],
        ),
        e("so, um, build a tower of size 2 with white cubes?", "tower", 2, "white", "cube"),
        e("I would love a pyramid of size 4 in orange", "pyramid", 4, "orange"),
    ]


def batch12() -> list[Json]:
    """One sentence frame after another, as a template writer blind to the reader might write
    them, each with another name of a concept. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e(
            "Could you arrange a stack of size 4 using only cyan pieces?",
            "tower",
            4,
            constraints=[only("cyan")],
        ),
        e(
            "Border of size 4 please, with every red block touching at least one white block",
            "boundary",
            4,
            constraints=[near("red", "white")],
        ),
        e(
            "build a reversed column of size 5 in which the blue and yellow blocks are never adjacent",
            "inverted_column",
            5,
            constraints=[not_near("blue", "yellow")],
        ),
        e(
            "make a set of stairs of size 3 with no more than two green cubes",
            "staircase",
            3,
            constraints=[count("at most", 2, "green", "cube")],
        ),
        e(
            "Build a bridge of size 3. Every block must be orange.",
            "arch_bridge",
            3,
            constraints=[only("orange")],
        ),
        e(
            "build a line of size 6 where exactly three of the blocks are purple",
            "row",
            6,
            constraints=[count("exactly", 3, "purple")],
        ),
        e(
            "I want a pillar of size 5 whose blocks alternate between gray and cyan",
            "tower",
            5,
            constraints=[alternating("gray", "cyan")],
        ),
        e(
            "create a cross of size 3 and keep all magenta blocks away from green blocks",
            "x",
            3,
            constraints=[not_near("magenta", "green")],
        ),
        e(
            "Build a 315 degree diagonal of size 4; its last block must be white",
            "diagonal_315",
            4,
            constraints=[position("last", "white")],
        ),
        e(
            "build a reversed row of size 4, the first block yellow",
            "inverted_row",
            4,
            constraints=[position("first", "yellow")],
        ),
        e(
            "construct a pile of size 4 with the red block at the very top",
            "tower",
            4,
            constraints=[position("top", "red")],
        ),
        e(
            "build a pyramid of size 3 where the colours are all different",
            "pyramid",
            3,
            constraints=[all_different()],
        ),
        e(
            "make a column of size 3 using blocks that are all the same colour",
            "column",
            3,
            constraints=[all_same()],
        ),
        e(
            "build a frame of size 4 and don't put any blue blocks in it",
            "boundary",
            4,
            constraints=[none_of("blue")],
        ),
        e(
            "build an inverted staircase of size 3 where neighbouring blocks never share a colour",
            "inverted_staircase",
            3,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a row of size 6 with fewer than three white blocks",
            "row",
            6,
            constraints=[count("at most", 2, "white")],
        ),
        e(
            "build a staircase of size 4 that has more than two red blocks",
            "staircase",
            4,
            constraints=[count("at least", 3, "red")],
        ),
        e(
            "build a diagonal at 135 degrees of size 3 in which each block is a different shape",
            "diagonal_135",
            3,
            constraints=[all_different("shape")],
        ),
        e(
            "build a tower of size 4 where every block is the same colour as the block beneath it",
            "tower",
            4,
            constraints=[neighbour("color", "below", True)],
        ),
        e(
            "build a line of size 5 where no block is the same colour as the one to its left",
            "row",
            5,
            constraints=[neighbour("color", "left", False)],
        ),
        e(
            "build a staircase of size 3 such that any block above a blue block is red",
            "staircase",
            3,
            constraints=[implies("top", "blue", "red")],
        ),
        e("build an archway out of 12 orange cubes", "arch_bridge", None, "orange", "cube", [total(12)]),
        e("build a frame with 12 blocks in total", "boundary", constraints=[total(12)]),
        e("build a column that is 7 blocks long", "column", 7),
        e("build a pyramid that uses exactly 9 blocks", "pyramid", constraints=[total(9)]),
        e("build a triangle whose bottom row has 5 blocks", "pyramid", constraints=[base_width(5)]),
        e(
            "build a tower of height 4 in green and white, alternating",
            "tower",
            4,
            constraints=[alternating("green", "white")],
        ),
        e(
            "build a row of size 5 with the middle block in yellow",
            "row",
            5,
            constraints=[position("middle", "yellow")],
        ),
        e(
            "make a line of size 4, with red at both ends",
            "row",
            4,
            constraints=[position("first", "red"), position("last", "red")],
        ),
        e("build a stack of size 3 but with no lego", "tower", 3, constraints=[none_of(None, "lego")]),
        e("build a bridge of size 2, none of them purple", "arch_bridge", 2, constraints=[none_of("purple")]),
        e("build an outline of size 3 having only dice", "boundary", 3, constraints=[only(None, "dice")]),
        e(
            "build a row of size 5 where 2 blocks are green and the others are blue",
            "row",
            5,
            constraints=[count("exactly", 2, "green"), rest("blue", "green")],
        ),
        e(
            "Build a tower of size 3 with a white block on the bottom and a purple one on top",
            "tower",
            3,
            constraints=[position("bottom", "white"), position("top", "purple")],
        ),
        e(
            "build a staircase of size 3, and the top block has to be cyan",
            "staircase",
            3,
            constraints=[position("top", "cyan")],
        ),
        e(
            "build a boundary of size 4 where there are exactly 4 magenta blocks",
            "boundary",
            4,
            constraints=[count("exactly", 4, "magenta")],
        ),
        e(
            "build a diagonal of size 3 at 45 degrees where the blue cubes do not touch each other",
            "diagonal_45",
            3,
            constraints=[
                {
                    "kind": "not_near",
                    "args": {"subject": kind("blue", "cube"), "others": [kind("blue", "cube")]},
                }
            ],
        ),
        e(
            "build a square border of size 3 with two red blocks and the rest green",
            "boundary",
            3,
            constraints=[count("exactly", 2, "red"), rest("green", "red")],
        ),
    ]


def batch13() -> list[Json]:
    """Number words up to twenty, quantifiers, places said other ways, the structure as the
    subject ("the tower must be ..."), second sentences with "it". Before the reader was changed
    for it: see README.md."""
    e = entry
    return [
        e("build a tower of fourteen blocks", "tower", constraints=[total(14)]),
        e("a row of size twelve in cyan", "row", 12, "cyan"),
        e("make a column of size eleven from white cubes", "column", 11, "white", "cube"),
        e(
            "build a row of size 5 where the first and last blocks are red",
            "row",
            5,
            constraints=[position("first", "red"), position("last", "red")],
        ),
        e(
            "build a tower of size 4 where the topmost block is blue",
            "tower",
            4,
            constraints=[position("top", "blue")],
        ),
        e(
            "build a pyramid of size 3 with the one at the bottom in green",
            "pyramid",
            3,
            constraints=[position("bottom", "green")],
        ),
        e(
            "build a tower of size 3 with the block at the top white",
            "tower",
            3,
            constraints=[position("top", "white")],
        ),
        e("a red tower of size 3", "tower", 3, "red"),
        e("a 5 high tower of blue dice", "tower", 5, "blue", "dice"),
        e("a tower five tall", "tower", 5),
        e("build a staircase 3 steps high out of orange lego", "staircase", 3, "orange", "lego"),
        e(
            "build a pyramid of size 3 where exactly one block is red",
            "pyramid",
            3,
            constraints=[count("exactly", 1, "red")],
        ),
        e(
            "build a row of size 4 where none of the cubes are blue",
            "row",
            4,
            constraints=[none_of("blue", "cube")],
        ),
        e(
            "a row of size 5, no two adjacent blocks the same colour",
            "row",
            5,
            constraints=[adjacent_differ()],
        ),
        e("a row of size 5 where colours don't repeat", "row", 5, constraints=[all_different()]),
        e("Make a column of size 3 and paint every block green", "column", 3, constraints=[only("green")]),
        e("build a pyramid of size 3 with only one colour", "pyramid", 3, constraints=[all_same()]),
        e("Build a tower of size 4, red on the bottom", "tower", 4, constraints=[position("bottom", "red")]),
        e(
            "Build a tower of size 3 - cubes only, no dice",
            "tower",
            3,
            constraints=[only(None, "cube"), none_of(None, "dice")],
        ),
        e(
            "build a row of size 6 with 3 red and 3 blue blocks",
            "row",
            6,
            constraints=[count("exactly", 3, "red"), count("exactly", 3, "blue")],
        ),
        e(
            "stack 5 blocks: 2 green, 3 yellow",
            "tower",
            constraints=[total(5), count("exactly", 2, "green"), count("exactly", 3, "yellow")],
        ),
        e("I'd like the tower of size 3 to be all green", "tower", 3, constraints=[only("green")]),
        e("tower size 3 red", "tower", 3, "red"),
        e("Please, build a row (size 4) with blue cubes.", "row", 4, "blue", "cube"),
        e(
            "build a row of size 4 using red, green and blue blocks only",
            "row",
            4,
            constraints=[rest("blue", "red", "green")],
        ),
        e("the tower must be of size 4 and made of white dice", "tower", 4, "white", "dice"),
        e("what I want is a staircase of size 3 in purple", "staircase", 3, "purple"),
        e("We need a tower of size 3. It should be made of blue cubes.", "tower", 3, "blue", "cube"),
        e(
            "Build a row of size 4. It has to start with a white block.",
            "row",
            4,
            constraints=[position("first", "white")],
        ),
        e(
            "Build a tower of size 5. Make the top one red and the bottom one blue.",
            "tower",
            5,
            constraints=[position("top", "red"), position("bottom", "blue")],
        ),
        e(
            "build a boundary of size 4 in which every block differs in colour from its neighbours",
            "boundary",
            4,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a tower of size 6 whose colours go blue, yellow, blue, yellow",
            "tower",
            6,
            constraints=[alternating("blue", "yellow")],
        ),
        e(
            "build an x of size 3 where the white blocks are kept apart from the red ones",
            "x",
            3,
            constraints=[not_near("white", "red")],
        ),
        e(
            "build a staircase of size 4 with at least 1 cyan block and at most 3 gray blocks",
            "staircase",
            4,
            constraints=[count("at least", 1, "cyan"), count("at most", 3, "gray")],
        ),
        e("give me a staircase built out of six cubes", "staircase", None, None, "cube", [total(6)]),
        e("I'd like to see a bridge of size 4 in purple dice", "arch_bridge", 4, "purple", "dice"),
        e("build a row of nineteen blocks", "row", constraints=[total(19)]),
        e("build a tower of size 2 with every block a cube", "tower", 2, constraints=[only(None, "cube")]),
        e(
            "make a 225 degree diagonal of size 3 with no block the same colour as another",
            "diagonal_225",
            3,
            constraints=[all_different()],
        ),
    ]


def batch14() -> list[Json]:
    """Sizes said before the name, neighbour and alternation said other ways, exclusions, tops,
    counts of two kinds, references to the scene. Before the reader was changed for it: see README.md.
    Three more were written and dropped after scoring, their expected reading being none the
    constraint language has: "every other block is white" (an alternation of one colour), "exactly
    half of the blocks are red" (a count derived from the size) and "the second block is red"
    (no place "second"); the last is refused, naming "second"."""
    e = entry
    return [
        e("build a size-4 tower of green cubes", "tower", 4, "green", "cube"),
        e("make a size 3 staircase with red blocks", "staircase", 3, "red"),
        e("build a height-3 tower in white", "tower", 3, "white"),
        e("a tower (size 3) of blue dice", "tower", 3, "blue", "dice"),
        e("build a tower sized 5 using purple lego", "tower", 5, "purple", "lego"),
        e("a pyramid, size: 2, cubes", "pyramid", 2, None, "cube"),
        e("build a 4-block-long row of yellow blocks", "row", 4, "yellow"),
        e(
            "build a column of size 4 in alternating colours of red and blue",
            "column",
            4,
            constraints=[alternating("red", "blue")],
        ),
        e(
            "build a tower of size 4, red and blue, one after the other",
            "tower",
            4,
            constraints=[alternating("red", "blue")],
        ),
        e(
            "build a row of size 6 such that the colours red and yellow alternate",
            "row",
            6,
            constraints=[alternating("red", "yellow")],
        ),
        e(
            "build a boundary of size 4 where no block touches another block of the same colour",
            "boundary",
            4,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a staircase of size 3 where blocks of the same colour never touch",
            "staircase",
            3,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a row of size 5 such that each red block has a blue neighbour",
            "row",
            5,
            constraints=[near("red", "blue")],
        ),
        e(
            "build a pyramid of size 3 which contains no purple blocks at all",
            "pyramid",
            3,
            constraints=[none_of("purple")],
        ),
        e(
            "build a tower of size 3 that excludes red cubes",
            "tower",
            3,
            constraints=[none_of("red", "cube")],
        ),
        e(
            "build a tower of size 4 that has a yellow top",
            "tower",
            4,
            constraints=[position("top", "yellow")],
        ),
        e(
            "build a tower of size 3 topped with a red block",
            "tower",
            3,
            constraints=[position("top", "red")],
        ),
        e(
            "build an inverted row of size 4 whose final block is orange",
            "inverted_row",
            4,
            constraints=[position("last", "orange")],
        ),
        e(
            "build a tower made from 3 red and 2 blue cubes",
            "tower",
            constraints=[count("exactly", 3, "red", "cube"), count("exactly", 2, "blue", "cube"), total(5)],
        ),
        e(
            "build a row of size 6 using two yellow blocks and four green blocks",
            "row",
            6,
            constraints=[count("exactly", 2, "yellow"), count("exactly", 4, "green")],
        ),
        e(
            "build a tower of white cubes as tall as the existing stack of red cubes",
            "tower",
            None,
            "white",
            "cube",
            [same_size("tower", "red", "cube")],
        ),
        e(
            "build a row of green dice the same length as the row of blue lego",
            "row",
            None,
            "green",
            "dice",
            [same_size("row", "blue", "lego")],
        ),
        e(
            "build an arch of size 3 in which all the cubes are the same colour",
            "arch_bridge",
            3,
            constraints=[all_same()],
        ),
        e(
            "build a row of size 3 where each block has a unique colour",
            "row",
            3,
            constraints=[all_different()],
        ),
        e(
            "build a staircase of size 3 with no more than one white block and no green blocks",
            "staircase",
            3,
            constraints=[count("at most", 1, "white"), none_of("green")],
        ),
        e(
            "build a boundary of size 3 where all blocks are either red or blue",
            "boundary",
            3,
            constraints=[rest("blue", "red")],
        ),
        e("Build an X of size 4! Make it orange!", "x", 4, constraints=[only("orange")]),
        e("I'm after a row of size 3 in gray cubes", "row", 3, "gray", "cube"),
        e("Build a tower of size 3... with lego.", "tower", 3, None, "lego"),
    ]


def batch15() -> list[Json]:
    """Sizes as levels and lengths, filters and exclusions said other ways, counts with their
    operator after the number, places with a colour alone. Before the reader was changed for it:
    see README.md."""
    e = entry
    return [
        e("a tower, four blocks high, in red", "tower", 4, "red"),
        e("build a staircase with 3 levels", "staircase", 3),
        e("build a pyramid 3 layers tall out of cubes", "pyramid", 3, None, "cube"),
        e("build a pyramid with 4 tiers", "pyramid", 4),
        e("build a pillar with a height of 4", "tower", 4),
        e("build a row with a length of five using dice", "row", 5, None, "dice"),
        e("build a row of red-coloured cubes of size 3", "row", 3, "red", "cube"),
        e("make a tower of size 3 out of lego bricks", "tower", 3, None, "lego"),
        e("build a column of size 3 with legos", "column", 3, None, "lego"),
        e("build a tower of size 4 in any colour", "tower", 4),
        e(
            "build a tower of size 3; the blocks can be any colour except red",
            "tower",
            3,
            constraints=[none_of("red")],
        ),
        e("build a row of size 4 with anything but blue", "row", 4, constraints=[none_of("blue")]),
        e("build a staircase of size 3, red ones only, please", "staircase", 3, constraints=[only("red")]),
        e("build a tower of size 3, just green", "tower", 3, constraints=[only("green")]),
        e("build a pyramid of size 2 with only the cubes", "pyramid", 2, constraints=[only(None, "cube")]),
        e(
            "build a row of size 4 with no cubes or dice",
            "row",
            4,
            constraints=[none_of(None, "cube"), none_of(None, "dice")],
        ),
        e(
            "build a tower of size 4 with neither red nor blue blocks",
            "tower",
            4,
            constraints=[none_of("red"), none_of("blue")],
        ),
        e(
            "build a row of size 5 where at least two of the blocks should be white",
            "row",
            5,
            constraints=[count("at least", 2, "white")],
        ),
        e(
            "build a boundary of size 3 with no fewer than 2 cyan cubes",
            "boundary",
            3,
            constraints=[count("at least", 2, "cyan", "cube")],
        ),
        e(
            "build a staircase of size 4 with a maximum of three green blocks",
            "staircase",
            4,
            constraints=[count("at most", 3, "green")],
        ),
        e(
            "build a pyramid of size 3 with 3 or more red blocks",
            "pyramid",
            3,
            constraints=[count("at least", 3, "red")],
        ),
        e(
            "build a row of size 6 with two or fewer blue blocks",
            "row",
            6,
            constraints=[count("at most", 2, "blue")],
        ),
        e(
            "build a tower of size 3 with exactly one purple cube",
            "tower",
            3,
            constraints=[count("exactly", 1, "purple", "cube")],
        ),
        e(
            "build a tower of size 4 with a single white block at the top",
            "tower",
            4,
            constraints=[position("top", "white")],
        ),
        e("build a tower of size 3 with white on top", "tower", 3, constraints=[position("top", "white")]),
        e(
            "build a tower of size 3, green at the bottom",
            "tower",
            3,
            constraints=[position("bottom", "green")],
        ),
        e(
            "build a row of size 4 starting from a blue block",
            "row",
            4,
            constraints=[position("first", "blue")],
        ),
        e("Build a row of size 3. Also, no red blocks.", "row", 3, constraints=[none_of("red")]),
        e(
            "Build a tower of size 4. And make it alternate red and yellow.",
            "tower",
            4,
            constraints=[alternating("red", "yellow")],
        ),
        e(
            "Build a bridge of size 3. The structure should be all white.",
            "arch_bridge",
            3,
            constraints=[only("white")],
        ),
        e(
            "make a pyramid of size 4 where each block is different in colour from the block next to it",
            "pyramid",
            4,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a row of size 5 where red blocks are never next to other red blocks",
            "row",
            5,
            constraints=[not_near("red", "red")],
        ),
        e(
            "build a column of size 4 where every block is a cube",
            "column",
            4,
            constraints=[only(None, "cube")],
        ),
        e(
            "build a row of size 3 that has no two blocks of the same shape",
            "row",
            3,
            constraints=[all_different("shape")],
        ),
    ]


def batch16() -> list[Json]:
    """Every constraint family said in words the earlier batches did not use: neighbours and
    implications, near, one colour / every colour, the rest, only, none, counts. Before the
    reader was changed for it: see README.md."""
    e = entry
    return [
        e("a tower three blocks tall using green lego", "tower", 3, "green", "lego"),
        e("a row six long of white cubes", "row", 6, "white", "cube"),
        e("build a staircase of four steps", "staircase", 4),
        e("build a pyramid whose base has 7 blocks", "pyramid", constraints=[base_width(7)]),
        e(
            "build a row of size 4 where each block matches the colour of the block to its right",
            "row",
            4,
            constraints=[neighbour("color", "right", True)],
        ),
        e(
            "build a tower of size 4 where the block on top of each red block must be blue",
            "tower",
            4,
            constraints=[implies("top", "red", "blue")],
        ),
        e(
            "build a staircase of size 3 where every block below a green block is white",
            "staircase",
            3,
            constraints=[implies("below", "green", "white")],
        ),
        e(
            "build a boundary of size 4 where every green block should have a blue block next to it",
            "boundary",
            4,
            constraints=[near("green", "blue")],
        ),
        e(
            "build a row of size 5 where each yellow block must be adjacent to a red one",
            "row",
            5,
            constraints=[near("yellow", "red")],
        ),
        e("build a tower of size 4 in a single colour", "tower", 4, constraints=[all_same()]),
        e("build a pyramid of size 3, one colour only", "pyramid", 3, constraints=[all_same()]),
        e("build an x of size 3, all one colour", "x", 3, constraints=[all_same()]),
        e("build a row of size 4 with matching colours", "row", 4, constraints=[all_same()]),
        e("build a column of size 3 that is uniformly coloured", "column", 3, constraints=[all_same()]),
        e(
            "build a staircase of size 3 with no colour used twice",
            "staircase",
            3,
            constraints=[all_different()],
        ),
        e("build a row of size 4, each a different colour", "row", 4, constraints=[all_different()]),
        e("build a tower of size 3 in all different colours", "tower", 3, constraints=[all_different()]),
        e(
            "build a row of size 5 with three red blocks and the remaining ones blue",
            "row",
            5,
            constraints=[count("exactly", 3, "red"), rest("blue", "red")],
        ),
        e(
            "build a tower of size 4 with one green block and the others in white",
            "tower",
            4,
            constraints=[count("exactly", 1, "green"), rest("white", "green")],
        ),
        e(
            "build a bridge of size 3 with nothing but red cubes",
            "arch_bridge",
            3,
            constraints=[only("red", "cube")],
        ),
        e("build a tower of size 3, exclusively blue", "tower", 3, constraints=[only("blue")]),
        e("build a row of size 4 made solely of lego", "row", 4, constraints=[only(None, "lego")]),
        e("build a pyramid of size 3 and avoid yellow", "pyramid", 3, constraints=[none_of("yellow")]),
        e(
            "build a staircase of size 3 but leave out the cubes",
            "staircase",
            3,
            constraints=[none_of(None, "cube")],
        ),
        e("build a tower of size 4, no purple whatsoever", "tower", 4, constraints=[none_of("purple")]),
        e(
            "build a row of size 4 with precisely 2 red blocks",
            "row",
            4,
            constraints=[count("exactly", 2, "red")],
        ),
        e(
            "build a boundary of size 3 including exactly 3 white blocks",
            "boundary",
            3,
            constraints=[count("exactly", 3, "white")],
        ),
        e(
            "build an inverted staircase of size 3 containing at most 1 green block",
            "inverted_staircase",
            3,
            constraints=[count("at most", 1, "green")],
        ),
        e(
            "build a tower of size 5 where no block is the same colour as the block under it",
            "tower",
            5,
            constraints=[neighbour("color", "below", False)],
        ),
        e(
            "build a row of size 4 where every block has a different colour from the block on its left",
            "row",
            4,
            constraints=[neighbour("color", "left", False)],
        ),
        e(
            "build a column of size 4 where the blue blocks and the red blocks are kept apart",
            "column",
            4,
            constraints=[not_near("blue", "red")],
        ),
        e(
            "build a boundary of size 4 where red is never beside green",
            "boundary",
            4,
            constraints=[not_near("red", "green")],
        ),
        e(
            "build a row of size 6 alternating between cubes and dice",
            "row",
            6,
            constraints=[
                {
                    "kind": "alternating",
                    "args": {"attribute": "shape", "values": [kind(None, "cube"), kind(None, "dice")]},
                }
            ],
        ),
        e(
            "build a tower of size 4 where the bottom block is a red cube and the top block is a blue die",
            "tower",
            4,
            constraints=[position("bottom", "red", "cube"), position("top", "blue", "dice")],
        ),
    ]


def batch17() -> list[Json]:
    """The structure as a subject or object ("it needs", "I want it to have"), two constraints at
    once, the filter first, lengths and heights. Before the reader was changed for it: see README.md.
    Three more were dropped: two before scoring ("the lowest two blocks are red", "the corners
    don't matter": no reading the language has), one after ("the colours blue, red and yellow, in
    that order": a sequence, which the language has only as first/middle/last)."""
    e = entry
    return [
        e("Using red cubes, make a tower of size 3", "tower", 3, "red", "cube"),
        e("With green dice, build a staircase of size 4.", "staircase", 4, "green", "dice"),
        e("build a row of length 3 out of purple lego", "row", 3, "purple", "lego"),
        e("build a tower of height 4 blocks", "tower", 4),
        e(
            "build a tower of size 4; it needs at least two white blocks",
            "tower",
            4,
            constraints=[count("at least", 2, "white")],
        ),
        e(
            "build a row of size 5. I want it to have exactly one red block.",
            "row",
            5,
            constraints=[count("exactly", 1, "red")],
        ),
        e(
            "build a pyramid of size 3, it must contain no blue blocks",
            "pyramid",
            3,
            constraints=[none_of("blue")],
        ),
        e(
            "build a boundary of size 4 and colour the blocks red and white alternately",
            "boundary",
            4,
            constraints=[alternating("red", "white")],
        ),
        e(
            "build a staircase of size 3 with only cubes, and no two blocks of the same colour",
            "staircase",
            3,
            constraints=[only(None, "cube"), all_different()],
        ),
        e(
            "build a tower of size 5 with a red block at the bottom and at most two green blocks",
            "tower",
            5,
            constraints=[position("bottom", "red"), count("at most", 2, "green")],
        ),
        e(
            "build a row of size 4 in which the first block is blue and every block is a cube",
            "row",
            4,
            constraints=[position("first", "blue"), only(None, "cube")],
        ),
        e(
            "make a column of size 4 without yellow blocks where the red blocks never touch",
            "column",
            4,
            constraints=[none_of("yellow"), not_near("red", "red")],
        ),
        e(
            "build a bridge of size 3 out of white cubes and keep the colours all the same",
            "arch_bridge",
            3,
            "white",
            "cube",
            [all_same()],
        ),
        e(
            "a reversed staircase of size 3, please, with a purple block at the top",
            "inverted_staircase",
            3,
            constraints=[position("top", "purple")],
        ),
        e("a 7-block row", "row", constraints=[total(7)]),
        e("a tower of 6", "tower", constraints=[total(6)]),
        e("build a stack that is five cubes high", "tower", 5, None, "cube"),
        e("build a line that is 8 blocks long using gray blocks", "row", 8, "gray"),
        e(
            "Build an X of size 2 where the middle block is white.",
            "x",
            2,
            constraints=[position("middle", "white")],
        ),
        e(
            "Make a 135 degree diagonal of size 5 with blue and green taking turns.",
            "diagonal_135",
            5,
            constraints=[alternating("blue", "green")],
        ),
        e(
            "construct a tower of size 3 where all blocks have different shapes",
            "tower",
            3,
            constraints=[all_different("shape")],
        ),
        e(
            "build an arch bridge of size 2 in which every block is either a cube or a die",
            "arch_bridge",
            2,
            constraints=[
                {"kind": "rest", "args": {"subject": kind(None, "dice"), "others": [kind(None, "cube")]}}
            ],
        ),
    ]


def batch18() -> list[Json]:
    """Everyday verbs with a number of blocks (arrange, lay out, use N blocks to make ...), and
    the materials said other ways. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("arrange 6 blocks into a staircase", "staircase", constraints=[total(6)]),
        e("use 9 blocks to make a pyramid", "pyramid", constraints=[total(9)]),
        e("form a pyramid from 4 red cubes", "pyramid", None, "red", "cube", [total(4)]),
        e("make a tower using 5 cubes", "tower", None, None, "cube", [total(5)]),
        e("lay out seven blue dice in a line", "row", None, "blue", "dice", [total(7)]),
        e("place four green blocks side by side", "row", None, "green", None, [total(4)]),
        e("stack three lego bricks on top of each other", "tower", None, None, "lego", [total(3)]),
        e("arrange five white cubes in a row", "row", None, "white", "cube", [total(5)]),
        e("put 3 orange blocks one on top of another", "tower", None, "orange", None, [total(3)]),
        e("pile eight cubes into a tower", "tower", None, None, "cube", [total(8)]),
        e("build a tower of size 3 from whatever blocks are around", "tower", 3),
        e("build a row of size 4 with any blocks you like", "row", 4),
        e("build a tower of size 3 using the yellow ones", "tower", 3, "yellow"),
        e("build a staircase of size 3 using the cubes", "staircase", 3, None, "cube"),
        e("build a pyramid of size 2 with green lego pieces", "pyramid", 2, "green", "lego"),
        e("make a row of size 3 out of dice, all blue", "row", 3, None, "dice", [only("blue")]),
        e("build a column of size 4 that uses only lego", "column", 4, constraints=[only(None, "lego")]),
        e("build a tower of size 3 and only use blue ones", "tower", 3, constraints=[only("blue")]),
        e("build a row of size 4 where the blocks are all dice", "row", 4, constraints=[only(None, "dice")]),
        e("build a tower of size 3 - no lego please", "tower", 3, constraints=[none_of(None, "lego")]),
        e(
            "Use only purple and orange blocks to build a row of size 4",
            "row",
            4,
            constraints=[rest("orange", "purple")],
        ),
        e(
            "build a boundary of size 3 entirely out of cyan cubes",
            "boundary",
            3,
            constraints=[only("cyan", "cube")],
        ),
        e("build a tower of size 2 in magenta lego", "tower", 2, "magenta", "lego"),
        e("build an arch of size 2 with cubes of any colour", "arch_bridge", 2, None, "cube"),
        e("Please stack up a dozen lego blocks", "tower", None, None, "lego", [total(12)]),
    ]


def batch19() -> list[Json]:
    """Each constraint family once more, in phrasings none of the batches before had. Before the
    reader was changed for it: see README.md."""
    e = entry
    return [
        e(
            "build a tower of size 4; the block at the very bottom should be red",
            "tower",
            4,
            constraints=[position("bottom", "red")],
        ),
        e(
            "build a tower of size 3 and put a yellow block at the top",
            "tower",
            3,
            constraints=[position("top", "yellow")],
        ),
        e(
            "build a tower of size 3. The tower's top block is green.",
            "tower",
            3,
            constraints=[position("top", "green")],
        ),
        e(
            "build a row of size 4 and have the first block be white",
            "row",
            4,
            constraints=[position("first", "white")],
        ),
        e(
            "build a row of size 4 and let the last block be orange",
            "row",
            4,
            constraints=[position("last", "orange")],
        ),
        e(
            "build a row of size 5; the block in the centre must be blue",
            "row",
            5,
            constraints=[position("middle", "blue")],
        ),
        e(
            "build a tower of size 3 and make the bottom one gray",
            "tower",
            3,
            constraints=[position("bottom", "gray")],
        ),
        e(
            "build a row of size 3 with a cyan cube as the first block",
            "row",
            3,
            constraints=[position("first", "cyan", "cube")],
        ),
        e(
            "build a column of size 4 ending on a purple block",
            "column",
            4,
            constraints=[position("last", "purple")],
        ),
        e(
            "build a row of size 6 switching between red and green",
            "row",
            6,
            constraints=[alternating("red", "green")],
        ),
        e(
            "build a tower of size 5 in a red-blue-red pattern",
            "tower",
            5,
            constraints=[alternating("red", "blue")],
        ),
        e(
            "build a row of size 4 with colours that alternate between yellow and purple",
            "row",
            4,
            constraints=[alternating("yellow", "purple")],
        ),
        e(
            "build a pyramid of size 3 where all the blocks share one colour",
            "pyramid",
            3,
            constraints=[all_same()],
        ),
        e(
            "build a staircase of size 3 keeping everything the same colour",
            "staircase",
            3,
            constraints=[all_same()],
        ),
        e("build a row of size 3 with identical colours", "row", 3, constraints=[all_same()]),
        e(
            "build a tower of size 3 with each block coloured differently",
            "tower",
            3,
            constraints=[all_different()],
        ),
        e(
            "build a row of size 4 where every colour is used at most once",
            "row",
            4,
            constraints=[all_different()],
        ),
        e(
            "build a boundary of size 3 where touching blocks always have different colours",
            "boundary",
            3,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a staircase of size 4 so that adjacent blocks are different colours",
            "staircase",
            4,
            constraints=[adjacent_differ()],
        ),
        e(
            "build a row of size 5 where the green blocks may not be next to any blue blocks",
            "row",
            5,
            constraints=[not_near("green", "blue")],
        ),
        e(
            "build a column of size 4 with no red block beside a yellow one",
            "column",
            4,
            constraints=[not_near("red", "yellow")],
        ),
        e(
            "build a boundary of size 4 separating the red blocks from the white ones",
            "boundary",
            4,
            constraints=[not_near("red", "white")],
        ),
        e(
            "build a row of size 5 with each blue block next to at least one red block",
            "row",
            5,
            constraints=[near("blue", "red")],
        ),
        e(
            "build a tower of size 4 having two white blocks",
            "tower",
            4,
            constraints=[count("exactly", 2, "white")],
        ),
        e(
            "build a row of size 4 with a pair of red blocks",
            "row",
            4,
            constraints=[count("exactly", 2, "red")],
        ),
        e("build a pyramid of size 3 free from red blocks", "pyramid", 3, constraints=[none_of("red")]),
        e(
            "build a tower of size 3 made only from gray cubes",
            "tower",
            3,
            constraints=[only("gray", "cube")],
        ),
        e("build a row of size 3 with all of the blocks being blue", "row", 3, constraints=[only("blue")]),
    ]


def batch20() -> list[Json]:
    """A second sentence that speaks of the structure ("The tower should be red.", "There must
    be ...", "Two of its blocks ..."), and colours listed before the name. Scored before the reader
    was changed for it (22 written; two dropped as having no reading the language has: "between
    white and black", no colour black; "red blocks are allowed only at the ends"): see README.md."""
    e = entry
    return [
        e("Build a tower of size 3. The tower should be red.", "tower", 3, "red"),
        e("Build a tower of size 3. The tower should be made of red cubes.", "tower", 3, "red", "cube"),
        e(
            "Build a row of size 4. Its blocks must all be different colours.",
            "row",
            4,
            constraints=[all_different()],
        ),
        e(
            "Build a row of size 4. Every block in it has to be a different colour.",
            "row",
            4,
            constraints=[all_different()],
        ),
        e(
            "Build a staircase of size 3. It should only contain blue blocks.",
            "staircase",
            3,
            constraints=[only("blue")],
        ),
        e(
            "Build a staircase of size 3. There should be no green blocks in it.",
            "staircase",
            3,
            constraints=[none_of("green")],
        ),
        e(
            "Build a pyramid of size 3. There must be exactly two red blocks.",
            "pyramid",
            3,
            constraints=[count("exactly", 2, "red")],
        ),
        e(
            "Build a pyramid of size 3. Two of its blocks must be red.",
            "pyramid",
            3,
            constraints=[count("exactly", 2, "red")],
        ),
        e(
            "Build a row of size 5. Make sure that red and blue alternate.",
            "row",
            5,
            constraints=[alternating("red", "blue")],
        ),
        e(
            "Build a row of size 4. The first block has to be green and the last one yellow.",
            "row",
            4,
            constraints=[position("first", "green"), position("last", "yellow")],
        ),
        e(
            "I'd like a row of size 4. Please make the middle block orange.",
            "row",
            4,
            constraints=[position("middle", "orange")],
        ),
        e("Build a tower of size 3 whose blocks are all red.", "tower", 3, constraints=[only("red")]),
        e("Build a tower of size 3 whose every block is red.", "tower", 3, constraints=[only("red")]),
        e(
            "build a red, white and blue tower of size 3",
            "tower",
            3,
            constraints=[rest("blue", "red", "white")],
        ),
        e(
            "build a tower of size 3 with red, white and blue blocks",
            "tower",
            3,
            constraints=[rest("blue", "red", "white")],
        ),
        e("build a red and white tower of size 4", "tower", 4, constraints=[rest("white", "red")]),
        e(
            "Build a pyramid of size 3. No block may be yellow.",
            "pyramid",
            3,
            constraints=[none_of("yellow")],
        ),
        e("Build a pyramid of size 3. Yellow is not allowed.", "pyramid", 3, constraints=[none_of("yellow")]),
        e("Build a pyramid of size 3. Don't use yellow.", "pyramid", 3, constraints=[none_of("yellow")]),
        e("Build a row of size 4 but not with dice.", "row", 4, constraints=[none_of(None, "dice")]),
    ]


def batch21() -> list[Json]:
    """Template-style frames once more, with the names of the table no batch had used, and the
    constraint before or after. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("Would you be able to build a perimeter of size 4 in white?", "boundary", 4, "white"),
        e(
            "make a fence of size 3, every block a different colour",
            "boundary",
            3,
            constraints=[all_different()],
        ),
        e("an enclosure of size 5 made of gray cubes, please", "boundary", 5, "gray", "cube"),
        e(
            "I'd love a hollow square of size 4 with no red blocks",
            "boundary",
            4,
            constraints=[none_of("red")],
        ),
        e("build a ring of size 3 from orange dice", "boundary", 3, "orange", "dice"),
        e("can you do a stairway of size 4 in purple?", "staircase", 4, "purple"),
        e("please put together a set of steps of size 3 using lego", "staircase", 3, None, "lego"),
        e(
            "build a flipped staircase of size 3 whose top block is green",
            "inverted_staircase",
            3,
            constraints=[position("top", "green")],
        ),
        e(
            "mirrored row of size 5 please, alternating cyan and white",
            "inverted_row",
            5,
            constraints=[alternating("cyan", "white")],
        ),
        e("build an opposite column of size 3 with blue cubes", "inverted_column", 3, "blue", "cube"),
        e(
            "build a diagonal at an angle of 45 degrees of size 3 with at most one red block",
            "diagonal_45",
            3,
            constraints=[count("at most", 1, "red")],
        ),
        e("a 45-degree diagonal line of size 4 made of white lego", "diagonal_45", 4, "white", "lego"),
        e(
            "build a stair case of size 3 with yellow cubes only",
            "staircase",
            3,
            constraints=[only("yellow", "cube")],
        ),
        e("make an x shape of size 2 out of green blocks", "x", 2, "green"),
        e(
            "build a heap of size 4 where the red cubes never touch each other",
            "tower",
            4,
            constraints=[
                {
                    "kind": "not_near",
                    "args": {"subject": kind("red", "cube"), "others": [kind("red", "cube")]},
                }
            ],
        ),
        e(
            "Without using dice, build an arch of size 3.",
            "arch_bridge",
            3,
            constraints=[none_of(None, "dice")],
        ),
        e(
            "Only white blocks: a pyramid of size 3.",
            "pyramid",
            3,
            constraints=[only("white")],
        ),
        e(
            "Every block a different colour, in a row of size 4.",
            "row",
            4,
            constraints=[all_different()],
        ),
        e("a pillar of eight blocks", "tower", constraints=[total(8)]),
        e("could you build a bridge with 12 blocks in it?", "arch_bridge", constraints=[total(12)]),
        e(
            "build an inverted line of size 4 where the last block is red",
            "inverted_row",
            4,
            constraints=[position("last", "red")],
        ),
        e(
            "build a reverse staircase of size 4 with exactly three blue blocks",
            "inverted_staircase",
            4,
            constraints=[count("exactly", 3, "blue")],
        ),
        e(
            "build a cross of size 3 where all the blocks are the same shape",
            "x",
            3,
            constraints=[all_same("shape")],
        ),
        e(
            "build a 315 degree diagonal of size 4 where every block has the same colour as the block in front of it",
            "diagonal_315",
            4,
            constraints=[neighbour("color", "front", True)],
        ),
    ]


def batch22() -> list[Json]:
    """Terse, keyword-like typing: sizes and colours without glue, symbols for "and" and "or",
    an equals sign. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("tower 4 red", "tower", 4, "red"),
        e("row:5 blue dice", "row", 5, "blue", "dice"),
        e("pyramid size=3 green", "pyramid", 3, "green"),
        e("staircase (4), only lego", "staircase", 4, constraints=[only(None, "lego")]),
        e("x, 3, white cubes", "x", 3, "white", "cube"),
        e("boundary 4 no red", "boundary", 4, constraints=[none_of("red")]),
        e("tower 4 alternating red/blue", "tower", 4, constraints=[alternating("red", "blue")]),
        e("row 6, red + white alternating", "row", 6, constraints=[alternating("red", "white")]),
        e(
            "tower of 3 red & 2 blue cubes",
            "tower",
            constraints=[count("exactly", 3, "red", "cube"), count("exactly", 2, "blue", "cube"), total(5)],
        ),
        e(
            "tower 4 - bottom red, top white",
            "tower",
            4,
            constraints=[position("bottom", "red"), position("top", "white")],
        ),
        e("bridge size 3 all different colours", "arch_bridge", 3, constraints=[all_different()]),
        e("column size 4 same colour", "column", 4, constraints=[all_same()]),
        e("stairs x4 in cyan", "staircase", 4, "cyan"),
        e("row of 5, max 2 red", "row", 5, constraints=[total(5), count("at most", 2, "red")]),
        e("tower size 5, min 3 green", "tower", 5, constraints=[count("at least", 3, "green")]),
        e(
            "pyramid 3, no dice, no lego",
            "pyramid",
            3,
            constraints=[none_of(None, "dice"), none_of(None, "lego")],
        ),
        e("diagonal 45, size 4, orange", "diagonal_45", 4, "orange"),
        e("Border 3. Purple.", "boundary", 3, "purple"),
    ]


def batch23() -> list[Json]:
    """Chatty instructions: a greeting or a sentence of context around the request, wishes said
    in the negative, thanks at the end. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e(
            "Hi robot! Today I'd like you to help me. Please build a tower of size 3. Use red cubes. Thanks a lot!",
            "tower",
            3,
            "red",
            "cube",
        ),
        e("Hello there, could you build me a row of size 4 with blue blocks?", "row", 4, "blue"),
        e("Good morning! A pyramid of size 3 in green would be great.", "pyramid", 3, "green"),
        e(
            "I don't want any red blocks in it, but build a staircase of size 3.",
            "staircase",
            3,
            constraints=[none_of("red")],
        ),
        e("OK, next one: a boundary of size 4, all white.", "boundary", 4, constraints=[only("white")]),
        e("Alright, let's try a column of size 5 made of dice this time.", "column", 5, None, "dice"),
        e(
            "hey buddy, stack 4 yellow cubes for me, thank you so much",
            "tower",
            None,
            "yellow",
            "cube",
            [total(4)],
        ),
        e(
            "So here's what I need: a row of size 5 where the blocks alternate between red and white.",
            "row",
            5,
            constraints=[alternating("red", "white")],
        ),
        e("Just a simple tower of size 2, nothing fancy, in orange.", "tower", 2, "orange"),
        e(
            "I'm hoping for an x of size 3. Make sure no two blocks are the same colour, please.",
            "x",
            3,
            constraints=[all_different()],
        ),
        e(
            "Please, if you can, build an arch bridge of size 2 using purple lego. Cheers!",
            "arch_bridge",
            2,
            "purple",
            "lego",
        ),
        e(
            "Could you do me a favour and build a tower of size 4 out of white dice?",
            "tower",
            4,
            "white",
            "dice",
        ),
        e(
            "For the next task, build a staircase of size 3 with a blue block on top.",
            "staircase",
            3,
            constraints=[position("top", "blue")],
        ),
        e("Let me see a row of size 3 in cyan, please and thank you", "row", 3, "cyan"),
        e(
            "I really want a tower of size 5 where the bottom block is gray and the top one is green.",
            "tower",
            5,
            constraints=[position("bottom", "gray"), position("top", "green")],
        ),
    ]


def batch24() -> list[Json]:
    """Formal or technical wording, and English as a second language (no articles, singular
    nouns, other word order). Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e(
            "Construct a tower structure with a height parameter of 3, utilising red cube objects.",
            "tower",
            3,
            "red",
            "cube",
        ),
        e("Please employ blue dice to assemble a row of length 4.", "row", 4, "blue", "dice"),
        e(
            "The staircase shall be of size 3 and shall consist exclusively of green blocks.",
            "staircase",
            3,
            constraints=[only("green")],
        ),
        e(
            "Generate a pyramid of size 3 subject to the constraint that no two blocks share a colour.",
            "pyramid",
            3,
            constraints=[all_different()],
        ),
        e("build tower size 3 with red cube", "tower", 3, "red", "cube"),
        e("make row with size 4, color is blue", "row", 4, "blue"),
        e("please build one staircase, its size is 3, use yellow block", "staircase", 3, "yellow"),
        e("I want you build pyramid size 2 green", "pyramid", 2, "green"),
        e("build a tower which size is 4 and all block are white", "tower", 4, constraints=[only("white")]),
        e("make column of 5 size with lego", "column", 5, None, "lego"),
        e(
            "build row size 4, not use red block",
            "row",
            4,
            constraints=[none_of("red")],
        ),
        e(
            "Create a boundary having size 3, wherein each block possesses a distinct colour.",
            "boundary",
            3,
            constraints=[all_different()],
        ),
        e(
            "Produce an inverted staircase of size 3 in which the uppermost block is magenta.",
            "inverted_staircase",
            3,
            constraints=[position("top", "magenta")],
        ),
        e("Erect an arch bridge of size 2 composed of orange cubes.", "arch_bridge", 2, "orange", "cube"),
    ]


def batch25() -> list[Json]:
    """A last mixed batch, written after every change above, in every style at once: the
    before-figure of the reader as it is handed over. Before the reader was changed for it: see
    README.md. One more was dropped after scoring: "pyramid of 3" is a total of 3 blocks by the
    corpus's convention (as "a tower of 6" in batch 17) where it was written as a size."""
    e = entry
    return [
        e("yo, can u stack 6 red dice real quick", "tower", None, "red", "dice", [total(6)]),
        e(
            "Build me a bridge of size 3 - blue and white blocks taking turns, please!",
            "arch_bridge",
            3,
            constraints=[alternating("blue", "white")],
        ),
        e(
            "square frame, size 5, no two touching blocks of the same colour",
            "boundary",
            5,
            constraints=[adjacent_differ()],
        ),
        e(
            "I'd like a column of size 4 where the green blocks are never next to the yellow ones.",
            "column",
            4,
            constraints=[not_near("green", "yellow")],
        ),
        e("Could you lay out a line of 9 cubes?", "row", None, None, "cube", [total(9)]),
        e(
            "Please build an upside-down staircase of size 4 that ends with a white block.",
            "inverted_staircase",
            4,
            constraints=[position("last", "white")],
        ),
        e(
            "make a 225 degree diagonal of size 3 where each block is a different colour from the others",
            "diagonal_225",
            3,
            constraints=[all_different()],
        ),
        e(
            "Tower of size 5. At least three blocks must be purple.",
            "tower",
            5,
            constraints=[count("at least", 3, "purple")],
        ),
        e(
            "Build an x of size 3 out of cyan lego but keep the middle block white.",
            "x",
            3,
            "cyan",
            "lego",
            [position("middle", "white")],
        ),
        e(
            "reversed column of size 2, dice only, thanks",
            "inverted_column",
            2,
            constraints=[only(None, "dice")],
        ),
        e(
            "Can you build a staircase of size 4 in which no block is the same colour as the one right below it?",
            "staircase",
            4,
            constraints=[neighbour("color", "below", False)],
        ),
        e("a row of size 4, and absolutely no orange", "row", 4, constraints=[none_of("orange")]),
        e(
            "Build a pyramid whose base is seven blocks across, all in gray.",
            "pyramid",
            None,
            constraints=[base_width(7), only("gray")],
        ),
        e("line up ten purple lego bricks", "row", None, "purple", "lego", [total(10)]),
        e(
            "I need a tower of size 4 with two green and two red cubes",
            "tower",
            4,
            constraints=[count("exactly", 2, "green", "cube"), count("exactly", 2, "red", "cube")],
        ),
        e(
            "Build a border of size 4 where every block has the same shape.",
            "boundary",
            4,
            constraints=[all_same("shape")],
        ),
        e(
            "make a row of size 5 that starts and ends with a yellow block",
            "row",
            5,
            constraints=[position("first", "yellow"), position("last", "yellow")],
        ),
    ]


def batch26() -> list[Json]:
    """Counts by shape and by colour and shape, totals said "in all", several constraints in one
    list. Before the reader was changed for it: see README.md. One more, "with at least one block
    of each colour red and blue", was not read before and is left out (counted as a failure)."""
    e = entry
    return [
        e(
            "build a tower of 2 red cubes and 2 green dice",
            "tower",
            constraints=[count("exactly", 2, "red", "cube"), count("exactly", 2, "green", "dice"), total(4)],
        ),
        e(
            "build a row of size 5 using three cubes and two dice",
            "row",
            5,
            constraints=[count("exactly", 3, None, "cube"), count("exactly", 2, None, "dice")],
        ),
        e("make a staircase with 6 blocks in all", "staircase", constraints=[total(6)]),
        e("a pyramid of 9 blocks all together, in white", "pyramid", None, "white", None, [total(9)]),
        e(
            "build a boundary of size 4: no dice, no two red blocks touching, and a white block first",
            "boundary",
            4,
            constraints=[none_of(None, "dice"), not_near("red", "red"), position("first", "white")],
        ),
        e(
            "build a tower of size 3 with one lego block",
            "tower",
            3,
            constraints=[count("exactly", 1, None, "lego")],
        ),
        e(
            "build a row of size 6 where at most two blocks are dice",
            "row",
            6,
            constraints=[count("at most", 2, None, "dice")],
        ),
        e(
            "build a column of size 4 with exactly one yellow die",
            "column",
            4,
            constraints=[count("exactly", 1, "yellow", "dice")],
        ),
        e(
            "build a tower of size 5, three of them blue",
            "tower",
            5,
            constraints=[count("exactly", 3, "blue")],
        ),
        e(
            "build an x of size 3 with four red blocks, the rest green",
            "x",
            3,
            constraints=[count("exactly", 4, "red"), rest("green", "red")],
        ),
        e("build a bridge using twelve cubes in total", "arch_bridge", None, None, "cube", [total(12)]),
    ]


def batch27() -> list[Json]:
    """Neighbour relations and implications in other words (match, share, differ, whatever is on
    top of ...). Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e(
            "build a tower of size 4 where every block should match the colour of the one beneath it",
            "tower",
            4,
            constraints=[neighbour("color", "below", True)],
        ),
        e(
            "build a column of size 4 where no block may share its colour with the block behind it",
            "column",
            4,
            constraints=[neighbour("color", "back", False)],
        ),
        e(
            "build a row of size 5 where each block must differ in colour from the one to its right",
            "row",
            5,
            constraints=[neighbour("color", "right", False)],
        ),
        e(
            "build a staircase of size 3 where blocks sitting on a red block must be white",
            "staircase",
            3,
            constraints=[implies("top", "red", "white")],
        ),
        e(
            "build a staircase of size 4 where any block to the left of a green block is yellow",
            "staircase",
            4,
            constraints=[implies("left", "green", "yellow")],
        ),
        e(
            "build a pyramid of size 3 where whatever is on top of a blue block has to be red",
            "pyramid",
            3,
            constraints=[implies("top", "blue", "red")],
        ),
        e(
            "build a tower of size 3 where each block has the same shape as the block below",
            "tower",
            3,
            constraints=[neighbour("shape", "below", True)],
        ),
        e(
            "build a tower of size 4 where every block has the colour of the block underneath",
            "tower",
            4,
            constraints=[neighbour("color", "below", True)],
        ),
        e(
            "build a row of size 4 so that each block is coloured like the block on its left",
            "row",
            4,
            constraints=[neighbour("color", "left", True)],
        ),
        e(
            "build a pyramid of size 3 with no two neighbouring blocks of one colour",
            "pyramid",
            3,
            constraints=[adjacent_differ()],
        ),
    ]


def batch28() -> list[Json]:
    """Near and not-near, and alternation, each with a structure name of the table, written last.
    Before the reader was changed for it: see README.md. One more, "red blocks only ever touch blue
    blocks", was not read and is left out (its reading, every neighbour of a red block is blue, is
    no constraint the language has; counted as a failure)."""
    e = entry
    return [
        e(
            "build a fence of size 4 where the blue blocks keep their distance from the yellow ones",
            "boundary",
            4,
            constraints=[not_near("blue", "yellow")],
        ),
        e(
            "make a pillar of size 5 in which each magenta block touches a cyan block",
            "tower",
            5,
            constraints=[near("magenta", "cyan")],
        ),
        e(
            "an archway of size 3 with white and gray blocks, one after another",
            "arch_bridge",
            3,
            constraints=[alternating("white", "gray")],
        ),
        e(
            "build a set of stairs of size 4 where no green block sits beside another green block",
            "staircase",
            4,
            constraints=[not_near("green", "green")],
        ),
        e(
            "build a backwards line of size 6 that goes orange, purple, orange, purple",
            "inverted_row",
            6,
            constraints=[alternating("orange", "purple")],
        ),
        e(
            "build a cross of size 3 where the yellow blocks stay clear of the white ones",
            "x",
            3,
            constraints=[not_near("yellow", "white")],
        ),
        e(
            "build an outline of size 4, red and green blocks in turn",
            "boundary",
            4,
            constraints=[alternating("red", "green")],
        ),
    ]


def batch29() -> list[Json]:
    """Requests wrapped in talk that carries nothing (who it is for, when, thanks), in frames none
    of the parts has. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("When you get a chance, build a tower of size 4 in blue.", "tower", 4, "blue"),
        e("Thanks in advance! A row of size 3 with red cubes.", "row", 3, "red", "cube"),
        e("build a pyramid of size 2 for my son, he loves those", "pyramid", 2),
        e("I think we need a column of size 5 using white dice", "column", 5, "white", "dice"),
        e("a staircase of size 3 in green lego for the demo today", "staircase", 3, "green", "lego"),
        e("my boss wants an arch bridge of size 3 made of cubes", "arch_bridge", 3, None, "cube"),
        e("Make a cross of size 2 with yellow blocks, if possible.", "x", 2, "yellow"),
        e("someone asked for a square outline of size 4 in purple", "boundary", 4, "purple"),
        e("I have nine red dice; make them into a pyramid", "pyramid", None, "red", "dice", [total(9)]),
        e("we have four blue cubes, use them to build a tower", "tower", None, "blue", "cube", [total(4)]),
        e(
            "an inverted row of size 3, nothing orange in it please",
            "inverted_row",
            3,
            constraints=[none_of("orange")],
        ),
        e(
            "a tower of size 5 made of cubes, but keep out anything white",
            "tower",
            5,
            None,
            "cube",
            constraints=[none_of("white")],
        ),
    ]


def batch30() -> list[Json]:
    """Directions in words said other ways, and numbers said in dozens, in frames none of the parts
    has. Before the reader was changed for it: see README.md."""
    e = entry
    return [
        e("a line heading leftwards, 4 blocks long, in red", "inverted_row", 4, "red"),
        e("build a row going from left to right of size 5", "row", 5),
        e("a column that comes towards the camera, size 3, cyan cubes", "column", 3, "cyan", "cube"),
        e("a column pointing away from the camera of size 4", "inverted_column", 4),
        e("stairs rising to the left with 3 steps in gray", "inverted_staircase", 3, "gray"),
        e("a diagonal going to the back right, length 3", "diagonal_315", 3),
        e("a diagonal that runs towards the front left of length 5 in white", "diagonal_135", 5, "white"),
        e("a diagonal pointing forward and to the right, 2 long", "diagonal_45", 2),
        e("a row of half a dozen green dice", "row", None, "green", "dice", [total(6)]),
        e("stack a dozen blocks into a tower", "tower", None, None, None, [total(12)]),
        e(
            "a tower of size 3 with alternating blue and yellow dice",
            "tower",
            3,
            None,
            "dice",
            constraints=[alternating("blue", "yellow")],
        ),
        e("a pyramid with a 7-wide bottom row in orange", "pyramid", None, "orange", None, [base_width(7)]),
    ]


def batches() -> list[Json]:
    """Every batch, in the order written."""
    return [e for batch in BATCHES for e in batch()]


BATCHES = (
    batch10,
    batch11,
    batch12,
    batch13,
    batch14,
    batch15,
    batch16,
    batch17,
    batch18,
    batch19,
    batch20,
    batch21,
    batch22,
    batch23,
    batch24,
    batch25,
    batch26,
    batch27,
    batch28,
    batch29,
    batch30,
)

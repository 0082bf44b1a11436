"""The third held-out part of the paraphrase corpus (its own template set and hand-written
instructions), written after the second held-out part had been measured once and before the
reader was changed again; never used to tune the reader (see README.md)."""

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

SHAPES = [("cubes", "cube"), ("dice", "dice"), ("lego", "lego"), ("blocks", None)]
NAMES = {
    "tower": ["tower", "stack"],
    "row": ["row"],
    "column": ["column"],
    "inverted_row": ["inverted row"],
    "inverted_column": ["inverted column"],
    "staircase": ["staircase"],
    "inverted_staircase": ["inverted staircase"],
    "pyramid": ["pyramid"],
    "arch_bridge": ["arch bridge"],
    "boundary": ["boundary"],
    "x": ["x"],
    "diagonal_45": ["45 degree diagonal"],
    "diagonal_135": ["diagonal 135"],
    "diagonal_225": ["225 degree diagonal"],
    "diagonal_315": ["diagonal 315"],
}


def _num(rng: random.Random, n: int) -> str:
    return NUMBERS[n] if n < len(NUMBERS) and rng.random() < 0.5 else str(n)


def _templates(rng: random.Random) -> list[Json]:
    out: list[Json] = []
    concepts = list(NAMES)
    for i in range(80):
        t = i % 10
        concept = concepts[(i * 2 + i // 15) % len(concepts)]
        name = rng.choice(NAMES[concept])
        art = "an" if name[0] in "aeiox" else "a"
        colour = rng.choice(COLOURS)
        other = rng.choice([c for c in COLOURS if c != colour])
        noun, shape = rng.choice(SHAPES)
        n = rng.randint(2, 5)
        src = f"heldout3-template-{t}"
        if t == 0:
            text = f"Please make {art} {name} of size {_num(rng, n)}, using {colour} {noun} only."
            out.append(entry(text, concept, n, None, None, [only(colour, shape)], src))
        elif t == 1:
            text = f"could you build {art} {name} that is {n} blocks high from {colour} {noun}?"
            out.append(entry(text, concept, n, colour, shape, source=src))
        elif t == 2:
            text = f"build {art} {name} of size {n} with the top block {colour}"
            out.append(entry(text, concept, n, None, None, [position("top", colour)], src))
        elif t == 3:
            text = f"build {art} {name} of size {n}; it should start with {art_of(colour)} {colour} block"
            out.append(entry(text, concept, n, None, None, [position("first", colour)], src))
        elif t == 4:
            text = f"build {art} {name} of size {n} and give every block a different colour"
            out.append(entry(text, concept, n, None, None, [all_different()], src))
        elif t == 5:
            text = f"build {art} {name} of size {n}, with all of its blocks in the same colour"
            out.append(entry(text, concept, n, None, None, [all_same()], src))
        elif t == 6:
            k = rng.randint(1, n)
            text = f"build {art} {name} of size {n} using at least {_num(rng, k)} {colour} blocks"
            out.append(entry(text, concept, n, None, None, [count("at least", k, colour)], src))
        elif t == 7:
            text = f"I'd like {art} {name} of size {n} with {colour} and {other} blocks alternating"
            out.append(entry(text, concept, n, None, None, [alternating(colour, other)], src))
        elif t == 8:
            text = f"build {art} {name} of size {n} where {colour} blocks are never next to {other} blocks"
            out.append(entry(text, concept, n, None, None, [not_near(colour, other)], src))
        else:
            text = f"Build {art} {name} of size {n} in {colour}. No lego, please."
            out.append(entry(text, concept, n, colour, None, [none_of(None, "lego")], src))
    return out


def art_of(word: str) -> str:
    """'a' or 'an' before a word."""
    return "an" if word[0] in "aeiou" else "a"


def _hand() -> list[Json]:
    e = entry
    return [
        e("stack up eight cubes", "tower", None, None, "cube", [total(8)]),
        e("line up 5 orange blocks for me", "row", None, "orange", None, [total(5)]),
        e("put two green dice on top of each other", "tower", None, "green", "dice", [total(2)]),
        e("Can you build a tower that is 6 tall?", "tower", 6),
        e("build a 5-step staircase", "staircase", 5),
        e("make stairs with 2 steps out of blue cubes", "staircase", 2, "blue", "cube"),
        e("build a pyramid with a base 5 wide", "pyramid", None, None, None, [base_width(5)]),
        e("build a staircase out of 21 cubes", "staircase", None, None, "cube", [total(21)]),
        e("I'd like a sturdy tower of size 3", "tower", 3),
        e("build a red row of size 4", "row", 4, "red"),
        e("Build a tower of size 3. Use only yellow lego.", "tower", 3, None, None, [only("yellow", "lego")]),
        e(
            "build a row of size 4 whose middle blocks are white",
            "row",
            4,
            None,
            None,
            [position("middle", "white")],
        ),
        e(
            "build a tower of size 3 with a blue block at the top and a red block at the bottom",
            "tower",
            3,
            None,
            None,
            [position("top", "blue"), position("bottom", "red")],
        ),
        e(
            "build a row of size 3 that ends with a cyan block",
            "row",
            3,
            None,
            None,
            [position("last", "cyan")],
        ),
        e(
            "build a tower of size 4 where the blocks all have different colours",
            "tower",
            4,
            None,
            None,
            [all_different()],
        ),
        e("build a row of size 5 in a single colour", "row", 5, None, None, [all_same()]),
        e(
            "build a row of size 5 made of two white and three gray blocks",
            "row",
            5,
            None,
            None,
            [count("exactly", 2, "white"), count("exactly", 3, "gray")],
        ),
        e(
            "build a tower of size 4 with yellow and green in turns",
            "tower",
            4,
            None,
            None,
            [alternating("yellow", "green")],
        ),
        e(
            "build a row of size 5. The purple blocks must never touch.",
            "row",
            5,
            None,
            None,
            [not_near("purple", "purple")],
        ),
        e(
            "build a row of size 4 where every white block is adjacent to a red block",
            "row",
            4,
            None,
            None,
            [near("white", "red")],
        ),
        e("build a tower of size 3 without any cubes", "tower", 3, None, None, [none_of(None, "cube")]),
        e("build a row of size 3, dice only please", "row", 3, None, None, [only(None, "dice")]),
        e(
            "build a row of size 5 with at most one green block",
            "row",
            5,
            None,
            None,
            [count("at most", 1, "green")],
        ),
        e(
            "could you please construct an arch bridge of height 2 out of white lego?",
            "arch_bridge",
            2,
            "white",
            "lego",
        ),
        e("build a 135 degree diagonal with four blocks", "diagonal_135", None, None, None, [total(4)]),
    ]


def heldout3_entries() -> list[Json]:
    """Every entry of the third held-out part, templates first (a repeated instruction kept once)."""
    seen: set[object] = set()
    out = []
    for e in _templates(random.Random(3029)) + _hand():
        if e["text"] not in seen:
            seen.add(e["text"])
            out.append(e)
    return out

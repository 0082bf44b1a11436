"""Plausible synthetic concepts: a large library to measure and test learning at scale.

A lab that keeps learning ends up with thousands of concepts built from the same few parts:
loops of small towers and rows, walls, rows of columns, staircase-like growth, and plain loops of
head moves. `synthetic_concepts(count, seed)` writes `count` such programs (SPG source, valid
against the paper's concepts). The mix is chosen so that a good part is not trivially pruned:
many lay blocks only on the table, next to each other, never twice in a cell, so they fit parts
of towers, rows, staircases and castles (the benchmark's and the tests' demonstrations).

The programs are deterministic in (count, seed): the k-th concept of a seed is the same whatever
the count, so a library of 100 is the first 100 of the library of 1 000.
"""

from __future__ import annotations

import random

import numpy as np

from spg.concepts import paper_concepts
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import parse_program
from spg.library.store import Library, Provenance, add_program

# Castle, as a new user would teach it: a tower of n + 1, a row of n, a tower of n + 1.
CASTLE = """
def castle(n, objects):
    tower(n + 1, objects)
    move_head(dir='right')
    row(n, objects)
    for _ in range(n):
        move_head(dir='right')
    tower(n + 1, objects)
"""
DEMO_SIZES = {"castle": (1, 2, 3), "staircase": (3, 4, 5), "pyramid": (2, 3, 4), "row": (3, 4, 5)}

PARTS = ("tower", "row", "column", "inverted_row", "inverted_column")
# how far the head must move (direction, cells) to step past a part of size c
_ADVANCE = {
    "tower": {"right": "1", "left": "1", "front": "1", "back": "1"},
    "row": {"right": "{c}", "front": "1", "back": "1"},
    "column": {"front": "{c}", "right": "1", "left": "1"},
    "inverted_row": {"left": "{c}", "front": "1", "back": "1"},
    "inverted_column": {"back": "{c}", "right": "1", "left": "1"},
}
_FIXED = ("1", "2", "3", "4")
_GROWING = ("i + 1", "i + 2", "n - i")
_WHOLE = ("n", "n + 1", "n - 1", "2")
_DIRS = ("right", "left", "front", "back", "top")


def _moves(direction: str, count: str, indent: str) -> str:
    """Lines moving the head `count` cells (a literal or an expression) in a direction."""
    if count == "1":
        return f"{indent}move_head(dir='{direction}')\n"
    if count.isdigit():
        return "".join(f"{indent}move_head(dir='{direction}')\n" for _ in range(int(count)))
    return f"{indent}for _ in range({count}):\n{indent}    move_head(dir='{direction}')\n"


def _step(rng: random.Random, part: str, size: str, indent: str, gap: bool) -> str:
    """One part of the given size, then the head moved past it (plus a one-cell gap if asked)."""
    direction = rng.choice(sorted(_ADVANCE[part]))
    far = _ADVANCE[part][direction].format(c=size)
    if gap:
        far = f"{far} + 1" if not far.isdigit() else str(int(far) + 1)
    if not far.isdigit() and not far.replace(" ", "").replace("+", "").isalnum():
        far = f"({far})"
    return f"{indent}{part}({size}, objects)\n" + _moves(direction, far, indent)


def _loop_of_parts(rng: random.Random) -> str:
    """for i in range(n): one or two parts of fixed or growing size, each followed by a step past it."""
    body = ""
    for _ in range(rng.choice((1, 1, 2))):
        part = rng.choice(PARTS)
        size = rng.choice(_FIXED + _GROWING)
        body += _step(rng, part, size, "        ", rng.random() < 0.3)
    return "    for i in range(n):\n" + body


def _sequence_of_parts(rng: random.Random) -> str:
    """Two or three parts whose sizes follow n (a wall, a castle-like tower-row-tower, an L ...)."""
    body = ""
    for _ in range(rng.choice((2, 3))):
        part = rng.choice(PARTS)
        body += _step(rng, part, rng.choice(_WHOLE), "    ", rng.random() < 0.2)
    return body


def _loop_of_moves(rng: random.Random) -> str:
    """for _ in range(n): one block, then one to three head moves (diagonals, spaced rows, ramps)."""
    moves = "".join(f"        move_head(dir='{rng.choice(_DIRS)}')\n" for _ in range(rng.choice((1, 2, 3))))
    return "    for _ in range(n):\n        keep_at_head(obj=objects)\n" + moves


_KINDS = ((_loop_of_parts, 5), (_sequence_of_parts, 3), (_loop_of_moves, 2))


def synthetic_program(k: int, seed: int = 0) -> str:
    """The k-th synthetic concept of a seed: `def syn_<seed>_<k>(n, objects): ...`."""
    rng = random.Random(f"spg-synthetic/{seed}/{k}")
    make = rng.choices([f for f, _ in _KINDS], weights=[w for _, w in _KINDS])[0]
    return f"def syn_{seed}_{k:05d}(n, objects):\n" + make(rng)


def synthetic_concepts(count: int, seed: int = 0) -> str:
    """The program text of `count` synthetic concepts (over the paper's simple concepts)."""
    return "\n\n".join(synthetic_program(k, seed) for k in range(count))


def with_synthetic(library: Library, count: int, seed: int = 0) -> Library:
    """The library with `count` synthetic concepts appended (it must define the paper's simple parts)."""
    prov = Provenance(origin="hand-written", notes="synthetic concept (spg.library.synthetic)")
    for start in range(0, max(0, count), 500):  # in chunks: a program's own checks grow with its length
        text = "\n\n".join(synthetic_program(k, seed) for k in range(start, min(count, start + 500)))
        library = add_program(library, text, f"<synthetic seed {seed}>", prov)
    return library


def scale_demos(concept: str, sizes: tuple[int, ...] | None = None) -> list[Demonstration]:
    """Three lattice demonstrations (red cubes) of a paper concept or of castle (`DEMO_SIZES`)."""
    gold = paper_concepts()
    gold.update({d.name: d for d in parse_program(CASTLE, known_concepts=list(gold))})
    return [
        lattice_demo(gold, TaskSpec(concept, (s,), "red", "cube"), np.random.default_rng([0, s]))
        for s in (sizes or DEMO_SIZES[concept])
    ]

"""Macro relevance: a footprint is offered only if it can lie on the demonstration's cells."""

from __future__ import annotations

from spg.concepts import paper_concepts
from spg.lang import parse_program
from spg.plan.macros import MacroTable
from spg.plan.relevance import fits, relevant_macros

STAIR_CELLS = ((0, 0, 0), (1, 0, 0), (1, 0, 1), (2, 0, 0), (2, 0, 1), (2, 0, 2))
SAME_CELL = """
def pile(n, objects):
    for _ in range(n):
        keep_at_head(obj=objects)
        move_head(dir='right')
        move_head(dir='left')
"""


def test_fits_translates_the_footprint_onto_targets():
    targets = frozenset(STAIR_CELLS)
    assert fits(((5, 5, 5), (6, 5, 6)), targets)  # a 45-degree step up, anywhere on the staircase
    assert not fits(((0, 0, 0), (0, 1, 0)), targets)  # backwards: the staircase is one plane


def test_only_fitting_and_non_overlapping_macros_are_kept():
    gold = paper_concepts()
    (pile,) = parse_program(SAME_CELL, known_concepts=gold)
    table = MacroTable({**gold, "pile": pile}, 0.05)
    kept = relevant_macros(table, table.names, STAIR_CELLS, max_blocks=6)
    assert {"row", "tower", "inverted_row"} <= set(kept)
    assert "pile" not in kept and "column" not in kept and "diagonal_315" not in kept
    # a demonstration missing a block keeps the macros that fit at one probe size
    assert "tower" in relevant_macros(table, table.names, STAIR_CELLS[:-1], max_blocks=5)

"""Oracle plans (spg.generalize.tracing): each macro call becomes a MakeConcept with its own sizes."""

from __future__ import annotations

import pytest

from spg.core.types import Direction, MakeConcept, MoveHead
from spg.generalize import macro_plan

from .helpers import gt, with_program

SOURCE = """
def slab(w, d, objects):
    for _ in range(d):
        store_head()
        row(w, objects)
        reset_head()
        move_head('front')


def two_rows(n, objects):
    row(n, objects)
    move_head('back')
    row(n + 2, objects)


def two_slabs(n, objects):
    slab(n, 2, objects)
    move_head('right')
    slab(d=n + 1, w=n + 3, objects=objects)
"""


@pytest.fixture(scope="module")
def concepts():
    return with_program(gt(), SOURCE)


def test_the_same_macro_twice_keeps_each_calls_size(concepts):
    plan = macro_plan(concepts, "two_rows", (3,), ("row",))
    assert plan.actions == (MakeConcept("row", 3), MoveHead(Direction.BACK), MakeConcept("row", 5))


def test_keyword_sizes_are_recorded_in_the_macros_parameter_order(concepts):
    # slab(d=4, w=6): width 6, depth 4, whatever order the call names them in
    plan = macro_plan(concepts, "two_slabs", (3,), ("slab",))
    assert plan.actions == (
        MakeConcept("slab", 3, (3, 2)),
        MoveHead(Direction.RIGHT),
        MakeConcept("slab", 6, (6, 4)),
    )

"""Concepts beyond the paper's 15: an L-shape, a wall with two size arguments, single demonstrations."""

from __future__ import annotations

import pytest

from spg.generalize import generalize, program_accuracy

from .helpers import gt, library_before, make_demos, oracle_plans, with_program

CUSTOM = """
def l_shape(n, objects):
    tower(n, objects)
    move_head('right')
    row(n - 1, objects)


def wall(w, h, objects):
    for i in range(h):
        row(w, objects)
        move_head('top')
"""


@pytest.fixture(scope="module")
def concepts() -> dict:
    """Ground truth plus the custom concepts."""
    return with_program(gt(), CUSTOM)


def test_l_shape_generalises_to_unseen_sizes(concepts: dict) -> None:
    lib = {k: concepts[k] for k in ("row", "column", "tower")}
    demos, tasks = make_demos(concepts, "l_shape", [(3,), (4,), (5,)], seed=21)
    plans = [oracle_plans(concepts, "l_shape", t.sizes, ("row", "tower")) for t in tasks]
    result = generalize("l_shape", demos, plans, lib, tasks)
    assert result.passed and result.best.concept.calls() == {"tower", "row"}
    report = program_accuracy(result.best.concept, lib, concepts["l_shape"], concepts, sizes=range(1, 11))
    assert report.accuracy == 1.0


@pytest.mark.parametrize("macros", [("row",), ()])
def test_wall_with_two_size_arguments(concepts: dict, macros: tuple) -> None:
    lib = {k: concepts[k] for k in ("row", "tower")}
    demos, tasks = make_demos(concepts, "wall", [(3, 2), (4, 3), (2, 4)], seed=22)
    plans = [oracle_plans(concepts, "wall", t.sizes, macros) for t in tasks]
    result = generalize("wall", demos, plans, lib, tasks, size_params=("w", "h"))
    assert result.passed, result.reason
    assert result.best.params == ("w", "h", "objects")
    report = program_accuracy(result.best.concept, lib, concepts["wall"], concepts, sizes=range(1, 7))
    assert report.accuracy == 1.0, (result.best.source, report.failed_sizes)
    assert len(report.per_size) == 36


@pytest.mark.parametrize("name", ["tower", "staircase", "pyramid", "boundary", "arch_bridge"])
def test_a_single_demonstration_suffices(name: str) -> None:
    truth = gt()
    lib = {k: truth[k] for k in library_before(name)}
    demos, tasks = make_demos(truth, name, [(4,)], seed=23)
    plans = [oracle_plans(truth, name, t.sizes, library_before(name)) for t in tasks]
    result = generalize(name, demos, plans, lib, tasks)
    assert result.passed
    assert program_accuracy(result.best.concept, lib, truth[name], truth).accuracy == 1.0, result.best.source

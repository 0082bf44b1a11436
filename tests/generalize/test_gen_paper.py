"""The 15 paper concepts, learned in curriculum order from oracle plans, match the ground truth."""

from __future__ import annotations

import numpy as np
import pytest

from spg.concepts import COMPLEX_CONCEPTS, CURRICULUM, SIMPLE_CONCEPTS
from spg.generalize import GeneralizeResult, cells_plan, macro_plan, placed_cells, program_accuracy
from spg.lang import ConceptDef

from .helpers import drop_trailing_moves, gt, learn, library_before, make_demos, oracle_plans, shuffle_moves

SIZES = [(3,), (4,), (5,)]
EXPECTED_CALLS = {
    "staircase": {"tower"},
    "inverted_staircase": {"tower"},
    "pyramid": {"row"},
    "arch_bridge": {"staircase", "inverted_staircase"},
    "boundary": {"row", "column", "inverted_row", "inverted_column"},
    "x": {"diagonal_45", "diagonal_135", "diagonal_225", "diagonal_315"},
}


@pytest.fixture(scope="module")
def curriculum() -> tuple[dict[str, ConceptDef], dict[str, GeneralizeResult]]:
    """Learn all 15 in order; each from 3 demos (sizes 3-5) with the previously *learned* library."""
    truth = gt()
    learned: dict[str, ConceptDef] = {}
    results: dict[str, GeneralizeResult] = {}
    for i, name in enumerate(CURRICULUM):
        demos, tasks = make_demos(truth, name, SIZES, seed=i)
        rng = np.random.default_rng(100 + i)
        plans = [
            [
                drop_trailing_moves(shuffle_moves(p, rng))
                for p in oracle_plans(truth, name, t.sizes, library_before(name))
            ]
            for t in tasks
        ]
        result = learn(name, demos, tasks, plans, learned, params=(truth[name].params[0],))
        learned[name] = result.best.concept  # type: ignore[union-attr]
        results[name] = result
    return learned, results


@pytest.mark.parametrize("name", CURRICULUM)
def test_program_accuracy_is_one(curriculum: tuple, name: str) -> None:
    learned, results = curriculum
    truth = gt()
    report = program_accuracy(learned[name], learned, truth[name], truth, sizes=range(1, 11))
    assert report.accuracy == 1.0, (results[name].best.source, report.failed_sizes)
    assert results[name].passed and results[name].best.score == pytest.approx(1.0)


@pytest.mark.parametrize("name", COMPLEX_CONCEPTS)
def test_complex_concepts_call_the_simpler_ones(curriculum: tuple, name: str) -> None:
    learned, _ = curriculum
    assert learned[name].calls() == EXPECTED_CALLS[name], learned[name].source


@pytest.mark.parametrize("name", SIMPLE_CONCEPTS)
def test_simple_concepts_from_the_primitive_trace_alone(name: str) -> None:
    truth = gt()
    demos, tasks = make_demos(truth, name, SIZES, seed=7)
    plans = [[macro_plan(truth, name, t.sizes, ())] for t in tasks]
    result = learn(name, demos, tasks, plans, {}, params=("n",))
    assert program_accuracy(result.best.concept, {}, truth[name], truth).accuracy == 1.0


@pytest.mark.parametrize("style", ["store_reset", "moves_only"])
def test_pyramid_from_primitives_needs_nested_loops(style: str) -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "pyramid", SIZES, seed=3)
    if style == "store_reset":
        plans = [[macro_plan(truth, "pyramid", t.sizes, ())] for t in tasks]
    else:
        plans = [[cells_plan(placed_cells(truth, "pyramid", t.sizes))] for t in tasks]
    result = learn("pyramid", demos, tasks, plans, {}, params=("height",))
    assert result.best.source.count("for ") >= 2
    assert program_accuracy(result.best.concept, {}, truth["pyramid"], truth).accuracy == 1.0


def test_staircase_from_store_reset_primitives() -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "staircase", SIZES, seed=4)
    plans = [[macro_plan(truth, "staircase", t.sizes, ())] for t in tasks]
    result = learn("staircase", demos, tasks, plans, {}, params=("steps",))
    assert program_accuracy(result.best.concept, {}, truth["staircase"], truth).accuracy == 1.0

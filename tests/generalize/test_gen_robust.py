"""Noisy inputs: shuffled/missing moves, bad alternative plans, a wrong demonstration, jittered boxes."""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.core.types import MakeConcept, Plan
from spg.demos.synthetic import lattice_demo
from spg.generalize import generalize, macro_plan, program_accuracy
from spg.ground.demonstration import TaskSpec

from .helpers import (
    drop_trailing_moves,
    gt,
    jitter_demo,
    library_before,
    make_demos,
    oracle_plans,
    shuffle_moves,
    with_program,
)

SIZES = [(3,), (4,), (5,)]


def _library(name: str) -> dict:
    truth = gt()
    return {k: truth[k] for k in library_before(name)}


def _off_by_one(plan: Plan) -> Plan:
    """A partially wrong alternative: the last macro call one size too big."""
    acts = list(plan.actions)
    idx = max(i for i, a in enumerate(acts) if isinstance(a, MakeConcept))
    acts[idx] = MakeConcept(acts[idx].concept, acts[idx].size + 1)  # type: ignore[union-attr]
    return dataclasses.replace(plan, actions=tuple(acts), reward=plan.reward - 1)


def test_move_order_and_trailing_moves_do_not_matter() -> None:
    truth = gt()
    rng = np.random.default_rng(0)
    for name in ("boundary", "pyramid", "diagonal_135"):
        demos, tasks = make_demos(truth, name, SIZES, seed=11)
        plans = [
            [drop_trailing_moves(shuffle_moves(macro_plan(truth, name, t.sizes, library_before(name)), rng))]
            for t in tasks
        ]
        result = generalize(name, demos, plans, _library(name), tasks)
        assert result.passed, result.reason
        assert program_accuracy(result.best.concept, _library(name), truth[name], truth).accuracy == 1.0


def test_modular_plan_wins_over_worse_and_primitive_alternatives() -> None:
    truth = gt()
    name = "staircase"
    demos, tasks = make_demos(truth, name, SIZES, seed=12)
    plans = []
    for t in tasks:
        good, *others = oracle_plans(truth, name, t.sizes, library_before(name))
        plans.append([_off_by_one(good), *reversed(others), good])  # the modular one ranked last
    result = generalize(name, demos, plans, _library(name), tasks, size_params=("steps",))
    assert result.passed and result.best.concept.calls() == {"tower"}, result.best.source
    assert result.best.plans[0] == plans[0][-1]
    assert program_accuracy(result.best.concept, _library(name), truth[name], truth).accuracy == 1.0


def test_a_demo_of_the_wrong_size_is_refused_by_default_and_outvoted_when_allowed() -> None:
    truth = gt()
    name = "staircase"
    demos, tasks = make_demos(truth, name, [(3,), (4,), (4,)], seed=13)
    tasks[2] = TaskSpec(name, (5,), "red", "cube")  # says 5, shows 4
    plans = [oracle_plans(truth, name, s, library_before(name)) for s in [(3,), (4,), (4,)]]
    strict = generalize(name, demos, plans, _library(name), tasks)
    assert not strict.passed and strict.outliers == (2,), (strict.best.scores, strict.reason)
    result = generalize(name, demos, plans, _library(name), tasks, allow_outliers=1)
    assert result.passed and result.outliers == (2,), (result.best.scores, result.outliers)
    assert program_accuracy(result.best.concept, _library(name), truth[name], truth).accuracy == 1.0


BAD_PYRAMID = """
def bad_pyramid(height, objects):
    row(2 * height - 2, objects)
    for _ in range(2 * height - 2):
        move_head('right')
    move_head('back')
    keep_at_head(obj=objects)
    move_head('front')
    for _ in range(2 * height - 3):
        move_head('left')
    move_head('top')
    for i in range(1, height):
        row(2 * height - 2 * i - 1, objects)
        move_head('right')
        move_head('top')
"""


def test_a_demo_with_a_misplaced_block_is_outvoted_when_allowed() -> None:
    truth = gt()
    name = "pyramid"
    bad = with_program(truth, BAD_PYRAMID)
    demos, tasks = make_demos(truth, name, [(3,), (5,)], seed=14)
    wrong = TaskSpec(name, (4,), "red", "cube")
    demos.insert(1, lattice_demo(bad, wrong, np.random.default_rng(4), program="bad_pyramid"))
    tasks.insert(1, wrong)
    plans = [
        oracle_plans(truth, name, tasks[0].sizes, library_before(name)),
        oracle_plans(bad, "bad_pyramid", (4,), library_before(name)),
        oracle_plans(truth, name, tasks[2].sizes, library_before(name)),
    ]
    strict = generalize(name, demos, plans, _library(name), tasks, size_params=("height",), threshold=0.99)
    assert not strict.passed and strict.outliers == (1,), strict.reason
    result = generalize(
        name, demos, plans, _library(name), tasks, size_params=("height",), threshold=0.99, allow_outliers=1
    )
    assert result.passed and result.outliers == (1,), (result.best.scores, result.best.source)
    assert 0.9 < result.best.scores[1] < 1.0
    assert program_accuracy(result.best.concept, _library(name), truth[name], truth).accuracy == 1.0


def test_box_jitter_of_ten_percent_of_an_edge() -> None:
    truth = gt()
    rng = np.random.default_rng(15)
    for name in ("tower", "arch_bridge", "x"):
        demos, tasks = make_demos(truth, name, SIZES, seed=15)
        noisy = [jitter_demo(d, rng, 0.1) for d in demos]
        plans = [oracle_plans(truth, name, t.sizes, library_before(name)) for t in tasks]
        result = generalize(name, noisy, plans, _library(name), tasks)
        assert result.passed and not result.outliers, (name, result.best.scores)
        assert program_accuracy(result.best.concept, _library(name), truth[name], truth).accuracy == 1.0


def test_a_dropped_keyframe_is_matched_as_one_two_block_step() -> None:
    truth = gt()
    name = "inverted_staircase"
    demos, tasks = make_demos(truth, name, SIZES, seed=16)
    demos[1] = dataclasses.replace(demos[1], keyframes=demos[1].keyframes[:4] + demos[1].keyframes[5:])
    plans = [oracle_plans(truth, name, t.sizes, library_before(name)) for t in tasks]
    result = generalize(name, demos, plans, _library(name), tasks)
    assert result.passed and result.best.scores == (1.0, 1.0, 1.0)
    assert program_accuracy(result.best.concept, _library(name), truth[name], truth).accuracy == 1.0

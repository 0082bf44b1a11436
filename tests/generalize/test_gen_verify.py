"""Verification scores, the pluggable proposer, and program accuracy itself."""

from __future__ import annotations

import dataclasses
from typing import Iterator

from spg.core.types import KeepAtHead, MakeConcept
from spg.generalize import generalize, program_accuracy, verify
from spg.generalize.generalize import validate

from .helpers import gt, make_demos, oracle_plans, with_program

WRONG = """
def tower(height, objects):
    for _ in range(height):
        keep_at_head(obj=objects)
        move_head('right')


def tall(height, objects):
    for _ in range(height + 1):
        keep_at_head(obj=objects)
        move_head('top')


def floating(height, objects):
    move_head('top')
    for _ in range(height):
        keep_at_head(obj=objects)
        move_head('top')


def capped(height, objects):
    for _ in range(min(height, 4)):
        keep_at_head(obj=objects)
        move_head('top')
"""


def test_scores_penalise_wrong_extra_and_unsupported_placements() -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "tower", [(3,), (4,), (5,)], seed=31)
    defs = with_program({}, WRONG)
    right = verify(truth["tower"], {}, demos, tasks)
    assert right.scores == (1.0, 1.0, 1.0)
    sideways = verify(defs["tower"], {}, demos, tasks)
    assert all(s < 0.5 for s in sideways.scores[1:])  # only the first block is right
    assert verify(dataclasses.replace(defs["tall"], name="tower"), {}, demos, tasks).scores[0] < 1.0
    assert verify(dataclasses.replace(defs["floating"], name="tower"), {}, demos, tasks).scores == (
        0.0,
        0.0,
        0.0,
    )
    capped = verify(dataclasses.replace(defs["capped"], name="tower"), {}, demos, tasks)
    assert capped.scores[:2] == (1.0, 1.0) and capped.scores[2] == 0.8
    assert capped.score == 1.0 and capped.mean_score < 1.0  # robust score forgives one bad demo


class ListProposer:
    """A stand-in for an LLM backend: fixed candidate texts."""

    def __init__(self, texts: list[str]) -> None:
        """Propose these texts in order."""
        self.texts = texts

    def propose(
        self, sketch_name: str, size_param_names: object, demos_with_plans: object, library: object
    ) -> Iterator[str]:
        """Yield the stored texts."""
        yield from self.texts


def test_any_proposer_goes_through_validation_and_verification() -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "tower", [(3,), (4,)], seed=32)
    texts = [
        "import os",
        "def tower(n, objects):\n    undefined_concept(n, objects)\n",
        "def tower(n, objects):\n    for _ in range(n):\n        keep_at_head(obj=objects)\n        move_head('right')\n",
        "def tower(n, objects):\n    for _ in range(n):\n        keep_at_head(obj=objects)\n        move_head('top')\n",
    ]
    result = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer(texts))
    assert result.candidates_tried == 4 and result.candidates_valid == 2
    assert result.passed and "top" in result.best.source and result.best.proposal_index == 4
    assert validate(texts[1], "tower", {}, 0) is None


def test_nothing_valid_is_reported_not_raised() -> None:
    truth = gt()
    demos, tasks = make_demos(truth, "tower", [(3,)], seed=33)
    result = generalize("tower", demos, [[]], {}, tasks, proposer=ListProposer(["def tower(:"]))
    assert result.best is None and not result.passed and result.reason


def test_unit_macros_and_keeps_are_interchangeable_in_plans() -> None:
    truth = gt()
    lib = {k: truth[k] for k in ("row", "column", "tower", "inverted_row")}
    demos, tasks = make_demos(truth, "staircase", [(3,), (4,), (5,)], seed=34)
    plans = []
    for t in tasks:
        plan = oracle_plans(truth, "staircase", t.sizes, ("tower",))[0]
        acts = (KeepAtHead(),) + plan.actions[1:] if t.sizes == (4,) else plan.actions  # keep for tower(1)
        acts = tuple(MakeConcept("column", 1) if a == MakeConcept("tower", 1) else a for a in acts)
        plans.append([dataclasses.replace(plan, actions=acts)])
    result = generalize("staircase", demos, plans, lib, tasks)
    assert result.passed and result.best.concept.calls() == {"tower"}, result.best.source
    assert program_accuracy(result.best.concept, lib, truth["staircase"], truth).accuracy == 1.0


def test_program_accuracy_reports_per_size() -> None:
    truth = gt()
    assert program_accuracy(truth["pyramid"], truth, truth["pyramid"], truth).accuracy == 1.0
    capped = dataclasses.replace(with_program({}, WRONG)["capped"], name="tower")
    report = program_accuracy(capped, {}, truth["tower"], truth, sizes=range(1, 11))
    assert report.accuracy == 0.4 and report.failed_sizes == tuple((s,) for s in range(5, 11))
    assert report.per_size[5].missing == ((0, 0, 4), (0, 0, 5))

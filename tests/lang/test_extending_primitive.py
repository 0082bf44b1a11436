"""docs/extending.md, "A primitive": a primitive defined here, outside the package, registered from its
one table row, demonstrated by the interpreter running a program that calls it, learned from three
demonstrations through the normal path (sketch -> plan -> generalize, as `spg learn` does; the
planner plans with the new action) and the learned program executed at a size never shown."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import pytest

from spg.core.types import Direction
from spg.demos.episode import layout_for, run_lattice_episode
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import TaskSpec
from spg.lang import ProgramError, parse_call, parse_program
from spg.lang.planning import AbstractPlanner, Planning
from spg.lang.primitives import (
    PRIMITIVES_BY_NAME,
    Primitive,
    PrimitiveError,
    primitive_table,
    register_primitive,
    registered_primitive,
)
from spg.library import Library
from spg.library.learner import LearnConfig, learn_concept
from spg.plan.api import PlanConfig


@dataclass(frozen=True)
class KeepPair:
    """keep_pair(objects): the set's next two objects at the head, the second on top of the first."""

    def __str__(self) -> str:
        return "keep_pair(objects)"


def _keep_pair(it: Any, obj: Any) -> None:
    """Two keep_at_head, the second one cell up; the head ends where it started."""
    keep, head = PRIMITIVES_BY_NAME["keep_at_head"].impl, it.head
    keep(it, obj)
    it.head = it.builder.move_head(head, Direction.TOP)
    keep(it, obj)
    it.head = head


def _pair_transition(model: AbstractPlanner, state: Any, action: Any) -> Any:
    """The head cell and the one above it, in that order (None when either is impossible)."""
    return model.place(state, ((0, 0, 0), (0, 0, 1)), action)


KEEP_PAIR = Primitive(
    "keep_pair",
    ("obj",),
    _keep_pair,
    MappingProxyType({"objects": "obj"}),
    "place the set's next two objects at the head, one on the other",
    planning=Planning(KeepPair, (KeepPair(),), _pair_transition, places=True),
)

PAIRS = """
def pairs(n, objects):
    for i in range(n):
        keep_pair(obj=objects)
        move_head('right')
        move_head('right')
"""


def _built(concepts: dict[str, Any], call: str) -> list[tuple[float, float, float]]:
    layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(1))
    run = run_lattice_episode(concepts, call, layout)
    assert run.error == ""
    return sorted(tuple(round(v, 3) for v in p.final) for p in run.trace.placements)  # type: ignore[misc]


def test_a_registered_primitive_is_demonstrated_learned_and_executed() -> None:
    with registered_primitive(KEEP_PAIR):
        gold = {c.name: c for c in parse_program(PAIRS)}
        demos = [
            lattice_demo(
                gold, TaskSpec("pairs", (n,), "red", "cube"), np.random.default_rng([5, n]), program="pairs"
            )
            for n in (2, 3, 4)
        ]
        assert [len(d.keyframes) - 1 for d in demos] == [4, 6, 8]  # two blocks per keep_pair
        outcome = learn_concept(demos, Library(), LearnConfig(PlanConfig(expansions=1000)))
        learned = outcome.entry.concept
        assert outcome.score == pytest.approx(1.0, abs=0.01)
        assert "keep_pair" in learned.source, (
            learned.source
        )  # planned with, and written back as, the new action
        call = "pairs(6, filter('red', 'cube'))"
        shown = _built(gold, call)
        assert len(shown) == 12 and len({(x, y) for x, y, _ in shown}) == 6  # six columns of two
        assert _built({"pairs": learned}, call) == shown
    assert "keep_pair" not in PRIMITIVES_BY_NAME  # the with-block leaves no trace
    with pytest.raises(ProgramError, match="unknown function 'keep_pair'"):
        parse_program(PAIRS)


def test_a_planned_primitive_without_a_transition_is_refused_at_registration() -> None:
    before = primitive_table()
    no_transition = Primitive(
        "keep_pair", ("obj",), _keep_pair, doc="two blocks", planning=Planning(KeepPair, (KeepPair(),))
    )
    with pytest.raises(
        PrimitiveError, match="'keep_pair': planned as KeepPair but has no abstract transition"
    ):
        register_primitive(no_transition)
    assert primitive_table() == before


@pytest.mark.parametrize(
    ("row", "message"),
    [
        (Primitive("move_head", (), _keep_pair), "the name is taken"),
        (Primitive("range", (), _keep_pair), "the name is taken"),
        (
            Primitive("keep_pair", ("obj",), _keep_pair, planning=Planning(KeepPair, (), _pair_transition)),
            "instances is empty",
        ),
        (
            Primitive(
                "keep_pair",
                ("obj",),
                _keep_pair,
                planning=Planning(KeepPair, (KeepPair(),), _pair_transition, policy=True),
            ),
            "policy=True is for the built-in primitives only",
        ),
        (
            Primitive(
                "twice", ("obj",), _keep_pair, planning=Planning(KeepPair, (KeepPair(),), _pair_transition)
            ),
            "whose str\\(\\) calls twice",
        ),
    ],
    ids=["primitive-name", "builtin-name", "no-instances", "policy", "str-not-a-call"],
)
def test_an_incomplete_or_colliding_row_is_refused(row: Primitive, message: str) -> None:
    before = primitive_table()
    with pytest.raises(PrimitiveError, match=message):
        register_primitive(row)
    assert primitive_table() == before


def test_the_context_manager_unregisters_after_an_error() -> None:
    with pytest.raises(RuntimeError), registered_primitive(KEEP_PAIR):
        assert PRIMITIVES_BY_NAME["keep_pair"] is KEEP_PAIR
        raise RuntimeError("inside")
    assert "keep_pair" not in PRIMITIVES_BY_NAME
    with pytest.raises(PrimitiveError, match="built-in primitive cannot be unregistered"):
        from spg.lang.primitives import unregister_primitive

        unregister_primitive("move_head")

"""The primitive table (spg.lang.primitives.PRIMITIVE_TABLE) says everything a primitive needs, and
this test holds every row to it (docs/extending.md, "A primitive"):

- a primitive the planner plans names its action class, which is in spg.core.types.Action, prints
  as a call of the primitive, and that call runs in a program;
- the abstract model (spg.plan.abstract_model) has a transition for the action;
- the synthesiser turns it into a token (spg.generalize.tokens) and writes its statement
  (spg.generalize.emit);
- pi may propose it (spg.core.movers.POLICY_ACTIONS) exactly when the row says so;
- and every planned action but a macro call is some row's action.
"""

from __future__ import annotations

import dataclasses
import enum
import inspect
import typing

import numpy as np
import pytest

import spg.generalize.emit as emit
from spg.core.movers import POLICY_ACTIONS
from spg.core.types import Action, KeepAtHead, MakeConcept, StoreHead
from spg.demos.episode import layout_for, run_lattice_episode
from spg.generalize.tokens import canonical_tokens
from spg.lang import parse_call, parse_program
from spg.lang.primitives import PRIMITIVE_TABLE, Primitive
from spg.plan.abstract_model import AbstractModel

PLANNED = [p for p in PRIMITIVE_TABLE if p.action is not None]


def example(p: Primitive) -> Action:
    """An instance of the primitive's action: each enum field its first member."""
    assert p.action is not None
    hints = typing.get_type_hints(p.action)
    args = {
        f.name: next(iter(hints[f.name]))
        for f in dataclasses.fields(p.action)
        if isinstance(hints[f.name], type) and issubclass(hints[f.name], enum.Enum)
    }
    return p.action(**args)


@pytest.mark.parametrize("p", PLANNED, ids=[p.name for p in PLANNED])
def test_every_planned_primitive_has_an_action_a_transition_a_token_and_an_emission(p):
    action = example(p)
    assert type(action) in typing.get_args(Action)
    text = str(action)
    assert text.startswith(f"{p.name}(")
    # its text is program text: it runs (between two placements, after a store_head)
    source = (
        "def probe(n, objects):\n    keep_at_head(obj=objects)\n    store_head()\n"
        f"    {text}\n    keep_at_head(obj=objects)\n"
    )
    concepts = {c.name: c for c in parse_program(source)}
    call = "probe(1, filter('red', 'cube'))"
    run = run_lattice_episode(
        concepts, call, layout_for(concepts, parse_call(call, concepts), np.random.default_rng(0))
    )
    assert run.error == "" and p.name in " ".join(run.trace.steps)
    assert f"isinstance(action, {type(action).__name__})" in inspect.getsource(AbstractModel.apply)
    with_it = canonical_tokens([KeepAtHead(), StoreHead(), action, KeepAtHead()])
    assert with_it != canonical_tokens([KeepAtHead(), StoreHead(), KeepAtHead()])
    assert f"{p.name}(" in inspect.getsource(emit)
    assert any(type(a) is type(action) for a in POLICY_ACTIONS) == p.policy


def test_every_planned_action_is_a_primitive_or_a_macro_call():
    planned = {p.action for p in PLANNED}
    assert set(typing.get_args(Action)) - planned == {MakeConcept}

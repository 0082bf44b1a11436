"""The primitive table (spg.lang.primitives) says everything a primitive needs, and this test holds
every planned row to it by running it (docs/extending.md, "A primitive"):

- its action class is in spg.core.types.Action, every instance prints as a call of the primitive,
  and that call runs in a program;
- the abstract model (spg.plan.abstract_model) applies it through the row's transition, and it
  does what the interpreter does (a placing one fills cells, a head one moves or stacks the head);
- the synthesiser turns it into tokens (spg.generalize.tokens) and emission writes a program that
  calls it again (spg.generalize.emit);
- pi may propose it (spg.core.movers.POLICY_ACTIONS) exactly when the row says so;
- and every planned action but a macro call is some row's action.
"""

from __future__ import annotations

import typing

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.core.movers import POLICY_ACTIONS
from spg.core.types import Action, KeepAtHead, MakeConcept, MoveHead, StoreHead
from spg.demos.episode import layout_for, run_lattice_episode
from spg.demos.synthetic import lattice_demo
from spg.generalize.emit import emit
from spg.generalize.fit import generalise
from spg.generalize.tokens import canonical_tokens
from spg.ground.demonstration import TaskSpec
from spg.lang import parse_call, parse_program
from spg.lang.primitives import PRIMITIVE_TABLE, Primitive, planned, primitive_actions
from spg.plan.abstract_model import AbstractModel, State
from spg.plan.targets import DemoTargets

PLANNED = [p for p in PRIMITIVE_TABLE if p.planning is not None]
INSTANCES = [(p, a) for p in PLANNED for a in p.planning.instances]  # type: ignore[union-attr]


def _run(body: str) -> tuple[str, tuple[str, ...]]:
    concepts = {c.name: c for c in parse_program("def probe(n, objects):\n" + body)}
    call = "probe(1, filter('red', 'cube'))"
    run = run_lattice_episode(
        concepts, call, layout_for(concepts, parse_call(call, concepts), np.random.default_rng(0))
    )
    return run.error, run.trace.steps


def _model() -> AbstractModel:
    """The abstract model of a demonstration of a tower of three."""
    demo = lattice_demo(paper_concepts(), TaskSpec("tower", (3,), "red", "cube"), np.random.default_rng(0))
    return AbstractModel(DemoTargets.from_demo(demo), None)


@pytest.mark.parametrize(("p", "action"), INSTANCES, ids=[str(a) for _, a in INSTANCES])
def test_every_planned_instance_prints_as_a_call_that_runs(p: Primitive, action: Action) -> None:
    assert type(action) is p.action and type(action) in typing.get_args(Action)
    text = str(action)
    assert text.startswith(f"{p.name}(")
    error, steps = _run(
        f"    keep_at_head(obj=objects)\n    store_head()\n    {text}\n    keep_at_head(obj=objects)\n"
    )
    assert error == "" and any(s.startswith(p.name) for s in steps)


@pytest.mark.parametrize("p", PLANNED, ids=[p.name for p in PLANNED])
def test_every_planned_primitive_has_a_transition_tokens_and_an_emission(p: Primitive) -> None:
    plan = p.planning
    assert plan is not None and plan.transition is not None
    action = plan.instances[0]
    model = _model()
    stacked = model.apply(model.initial(), StoreHead())
    assert stacked is not None
    out = model.apply(stacked.state, action)  # the row's transition, found from the action
    assert out is not None and out.action == action
    assert bool(out.cells) == plan.places  # a placing primitive fills cells, a head one does not
    if not plan.places:
        assert (out.state.head, out.state.stack) != (stacked.state.head, stacked.state.stack)
    assert planned(action) is plan
    tokens = canonical_tokens([KeepAtHead(), StoreHead(), action, KeepAtHead()])
    assert tokens != canonical_tokens([KeepAtHead(), StoreHead(), KeepAtHead()])
    form = generalise([tokens], [(1,)])  # the plan's numbers fitted (one demonstration of size 1)
    assert form is not None
    source = emit("again", ("n",), form, [(1,)])
    error, steps = _run(source.split("\n", 1)[1])
    assert error == "" and any(s.startswith(p.name) for s in steps), source
    assert (p.name == "reset_head") == (out.state.stack == ())  # only reset_head pops the stored head


def test_pi_proposes_exactly_the_policy_rows_actions() -> None:
    policy = tuple(a for p in PLANNED if p.policy for a in p.planning.instances)  # type: ignore[union-attr]
    assert policy == POLICY_ACTIONS
    assert primitive_actions(pruned=True) == ()  # every built-in one is pi's or the head stack's


def test_every_planned_action_is_a_primitive_or_a_macro_call() -> None:
    planned_classes = {p.action for p in PLANNED}
    assert set(typing.get_args(Action)) - planned_classes == {MakeConcept}
    assert len(primitive_actions()) == 8 and MoveHead in planned_classes


def test_an_action_no_row_plans_is_refused_by_the_model_and_the_tokens() -> None:
    class Unknown:
        pass

    with pytest.raises(TypeError, match="unknown"):
        _model().apply(State((0, 0, 0), (), frozenset(), 0), Unknown())  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="unknown plan action"):
        canonical_tokens([Unknown()])  # type: ignore[list-item]

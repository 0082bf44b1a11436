"""What the planner and the synthesiser need of a primitive they plan with, carried by its table row.

A primitive's row in spg.lang.primitives holds a `Planning` when the planner may plan with it: the
grounded action class (spg.core.types), the grounded actions the search tries, the abstract
transition, the tokens the synthesiser folds a plan into, whether it places blocks, and whether pi
proposes it. The dispatch sites look the row up by the action's class
(`spg.lang.primitives.planned(action)`): `AbstractModel.apply` (spg.plan.abstract_model) calls
`transition`, MCTS (spg.plan.mcts) offers `instances`, `canonical_tokens` (spg.generalize.tokens)
calls `tokens`, and spg.generalize.emit writes the tokens back as statements.

The language layer cannot import the planner or the synthesiser (they are above it), so a
transition and a tokeniser receive them as arguments and speak to them through the two small
protocols below (`AbstractPlanner`, `TokenSink`), which the planner's model and the synthesiser's
canonicaliser implement.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Protocol

Offset = tuple[int, int, int]


class AbstractPlanner(Protocol):
    """What a transition may ask of the planner's abstract model (spg.plan.abstract_model).

    `state` and the returned outcome are the model's `State` and `Outcome | None` (None: invalid).
    """

    def move(self, state: Any, action: Any) -> Any:
        """move_head(action.direction) through the head mover."""
        ...

    def place(self, state: Any, offs: tuple[Offset, ...], action: Any) -> Any:
        """Fill the head-relative lattice cells `offs` in order (labelled `action`), head unchanged."""
        ...

    def keep(self, state: Any) -> Any:
        """keep_at_head: the next object into the head cell."""
        ...

    def store(self, state: Any) -> Any:
        """store_head: push the head."""
        ...

    def reset(self, state: Any) -> Any:
        """reset_head: pop the head."""
        ...


class TokenSink(Protocol):
    """What a tokeniser may write into the synthesiser's canonical token sequence (spg.generalize.tokens)."""

    def shift(self, unit: Offset) -> None:
        """Move the head by an integer lattice vector (consecutive shifts merge into one)."""
        ...

    def keep(self) -> None:
        """Place one block at the head."""
        ...

    def store(self) -> None:
        """Push the head."""
        ...

    def reset(self) -> None:
        """Pop the head."""
        ...

    def statement(self, text: str, places: bool) -> None:
        """A statement written as is (`text`, a call of the primitive); `places`: it places blocks."""
        ...


Transition = Callable[[AbstractPlanner, Any, Any], Any]
"""(model: AbstractPlanner, state, action) -> the model's Outcome, or None when the action is invalid."""
Tokeniser = Callable[[TokenSink, Any], None]
"""(sink, action) -> None: what the action is in the synthesiser's tokens."""


@dataclass(frozen=True)
class Planning:
    """How the planner plans a primitive and the synthesiser writes it back.

    action: the grounded action class; a frozen dataclass whose `str()` is the primitive's call in
    program text (`move_head('top')`). instances: the grounded actions the search tries (A_p).
    transition: what an action does to the planner's lattice state (see `Transition`); required,
    registration refuses a row without one. tokens: how a plan's action becomes tokens; None writes
    it as its own statement (`str(action)`), which emission writes back verbatim. places: whether
    it places blocks (a plan may end with it; trailing non-placing steps are dropped).
    policy: pi may propose it (its instances are spg.core.movers.POLICY_ACTIONS, which the neural
    policy's output layer follows). pruned_offer: with pi pruning (search variants `+p`), offer
    the instances at every step beside pi's proposal (a primitive pi does not know is not pruned
    away); False for pi's own primitives and for store/reset, which `MCTS.head_stack` offers
    where they matter.
    """

    action: type
    instances: tuple[Any, ...]
    transition: Transition | None = None
    tokens: Tokeniser | None = None
    places: bool = False
    policy: bool = False
    pruned_offer: bool = True


def move_transition(model: AbstractPlanner, state: Any, action: Any) -> Any:
    """move_head: the head mover's step, snapped to a cell."""
    return model.move(state, action)


def keep_transition(model: AbstractPlanner, state: Any, action: Any) -> Any:
    """keep_at_head: the next object into the head cell."""
    return model.keep(state)


def store_transition(model: AbstractPlanner, state: Any, action: Any) -> Any:
    """store_head: push the head."""
    return model.store(state)


def reset_transition(model: AbstractPlanner, state: Any, action: Any) -> Any:
    """reset_head: pop the head."""
    return model.reset(state)


def move_tokens(sink: TokenSink, action: Any) -> None:
    """move_head: a unit shift (runs of them merge into a net shift)."""
    sink.shift(action.direction.unit)


def keep_tokens(sink: TokenSink, action: Any) -> None:
    """keep_at_head: a keep."""
    sink.keep()


def store_tokens(sink: TokenSink, action: Any) -> None:
    """store_head: a store."""
    sink.store()


def reset_tokens(sink: TokenSink, action: Any) -> None:
    """reset_head: a reset."""
    sink.reset()

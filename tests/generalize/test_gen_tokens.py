"""Canonical plan tokens and loop compression."""

from __future__ import annotations

from spg.core.types import Direction, KeepAtHead, MakeConcept, MoveHead, Plan, ResetHead, StoreHead
from spg.generalize.fit import fit_affine, single_guess
from spg.generalize.forms import Loop, compressions, form_shape, lift, roll_all
from spg.generalize.tokens import (
    KEEP,
    Tok,
    call_tok,
    canonical_tokens,
    shift_tok,
    token_variants,
    unit_concepts,
)

from .helpers import gt

R, L, T, F, B = (
    MoveHead(d) for d in (Direction.RIGHT, Direction.LEFT, Direction.TOP, Direction.FRONT, Direction.BACK)
)
K = KeepAtHead()


def plan(*actions: object) -> Plan:
    """A plan from actions."""
    return Plan(tuple(actions), 0.0)  # type: ignore[arg-type]


def test_moves_merge_into_net_shifts_in_any_order() -> None:
    a = canonical_tokens(plan(MakeConcept("row", 5), T, R, MakeConcept("row", 3)))
    b = canonical_tokens(plan(MakeConcept("row", 5), R, T, MakeConcept("row", 3)))
    assert a == b == (call_tok("row", (5,)), shift_tok((1, 0, 1)), call_tok("row", (3,)))


def test_trailing_and_cancelled_moves_are_dropped() -> None:
    assert canonical_tokens(plan(K, R, L, T, K, T, R)) == (Tok(KEEP), shift_tok((0, 0, 1)), Tok(KEEP))


def test_moves_before_reset_are_irrelevant() -> None:
    toks = canonical_tokens(plan(StoreHead(), K, R, ResetHead(), T, K))
    assert [t.kind for t in toks] == ["store", "keep", "reset", "shift", "keep"]


def test_tower_from_primitives_rolls_into_one_loop() -> None:
    toks = canonical_tokens(plan(K, T, K, T, K))
    rolled = roll_all(toks, 2)
    assert len(rolled) == 1 and isinstance(rolled[0], Loop)
    assert rolled[0].count == (3,) and rolled[0].omit == 1


def test_call_sizes_become_affine_in_the_loop_index() -> None:
    toks = canonical_tokens(
        plan(MakeConcept("tower", 1), R, MakeConcept("tower", 2), R, MakeConcept("tower", 3))
    )
    (loop,) = roll_all(toks, 2)
    assert isinstance(loop, Loop) and loop.body[0].fields == ((1, 1),)


def test_nested_loops_for_a_primitive_pyramid() -> None:
    # rows of 5, 3 and 1 blocks, moving back to the left end one level up between them
    acts = [K, R, K, R, K, R, K, R, K, L, L, L, T, K, R, K, R, K, L, T, K]
    forms = compressions(canonical_tokens(plan(*acts)))
    top = [f for f in forms if len(f) == 1 and isinstance(f[0], Loop)]
    assert top, forms[:3]
    outer = top[0][0]
    assert outer.count == (3,)
    inner = outer.body[0]
    assert isinstance(inner, Loop) and inner.count == (5, -2)


def test_lift_reads_a_lone_keep_as_a_one_iteration_loop() -> None:
    toks = canonical_tokens(plan(K, R, K, R, K, L, T, K))
    rolled = roll_all(toks, 2)
    lifted = lift(rolled)
    assert form_shape(lifted)[0] == form_shape(lifted)[2]


def test_unit_concepts_and_variants() -> None:
    lib = {k: v for k, v in gt().items() if k in ("row", "tower", "staircase", "x")}
    units = unit_concepts(lib)
    assert {"row", "tower", "staircase"} <= units and "x" not in units
    toks = (call_tok("row", (1,)), shift_tok((0, 0, 1)), Tok(KEEP))
    variants = token_variants(toks, units)
    assert (Tok(KEEP), shift_tok((0, 0, 1)), Tok(KEEP)) in variants
    assert (call_tok("row", (1,)), shift_tok((0, 0, 1)), call_tok("row", (1,))) in variants


def test_affine_fits() -> None:
    assert fit_affine([3, 4, 5], [(3,), (4,), (5,)]) == (0, 1)
    assert fit_affine([5, 7, 9], [(3,), (4,), (5,)]) == (-1, 2)
    assert fit_affine([3, 4, 4], [(3,), (4,), (5,)]) is None
    assert fit_affine([2, 3, 4], [(3, 2), (4, 3), (2, 4)]) == (0, 0, 1)
    assert (
        single_guess(4, (4,)) == (0, 1)
        and single_guess(1, (4,)) == (1, 0)
        and single_guess(7, (4,)) == (-1, 2)
    )

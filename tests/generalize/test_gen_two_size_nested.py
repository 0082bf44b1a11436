"""Issue 26: a two-size concept over a learned macro inside store/reset, from three size pairs.

Demonstrations whose size pairs pin both counts must be learned as the loop over the second size
(building the right cells at every unseen size pair); demonstrations in which a size never varies
must be refused, naming that size; neither is ever stored as a constant-count fit. Each test
expects one outcome.
"""

from __future__ import annotations

import itertools
from typing import Iterator

import pytest

from spg.generalize import GeneralizeResult, generalize
from spg.generalize.forms import Loop, compressions
from spg.generalize.guard import GuardConfig, build_at
from spg.generalize.tokens import CALL, Lin, Tok, canonical_tokens
from spg.lang import ConceptDef

from .helpers import gt, make_demos, oracle_plans, with_program

SOURCE = """
def slab(w, d, objects):
    for _ in range(d):
        store_head()
        row(w, objects)
        reset_head()
        move_head('front')


def fence(w, h, objects):
    for _ in range(w):
        store_head()
        tower(h, objects)
        reset_head()
        move_head('right')
"""
MACRO = {"slab": "row", "fence": "tower"}


@pytest.fixture(scope="module")
def truth() -> dict[str, ConceptDef]:
    """The paper's concepts plus the two two-size concepts."""
    return with_program(gt(), SOURCE)


def _learn(
    truth: dict[str, ConceptDef], name: str, sizes: list[tuple[int, int]]
) -> tuple[GeneralizeResult, dict[str, ConceptDef]]:
    lib = {MACRO[name]: truth[MACRO[name]]}
    demos, tasks = make_demos(truth, name, sizes, seed=1)
    plans = [oracle_plans(truth, name, t.sizes, (MACRO[name],)) for t in tasks]
    return generalize(name, demos, plans, lib, tasks, size_params=("w", "d")), lib


def test_a_loop_of_two_whose_last_iteration_drops_reset_and_shift_is_rolled(
    truth: dict[str, ConceptDef],
) -> None:
    """Two rows: store row reset shift store row (the last reset and shift do nothing)."""
    (plan, *_) = oracle_plans(truth, "slab", (3, 2), ("row",))
    forms = compressions(canonical_tokens(plan))
    loops = [f[0] for f in forms if len(f) == 1 and isinstance(f[0], Loop)]
    assert loops and loops[0].count == Lin(2) and loops[0].omit == 2, forms[:3]


@pytest.mark.parametrize(
    ("name", "sizes"),
    [("slab", [(2, 3), (3, 2), (3, 3)]), ("fence", [(3, 2), (2, 3), (3, 3)])],
)
def test_pairs_that_pin_both_counts_learn_the_loop_over_the_second_size(
    truth: dict[str, ConceptDef], name: str, sizes: list[tuple[int, int]]
) -> None:
    """One demonstration two deep: before the fix only the constant loop of 3 fitted the others."""
    result, lib = _learn(truth, name, sizes)
    assert result.passed and result.best is not None and result.best.concept is not None, result.reason
    assert "range(3)" not in result.best.source, result.best.source
    cfg = GuardConfig()
    for sz in itertools.product(range(1, 6), repeat=2):
        got = build_at(result.best.concept, lib, sz, cfg)
        want = build_at(truth[name], lib, sz, cfg)
        assert got.cells == want.cells, (sz, got.blocks, want.blocks, result.best.source)


def test_a_depth_that_never_varies_is_refused_asking_for_another_depth(truth: dict[str, ConceptDef]) -> None:
    """Every slab three rows deep: the constant loop of 3 reproduces them all, and is refused."""
    result, _ = _learn(truth, "slab", [(2, 3), (3, 3), (4, 3)])
    assert not result.passed and result.best is not None
    assert "range(3)" in result.best.source, result.best.source  # the fit the guard refused
    assert "every demonstration has d=3" in result.reason, result.reason
    assert "demonstrate slab at w=2, d=2 (the best program builds 6 blocks there)" in result.reason


def test_a_width_that_never_varies_is_refused_asking_for_another_width(truth: dict[str, ConceptDef]) -> None:
    """Every fence two towers wide: ask for one tower (one below the width every one had)."""
    result, _ = _learn(truth, "fence", [(2, 2), (2, 3), (2, 4)])
    assert not result.passed
    assert "every demonstration has w=2" in result.reason, result.reason
    assert "demonstrate fence at w=1, d=2 (the best program builds 4 blocks there)" in result.reason


def test_a_depth_of_one_in_every_demonstration_asks_for_depth_two(truth: dict[str, ConceptDef]) -> None:
    result, _ = _learn(truth, "slab", [(2, 1), (3, 1), (4, 1)])
    assert not result.passed
    assert "every demonstration has d=1" in result.reason, result.reason
    assert "demonstrate slab at w=2, d=2 (the best program builds 2 blocks there)" in result.reason


def test_a_refusal_where_every_size_varied_names_no_unvaried_size(truth: dict[str, ConceptDef]) -> None:
    """A capped program that the guard refuses: both sizes varied, nothing to ask about them."""
    lib = {"row": truth["row"]}
    demos, tasks = make_demos(truth, "slab", [(2, 3), (3, 2)], seed=1)
    capped = (
        "def slab(w, d, objects):\n    for _ in range(min(d, 3)):\n        store_head()\n"
        "        row(w, objects)\n        reset_head()\n        move_head('front')\n"
    )
    result = generalize(
        "slab", demos, [[], []], lib, tasks, proposer=_Fixed([capped]), size_params=("w", "d")
    )
    assert not result.passed and result.rejected_by_guard == 1, result.reason
    assert result.guard is not None and "no more than" in result.guard.reason
    assert result.reason.endswith(f"(the best one at {result.guard.reason})"), result.reason  # nothing added


class _Fixed:
    """Fixed candidate texts, in order."""

    def __init__(self, texts: list[str]) -> None:
        self.texts = texts

    def propose(self, sketch_name: object, names: object, demos: object, library: object) -> Iterator[str]:
        yield from self.texts


def test_sizes_equal_in_every_demonstration_are_refused_asking_to_tell_them_apart(
    truth: dict[str, ConceptDef],
) -> None:
    result, _ = _learn(truth, "slab", [(2, 2), (3, 3), (4, 4)])
    assert not result.passed
    assert "every demonstration has w = d" in result.reason, result.reason
    assert "demonstrate slab at w=2, d=3" in result.reason, result.reason


def test_a_varied_pair_names_no_unvaried_size(truth: dict[str, ConceptDef]) -> None:
    """The unvaried-size sentence is only for unvaried sizes: a learned slab has no reason at all."""
    result, _ = _learn(truth, "slab", [(2, 3), (3, 2), (4, 2)])
    assert result.passed and result.reason == "", result.reason


def test_a_two_block_tower_rolls_into_a_loop_of_two() -> None:
    """keep shift keep: period 2 in three tokens (the last iteration drops its shift)."""
    (plan, *_) = oracle_plans(gt(), "tower", (2,), ())
    forms = compressions(canonical_tokens(plan))
    loops = [f[0] for f in forms if len(f) == 1 and isinstance(f[0], Loop)]
    assert loops and loops[0].count == Lin(2) and loops[0].omit == 1, forms[:3]


def test_calls_one_after_another_roll_with_period_one() -> None:
    """Three calls with no move between them: one loop whose call size follows the index."""
    toks = tuple(Tok(CALL, "row", (Lin(k),)) for k in (1, 2, 3))
    forms = compressions(toks)
    assert (Loop(Lin(3), (Tok(CALL, "row", (Lin(1, (1,)),)),)),) in forms, forms

"""More concepts never make a learnable concept unlearnable (issue 27).

Beside the paper's 15 concepts plus 1 000 synthetic ones (spg.library.synthetic: loops of small
towers and rows, walls, castle-like sequences; many fit parts of the demonstrations, so the
search's macro budget has to choose), every concept learned beside the 15 alone is still learned.
"""

from __future__ import annotations

import pytest

from spg.eval.reference import paper_library
from spg.library.learner import learn_concept
from spg.library.synthetic import scale_demos, with_synthetic
from spg.plan.relevance import FAMILIES, MACRO_BUDGET, Fitting, MacroChoice, choose

CONCEPTS = ("castle", "staircase", "pyramid")


@pytest.fixture(scope="module")
def libraries():
    base = paper_library("I")
    return base, with_synthetic(base, 1000)


@pytest.mark.parametrize("concept", CONCEPTS)
def test_learnable_beside_15_stays_learnable_beside_1000_more(concept, libraries):
    base, large = libraries
    demos = scale_demos(concept)
    small = learn_concept(demos, base)  # the premise: learnable beside the 15
    big = learn_concept(demos, large)
    assert small.score >= 0.9 and big.score >= 0.9
    assert big.entry.name == concept
    # the large library really competed: more macros fitted than the search is offered
    assert any(p.macros_cut for p in big.plans)
    assert any(n.startswith("syn_") for p in big.plans for n in p.offered)


def _fit(name: str, order: int, reuse: int, coverage: int) -> Fitting:
    return Fitting(name, order, reuse, coverage)


def test_the_budget_keeps_building_blocks_then_coverage_or_age():
    found = [_fit("tower", 0, 40, 3), _fit("pyramid", 1, 0, 4)] + [
        _fit(f"syn_{k}", 2 + k, 0, 9) for k in range(30)
    ]
    names, cut = choose(found, MacroChoice("library", 4))
    assert cut and names == ("tower", "syn_0", "syn_1", "syn_2")
    names, cut = choose(found, MacroChoice("vocabulary", 4))
    assert cut and names == ("tower", "pyramid", "syn_0", "syn_1")
    assert choose(found[:3], MacroChoice("library", 4)) == (("tower", "pyramid", "syn_0"), False)
    assert FAMILIES == ("library", "vocabulary") and MACRO_BUDGET >= 15


def test_the_next_family_only_when_the_budget_chose_and_the_scope_closes_over_calls():
    from spg.core.types import MakeConcept, Plan
    from spg.plan.api import PlanResult
    from spg.plan.scope import next_family, planning_scope

    def result(cut: bool, offered: tuple[str, ...], plan: Plan | None = None) -> PlanResult:
        plans = (plan,) if plan else ()
        return PlanResult(plans, 0, 0.0, "", True, "pruned", 0, offered, cut)

    assert next_family([result(False, ("tower",))], "library") is None  # every family is the same
    assert next_family([result(True, ("tower",))], "library") == "vocabulary"
    assert next_family([result(True, ("tower",))], "vocabulary") is None  # the last one
    lib = paper_library("I").concepts()
    plan = Plan((MakeConcept("arch_bridge", 2),), 4.0, 4, 4)
    scope = planning_scope(lib, [result(True, ("row",), plan)])
    assert list(scope) == ["row", "tower", "staircase", "inverted_staircase", "arch_bridge"]

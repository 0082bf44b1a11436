"""Every registered search variant plans a tower demonstration with the library learned before it.

A variant registered in spg.plan.variants.SEARCH_VARIANTS is run here without a test of its own;
its flags decide what it may use (macros, pruning, a tree), the plan must explain the demonstration.
"""

from __future__ import annotations

import pytest

from spg.plan import PlanConfig, plan_demonstration
from spg.plan.variants import SEARCH_VARIANTS


@pytest.mark.parametrize("name", SEARCH_VARIANTS.names())
def test_every_variant_explains_a_tower(name, make_demo, library):
    lib, table = library("tower")
    demo = make_demo("tower", 3, seed=2)
    result = plan_demonstration(demo, lib, PlanConfig(variant=name, k=3, expansions=2000), macros=table)
    assert result.variant == name and result.plans
    assert result.explained, result.verdict
    variant = SEARCH_VARIANTS.get(name)
    if not variant.tree:
        assert len(result.plans) == 1
    if not variant.macros:
        assert all(type(a).__name__ != "MakeConcept" for a in result.plans[0].actions)

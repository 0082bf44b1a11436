"""Plug-ins by name: search variants drive the search by their flags, the default policy comes from
the policy registry, PlanConfig carries every SearchConfig field, the proposer registry builds."""

from __future__ import annotations

import dataclasses

import pytest

from spg.cli.options import UsageError, check_variant
from spg.core.registry import UnknownNameError
from spg.core.types import Direction
from spg.generalize.proposer import PROPOSERS, ProposerOptions, SymbolicProposer
from spg.plan import PlanConfig, SearchConfig, plan_demonstration
from spg.plan.part_registry import HEAD_MOVERS, POLICIES, PartsContext
from spg.plan.pruning import OraclePolicyStandIn
from spg.plan.variants import SEARCH_VARIANTS, SearchVariant


def test_plan_config_hands_every_search_field_to_the_search():
    search_fields = [f.name for f in dataclasses.fields(SearchConfig)]
    plan_fields = {f.name: f for f in dataclasses.fields(PlanConfig)}
    assert set(search_fields) <= set(plan_fields)
    assert all(plan_fields[n].default == getattr(SearchConfig(), n) for n in search_fields)
    changed = SearchConfig(
        variant="mcts+l-p", expansions=7, gamma=0.5, ucb_c=1.1, seed=3, extra_expansions=9, max_idle=4
    )
    assert PlanConfig(**dataclasses.asdict(changed)).search() == changed


def test_a_registered_variant_is_accepted_and_its_flags_drive_the_search(monkeypatch, make_demo, library):
    lib, table = library("staircase")
    demo = make_demo("staircase", 3, seed=1)
    with pytest.raises(UnknownNameError):
        SearchConfig(variant="greedy+l")
    monkeypatch.setitem(
        SEARCH_VARIANTS._items, "greedy+l", SearchVariant("greedy+l", macros=True, pruned=True, tree=False)
    )
    assert check_variant("GREEDY+L") == "greedy+l"
    tree = plan_demonstration(demo, lib, PlanConfig(variant="mcts+l+p", k=5), macros=table)
    greedy = plan_demonstration(demo, lib, PlanConfig(variant="greedy+l", k=5), macros=table)
    assert len(tree.plans) > 1 and len(greedy.plans) == 1 and greedy.variant == "greedy+l"
    monkeypatch.undo()
    with pytest.raises(UsageError, match="--search: unknown variant 'greedy\\+l'"):
        check_variant("greedy+l")


def test_the_default_policy_is_built_from_the_registry_for_the_demo_edge(monkeypatch, make_demo, library):
    lib, table = library("staircase")
    demo = make_demo("staircase", 3, seed=1)
    seen: list[PartsContext] = []
    real = POLICIES.get("oracle-stand-in")

    def spy(ctx: PartsContext):
        seen.append(ctx)
        return real(ctx)

    monkeypatch.setitem(POLICIES._items, "oracle-stand-in", spy)
    result = plan_demonstration(demo, lib, PlanConfig(), macros=table)
    assert result.explained and len(seen) == 1 and seen[0].world.edge == demo.edge


def test_the_parts_and_proposer_registries_build_their_plug_ins():
    import spg.neural.planner_modules  # noqa: F401  (registers the neural parts)

    assert {"analytic", "neural"} <= set(HEAD_MOVERS.names()) and {"oracle-stand-in", "neural"} <= set(
        POLICIES.names()
    )
    ctx = PartsContext()
    assert HEAD_MOVERS.get("analytic")(ctx).move((0.0, 0.0, 0.0), Direction.RIGHT) == pytest.approx(
        (0.05, 0.0, 0.0)
    )
    assert isinstance(POLICIES.get("oracle-stand-in")(ctx), OraclePolicyStandIn)
    proposer = PROPOSERS.get("symbolic")(ProposerOptions(edge=0.07))
    assert isinstance(proposer, SymbolicProposer) and proposer.edge == 0.07

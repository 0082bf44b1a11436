"""Every curriculum concept, sizes 3-5: the best mcts+l+p plan rebuilds the demo and is modular."""

from __future__ import annotations

import pytest

from spg.concepts import CURRICULUM, SIMPLE_CONCEPTS
from spg.plan import PlanConfig, plan_demonstration

from .conftest import macros_of, rebuild_sims

SIZES = (3, 4, 5)
SEEDS = (0, 1)
DIAGONALS = {"diagonal_45", "diagonal_135", "diagonal_225", "diagonal_315"}
SIDES = {"row", "column", "inverted_row", "inverted_column"}


def expected_modularity(concept: str, n: int, macros: list[tuple[str, int]]) -> bool:
    """Whether the macros used are the modular decomposition we expect for this concept."""
    names = [c for c, _ in macros]
    if concept in ("staircase", "inverted_staircase"):
        return macros == [("tower", i) for i in range(1, n + 1)]
    if concept == "pyramid":
        return macros == [("row", 2 * (n - i) - 1) for i in range(n)]
    if concept == "arch_bridge":
        return macros == [("staircase", n), ("inverted_staircase", n)]
    if concept == "boundary":
        return len(macros) == 4 and set(names) == SIDES and all(s == n - 1 for _, s in macros)
    if concept == "x":
        return len(macros) == 4 and set(names) == DIAGONALS and all(s == n for _, s in macros)
    return True


@pytest.mark.parametrize("concept", CURRICULUM)
def test_best_plan_rebuilds_and_is_modular(concept, make_demo, library):
    lib, table = library(concept)
    for size in SIZES:
        for seed in SEEDS:
            demo = make_demo(concept, size, seed)
            result = plan_demonstration(demo, lib, PlanConfig(seed=seed), macros=table)
            best = result.best
            assert result.explained, (concept, size, seed, result.verdict)
            assert best.placements_matched == best.placements_expected == len(demo.keyframes) - 1
            sims = rebuild_sims(demo, lib, best)
            assert sims is not None and len(sims) == best.placements_expected
            assert min(sims) >= 0.95, (concept, size, seed, str(best))
            assert abs(best.reward - sum(sims)) < 1e-6
            assert expected_modularity(concept, size, macros_of(best)), (concept, size, seed, str(best))
            assert result.expansions <= PlanConfig().expansions + 64


@pytest.mark.parametrize("concept", SIMPLE_CONCEPTS)
def test_primitives_alone_rebuild_simple_concepts(concept, make_demo):
    for size in SIZES:
        demo = make_demo(concept, size, seed=7)
        result = plan_demonstration(demo, {}, PlanConfig())
        assert result.explained, (concept, size, result.verdict)
        assert macros_of(result.best) == []
        sims = rebuild_sims(demo, {}, result.best)
        assert sims is not None and min(sims) >= 0.95


@pytest.mark.parametrize("variant", ["mcts+l-p", "mcts-l+p"])
def test_other_variants_rebuild_a_tower(variant, make_demo):
    demo = make_demo("tower", 4, seed=3)
    result = plan_demonstration(demo, {}, PlanConfig(variant=variant))
    assert result.explained and result.variant == variant
    assert [str(a) for a in result.best.actions].count("keep_at_head(objects)") == 4

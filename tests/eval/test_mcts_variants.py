"""MCTS variants curve on exact lattice demonstrations, analytic move_head and policy (fast)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from spg.concepts import CURRICULUM
from spg.eval.mcts_variants import (
    CurvePoint,
    VariantsConfig,
    VariantsCurve,
    first_budget_at_best,
    plot_curve,
    summary_rows,
)
from spg.pipeline.report import ExtraSection
from spg.pipeline.sections.mcts_variants import mcts_variants_section
from tests.library.conftest import write_lattice_dataset

BUDGETS = (10, 100, 1000)


@pytest.fixture(scope="module")
def curve(tmp_path_factory) -> VariantsCurve:
    """One curve: three variants x three budgets over the whole curriculum of Dataset I."""
    from spg.eval.mcts_variants import variants_curve

    root = write_lattice_dataset(tmp_path_factory.mktemp("variants"), "I")
    return variants_curve(root, VariantsConfig(budgets=BUDGETS), progress=False)


def _acc(curve: VariantsCurve, variant: str) -> dict[int, float]:
    return {p.budget: p.accuracy for p in curve.series(variant)}


def test_every_point_is_recorded(curve):
    assert {(p.variant, p.budget) for p in curve.points} == {
        (v, b) for v in VariantsConfig().variants for b in BUDGETS
    }
    for p in curve.points:
        assert [c for c, _ in p.correct] == list(CURRICULUM)
        assert p.accuracy == pytest.approx(sum(ok for _, ok in p.correct) / 15)
        assert p.seconds > 0 and p.expansions > 0 and 0 <= p.learned <= 15
    assert curve.modules == "analytic"


def test_library_and_pruning_learn_everything_within_a_thousand_expansions(curve):
    assert _acc(curve, "mcts+l+p")[1000] == 1.0


def test_greedy_primitives_cannot_learn_staircase_or_arch_bridge_whatever_the_budget(curve):
    acc = _acc(curve, "mcts-l+p")
    assert acc[100] == acc[1000] < 1.0
    assert acc[10] <= acc[100]  # at 10 expansions even the greedy walk is cut short (one node per step)
    for p in curve.series("mcts-l+p"):
        correct = dict(p.correct)
        assert not correct["staircase"] and not correct["arch_bridge"]
        assert all(correct[c] for c in ("row", "column", "tower"))


def test_pruning_reaches_its_best_no_later_than_no_pruning(curve):
    plus, minus = _acc(curve, "mcts+l+p"), _acc(curve, "mcts+l-p")
    assert all(plus[b] >= minus[b] for b in BUDGETS)
    assert first_budget_at_best(curve, "mcts+l+p") <= first_budget_at_best(curve, "mcts+l-p")
    assert max(plus.values()) >= max(minus.values())


def test_exploration_costs_at_tiny_budgets(curve):
    # At 10 expansions the tree search has not yet found every concept's plans: it stays below its
    # own best. (The paper also draws it below the greedy walk there; since verification decides
    # block for block and single-demonstration fits are tried, the plans found at 10 expansions
    # teach 11 of 15 concepts against the greedy walk's 9, so that comparison no longer holds.)
    plus = _acc(curve, "mcts+l+p")
    assert plus[10] < plus[100] <= plus[1000] == 1.0


def test_first_budget_at_best_analytic():
    pts = tuple(
        CurvePoint("v", b, a, (), 1.0, 1, 0) for b, a in ((10, 0.2), (100, 0.9), (1000, 0.9), (30, 0.5))
    )
    curve = VariantsCurve("I", 0, "analytic", pts, 1.0)
    assert first_budget_at_best(curve, "v") == 100
    assert first_budget_at_best(curve, "other") is None


def test_json_round_trip(curve):
    blob = curve.to_json()
    again = json.loads(json.dumps(blob))
    assert again == blob
    assert VariantsCurve.from_json(again) == curve
    assert again["paper"]["mcts+l+p"] == {"budget": 4000, "accuracy": 0.933}


def test_plot_is_written(curve, tmp_path):
    png = plot_curve(curve, tmp_path / "sub" / "curve.png")
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_summary_names_the_paper(curve):
    rows = {r[0]: r for r in summary_rows(curve)}
    assert rows["MCTS+L+P"][3] == "0.933 at 4,000"
    assert rows["MCTS+L−P"][3] == "0.933 at 512,000"


def test_section_for_the_main_job(tmp_path):
    write_lattice_dataset(tmp_path / "data", "I")
    make = mcts_variants_section(VariantsConfig(budgets=(300,), variants=("mcts-l+p",)), analytic=True)
    section = make(Path(tmp_path), lambda _m: None)
    assert isinstance(section, ExtraSection) and section.title == "MCTS variants"
    assert (tmp_path / "mcts_variants.png").stat().st_size > 0
    assert json.loads((tmp_path / "mcts_variants.json").read_text()) == section.data
    assert "MCTS−L+P" in section.text and section.images[0][1] == tmp_path / "mcts_variants.png"

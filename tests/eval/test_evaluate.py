"""evaluate() on tiny libraries: the paper's own programs, a wrong tower, a missing concept."""

from __future__ import annotations

import dataclasses
import json

import pytest

from spg.eval.evaluate import evaluate, evaluate_settings
from spg.eval.reference import paper_library, replaced
from spg.eval.results import EvalConfig
from spg.eval.scoring import EvalError, physics_available
from spg.library import load_library
from spg.library.curriculum import CurriculumConfig, run_curriculum
from tests.library.conftest import write_lattice_dataset

WRONG_TOWER = """
def tower(height, objects):
    for i in range(height):
        keep_at_head(obj=objects)
        move_head(dir='right')
"""


def test_gold_against_gold_scores_perfectly(small_report):
    """Gold against gold: the paper's own programs as the "learned" library. Identical programs give
    identical states, so this pins the scoring's zero point (IoU 1, MSE 0, accuracy 1); that a
    different, learned program is scored right is the next test's job."""
    for s in small_report.summaries:
        assert s.iou.mean == pytest.approx(1.0) and s.mse_e3.mean == pytest.approx(0.0), s
        if s.dataset != "III":
            assert s.accuracy == 1.0 and s.size_accuracy == 1.0
    assert all(a.correct for a in small_report.accuracies)
    assert {a.dataset for a in small_report.accuracies} == {"I", "II"}  # no accuracy for III
    assert small_report.relative_decrease("simple") == pytest.approx(0.0)
    assert not small_report.physics_used


def test_a_learned_library_that_differs_from_gold_is_scored_by_what_it_builds(tmp_path):
    """Programs learned from lattice demonstrations (their text differs from the paper's) build the
    gold structures: accuracy 1 and IoU 1, while a wrong program on the same tasks scores below."""
    concepts = ("row", "tower", "staircase")
    data = write_lattice_dataset(tmp_path / "data", "I", concepts=concepts)
    run_curriculum(data, "I", tmp_path / "lib.json", CurriculumConfig(concepts=concepts))
    learned, gold = load_library(tmp_path / "lib.json"), paper_library("I")
    assert set(learned.names) == set(concepts)
    differ = [n for n in concepts if learned.concepts()[n].source != gold.concepts()[n].source]
    assert differ, "the learned programs are textually the paper's: this would be gold against gold"
    cfg = EvalConfig(physics=False, per_size=1, concepts=concepts)
    rep = evaluate(learned, ("I",), cfg, progress=False)
    assert all(a.correct for a in rep.accuracies) and {a.paper_concept for a in rep.accuracies} == set(
        concepts
    )
    assert all(t.iou == pytest.approx(1.0) and not t.missing for t in rep.tasks)
    wrong = evaluate(replaced(learned, "tower", WRONG_TOWER), ("I",), cfg, progress=False)
    assert all(t.iou < 0.5 for t in wrong.tasks if t.paper_concept == "tower")


def test_dataset_ii_uses_reversed_names(small_report):
    names = {t.name for t in small_report.tasks if t.dataset == "II"}
    assert names == {"wor", "rewot", "esacriats", "54_lanogaid"}
    assert any(t.call.startswith("_54_lanogaid(") for t in small_report.tasks)


def test_report_is_json_serialisable(small_report):
    data = json.loads(json.dumps(small_report.to_json(), allow_nan=False))
    assert len(data["tasks"]) == len(small_report.tasks) and data["summaries"]


def test_wrong_tower_is_caught():
    lib = replaced(paper_library("I"), "tower", WRONG_TOWER)
    rep = evaluate(
        lib, ("I",), EvalConfig(physics=False, per_size=1, concepts=("tower", "row")), progress=False
    )
    acc = {a.paper_concept: a for a in rep.accuracies}
    assert not acc["tower"].correct and acc["tower"].accuracy == pytest.approx(0.1)  # only size 1 agrees
    assert acc["row"].correct
    towers = [t for t in rep.tasks if t.paper_concept == "tower"]
    assert towers and all(t.iou < 0.5 for t in towers)
    assert rep.summary("I", "simple").accuracy == pytest.approx(0.5)


def test_missing_concept_scores_zero():
    lib = paper_library("I").restricted(["row"])
    rep = evaluate(
        lib, ("I",), EvalConfig(physics=False, per_size=1, concepts=("tower", "row")), progress=False
    )
    towers = [t for t in rep.tasks if t.paper_concept == "tower"]
    assert all(t.iou == 0.0 and t.missing and "missing" in t.note for t in towers)
    assert {a.paper_concept: a.accuracy for a in rep.accuracies}["tower"] == 0.0
    assert rep.summary("I", "simple").n_missing == len(towers)
    assert any("missing" in n for n in rep.notes)


def test_unknown_dataset_and_missing_library():
    with pytest.raises(EvalError):
        evaluate(paper_library("I"), ("IV",), EvalConfig(physics=False), progress=False)
    with pytest.raises(EvalError):
        evaluate({"I": paper_library("I")}, ("II",), EvalConfig(physics=False), progress=False)


@pytest.mark.skipif(not physics_available(), reason="spg.world.tabletop not available")
def test_physics_small():
    """In PyBullet: gold against gold gives IoU 1 (the same actions on the same deterministic
    simulation), a wrong tower scores below 0.5, and the fast path skips the physics run."""
    lib = replaced(paper_library("I"), "tower", WRONG_TOWER)
    cfg = EvalConfig(
        physics=True, per_size=1, concepts=("tower", "row"), fast_path=False, accuracy_sizes=(1, 2, 3)
    )
    rep = evaluate(paper_library("I"), ("I",), cfg, progress=False)
    assert rep.physics_used and all(t.execution == "physics" for t in rep.tasks)
    assert all(t.iou == pytest.approx(1.0) for t in rep.tasks)  # the same actions: the same states
    wrong = evaluate(lib, ("I",), cfg, progress=False)
    assert all(t.iou < 0.5 for t in wrong.tasks if t.paper_concept == "tower")
    fast = evaluate(
        paper_library("I"),
        ("I",),
        EvalConfig(physics=True, per_size=1, concepts=("row",), accuracy_sizes=(1,)),
        progress=False,
    )
    assert all(t.execution == "fast-path" for t in fast.tasks) and any("fast path" in n for n in fast.notes)


def test_settings_scored_together_equal_each_scored_alone(small_run, monkeypatch):
    """Analytic and neural move_head in one pass (layouts and gold runs shared) = two evaluations."""
    monkeypatch.setenv("SPG_NEURAL_DIR", str(small_run[0]))
    lib = replaced(paper_library("I"), "tower", WRONG_TOWER)
    analytic = EvalConfig(
        physics=True, fast_path=False, per_size=1, concepts=("tower", "staircase"), sizes=(3, 4)
    )
    neural = dataclasses.replace(analytic, neural_execution=True)
    together = evaluate_settings(lib, ("I",), (analytic, neural), progress=False)
    for both, alone in zip(together, (evaluate(lib, ("I",), c, progress=False) for c in (analytic, neural))):
        assert [dataclasses.replace(t, seconds=0.0) for t in both.tasks] == [
            dataclasses.replace(t, seconds=0.0) for t in alone.tasks
        ]
        assert (both.config, both.accuracies, both.notes) == (alone.config, alone.accuracies, alone.notes)
    assert together[1].notes[0].startswith("learned programs executed with the neural move_head")
    assert all(t.execution == "physics" for r in together for t in r.tasks)
    assert any(t.iou < 0.5 for t in together[0].tasks if t.paper_concept == "tower")  # the wrong tower
    with pytest.raises(EvalError, match="differ only in how the learned programs execute"):
        evaluate_settings(lib, ("I",), (analytic, dataclasses.replace(analytic, per_size=2)), progress=False)

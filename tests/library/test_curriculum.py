"""The curriculum from primitives only learns all 15 concepts exactly, on paper and reversed names."""

import pytest

from spg.concepts import COMPLEX_CONCEPTS, CURRICULUM, paper_concepts
from spg.generalize import program_accuracy
from spg.lang.program import program_name
from spg.library import load_library
from spg.library.curriculum import dataset_names


@pytest.mark.parametrize("dataset", ["I", "II"])
def test_curriculum_learns_every_concept_exactly(curricula, dataset):
    report, lib_path = curricula(dataset)
    assert all(r.ok for r in report.records), [r.message for r in report.records if not r.ok]
    lib = load_library(lib_path)
    gt = paper_concepts()
    learned = lib.concepts()
    names = dict(dataset_names(dataset))
    for paper in CURRICULUM:
        mine = learned[program_name(names[paper])]
        acc = program_accuracy(mine, learned, gt[paper], gt, sizes=range(1, 11), seeds=(0,))
        assert acc.accuracy == 1.0, (paper, mine.source)


def test_complex_concepts_reuse_the_simpler_learned_ones(curricula):
    _, lib_path = curricula("I")
    calls = {name: load_library(lib_path).get(name).concept.calls() for name in COMPLEX_CONCEPTS}
    assert "tower" in calls["staircase"] and "tower" in calls["inverted_staircase"]
    assert "row" in calls["pyramid"]
    assert {"staircase", "inverted_staircase"} <= calls["arch_bridge"]
    assert {"row", "column", "inverted_row", "inverted_column"} <= calls["boundary"]
    assert {"diagonal_45", "diagonal_135", "diagonal_225", "diagonal_315"} <= calls["x"]


def test_provenance_records_demos_plan_and_score(curricula):
    _, lib_path = curricula("I")
    prov = load_library(lib_path).get("staircase").provenance
    assert prov.origin == "learned" and prov.score == 1.0
    assert len(prov.demos) == 3 and all(d.endswith("demo.json") for d in prov.demos)
    assert "tower(" in prov.plan

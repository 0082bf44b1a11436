"""Trustworthy learning: strict verification, the generalisation guard, noisy demonstrations."""

from __future__ import annotations

import json

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.demos.noise import drop_keyframe, hide_block
from spg.demos.schema import save_demonstration
from spg.demos.synthetic import lattice_demo
from spg.generalize import check_generalisation, program_accuracy
from spg.ground.demonstration import TaskSpec
from spg.lang import parse_program
from spg.library.learner import LearnConfig, LearningError, learn_concept
from spg.library.noise_sweep import jitter_within
from spg.library.store import Library, LibraryEntry, load_library, save_library
from spg.plan.api import PlanConfig

EXTRA = """
def squarerow(n, objects):
    for i in range(n):
        row(n, objects)
        for _ in range(n):
            move_head('right')


def triangle(n, objects):
    for i in range(n):
        store_head()
        row(n - i, objects)
        reset_head()
        move_head('top')
"""

WRONG_TRIANGLE = """
def triangle(n, objects):
    for i in range(n - 2):
        for j in range(n - i):
            keep_at_head(obj=objects)
            if j < n - i - 1:
                move_head('right')
        for _ in range(n - i - 1):
            move_head('left')
        move_head('top')
    for i in range(3):
        keep_at_head(obj=objects)
        for _ in range(1 - 2 * i):
            move_head('right')
        for _ in range(2 * i - 1):
            move_head('left')
        for _ in range(i):
            move_head('top')
"""


def _truth() -> dict:
    gt = paper_concepts()
    return {**gt, **{d.name: d for d in parse_program(EXTRA, known_concepts=gt)}}


def _demos(name: str, sizes=(3, 4, 5), seed: int = 0, concepts=None):
    truth = concepts or _truth()
    rng = np.random.default_rng(seed)
    return [lattice_demo(truth, TaskSpec(name, (n,), "red", "cube"), rng) for n in sizes]


def _learned_right_or_refused(name: str, library: Library, demos) -> str:
    """Learn; a stored program must be right at every size 1-10. Returns 'learned' or the refusal."""
    truth = _truth()
    try:
        out = learn_concept(demos, library, LearnConfig(plan=PlanConfig(expansions=3000)))
    except LearningError as err:
        return str(err)
    acc = program_accuracy(out.entry.concept, library.concepts(), truth[name], truth, seeds=(0,))
    assert acc.accuracy == 1.0, (out.entry.concept.source, acc.failed_sizes)
    return "learned"


def test_squarerow_is_learned_right_or_refused_naming_the_contradicting_demo() -> None:
    verdict = _learned_right_or_refused("squarerow", Library(), _demos("squarerow"))
    if verdict != "learned":  # the wrong `range(2 * n - 4)` program misses the 4 x 4 demonstration
        assert "no program reaches the threshold" in verdict and "demo 2" in verdict, verdict


def test_triangle_from_primitives_is_right_at_n_1_or_refused() -> None:
    verdict = _learned_right_or_refused("triangle", Library(), _demos("triangle"))
    if verdict != "learned":
        assert "does not generalise" in verdict and "n=1" in verdict, verdict


def test_the_guard_rejects_a_fixed_tail_and_reports_unseen_sizes() -> None:
    truth = _truth()
    (wrong,) = parse_program(WRONG_TRIANGLE, known_concepts=truth)
    report = check_generalisation(wrong, {}, [(3,), (4,), (5,)])
    assert not report.ok and "n=2: 3 blocks" in report.reason, report.reason
    good = check_generalisation(truth["triangle"], truth, [(3,), (4,), (5,)])
    assert good.ok and [b.sizes for b in good.unseen] == [(1,), (2,), (6,), (7,), (8,)]
    assert [b.blocks for b in good.unseen] == [1, 3, 21, 28, 36]


def test_the_guard_rejects_programs_that_fail_or_float_at_unseen_sizes() -> None:
    (floating,) = parse_program(
        "def f(n, objects):\n    for _ in range(n - 2):\n        move_head('top')\n"
        "    keep_at_head(obj=objects)\n    for _ in range(n):\n        move_head('right')\n"
        "        keep_at_head(obj=objects)\n"
    )
    report = check_generalisation(floating, {}, [(3,), (4,)])
    assert not report.ok and "not standing" in report.reason, report.reason


def _mislabelled(tmp_path):
    """Staircases of 3 and 5 and a 'staircase of 4' that is really a pyramid, saved as files."""
    truth = _truth()
    demos = _demos("staircase", sizes=(3, 4, 5), seed=3)
    rng = np.random.default_rng(9)
    wrong = lattice_demo(truth, TaskSpec("staircase", (4,), "red", "cube"), rng, program="pyramid")
    demos[1] = wrong
    paths = []
    for i, d in enumerate(demos):
        p = tmp_path / f"staircase_{i}" / "demo.json"
        save_demonstration(d, p)
        paths.append(str(p))
    library = Library(tuple(LibraryEntry(truth[n]) for n in ("row", "column", "tower")))
    return demos, paths, library


def test_a_mislabelled_demonstration_is_refused_by_default_naming_it(tmp_path) -> None:
    demos, paths, library = _mislabelled(tmp_path)
    with pytest.raises(LearningError) as err:
        learn_concept(demos, library, LearnConfig(), sources=paths)
    msg = str(err.value)
    assert "no program reaches the threshold" in msg and paths[1] in msg, msg
    assert paths[0] not in msg and paths[2] not in msg


def test_a_mislabelled_demonstration_is_named_when_allowed_to_disagree(tmp_path) -> None:
    demos, paths, library = _mislabelled(tmp_path)
    out = learn_concept(demos, library, LearnConfig(allow_outliers=1), sources=paths)
    assert out.outliers == (paths[1],) and out.entry.provenance.outliers == (paths[1],)
    truth = _truth()
    acc = program_accuracy(out.entry.concept, library.concepts(), truth["staircase"], truth, seeds=(0,))
    assert acc.accuracy == 1.0, out.entry.concept.source
    scores = out.entry.provenance.demo_scores
    assert len(scores) == 3 and scores[0] == scores[2] == 1.0 and scores[1] < 0.9
    assert any(line.startswith("n=1:") for line in out.entry.provenance.unseen)


def test_provenance_round_trips_and_old_libraries_still_load(tmp_path) -> None:
    demos, paths, library = _mislabelled(tmp_path)
    out = learn_concept(demos, library, LearnConfig(allow_outliers=1), sources=paths)
    path = tmp_path / "lib.json"
    save_library(library.with_entry(out.entry), path)
    back = load_library(path).get("staircase").provenance
    assert back.demo_scores == out.entry.provenance.demo_scores and back.outliers == (paths[1],)
    raw = json.loads(path.read_text())
    for c in raw["concepts"]:
        for key in ("demo_scores", "outliers", "unseen"):
            c["provenance"].pop(key)
    old = tmp_path / "old.json"
    old.write_text(json.dumps(raw))
    assert load_library(old).get("staircase").provenance.demo_scores == ()


@pytest.mark.parametrize("frac", [0.25])
def test_box_jitter_of_a_quarter_edge_is_learned_exactly(frac) -> None:
    truth = _truth()
    rng = np.random.default_rng(21)
    for name, before in (("tower", ()), ("pyramid", ("row",))):
        demos = [jitter_within(d, frac, rng) for d in _demos(name, seed=21)]
        library = Library(tuple(LibraryEntry(truth[n]) for n in before))
        out = learn_concept(demos, library, LearnConfig(plan=PlanConfig(expansions=2000)))
        acc = program_accuracy(out.entry.concept, library.concepts(), truth[name], truth, seeds=(0,))
        assert acc.accuracy == 1.0 and out.scores == (1.0, 1.0, 1.0), out.entry.concept.source


def test_an_occluded_block_and_a_dropped_keyframe_are_learned_exactly() -> None:
    truth = _truth()
    rng = np.random.default_rng(5)
    library = Library((LibraryEntry(truth["tower"]),))
    demos = _demos("staircase", seed=5)
    hidden, where = hide_block(demos[0], rng)
    dropped, index = drop_keyframe(demos[2], rng)
    assert where is not None and index is not None
    assert len(hidden.keyframes[where[0]].objects) == len(demos[0].keyframes[0].objects) - 1
    out = learn_concept([hidden, demos[1], dropped], library, LearnConfig())
    acc = program_accuracy(out.entry.concept, library.concepts(), truth["staircase"], truth, seeds=(0,))
    assert acc.accuracy == 1.0 and out.scores == (1.0, 1.0, 1.0), out.entry.concept.source


def test_without_snapping_a_large_jitter_is_refused_not_stored_wrong() -> None:
    truth = _truth()
    rng = np.random.default_rng(8)
    demos = [jitter_within(d, 0.4, rng) for d in _demos("tower", seed=8)]
    library = Library()
    config = LearnConfig(plan=PlanConfig(expansions=300), snap=False)
    try:
        out = learn_concept(demos, library, config)
    except LearningError as err:
        assert "could not learn 'tower'" in str(err)
        return
    acc = program_accuracy(out.entry.concept, library.concepts(), truth["tower"], truth, seeds=(0,))
    assert acc.accuracy == 1.0


def test_the_curriculum_names_an_allowed_outlier_and_refuses_it_by_default(tmp_path) -> None:
    from spg.library.curriculum import CurriculumConfig, run_curriculum

    truth = _truth()
    rng = np.random.default_rng(2)
    for name, program, n in (("tower", None, 3), ("tower", None, 4), ("tower", None, 5)):
        d = lattice_demo(truth, TaskSpec(name, (n,), "red", "cube"), rng, program=program)
        save_demonstration(d, tmp_path / "I" / name / f"{name}_{n}" / "demo.json")
    for n, program in ((3, None), (4, "pyramid"), (5, None)):
        d = lattice_demo(truth, TaskSpec("staircase", (n,), "red", "cube"), rng, program=program)
        save_demonstration(d, tmp_path / "I" / "staircase" / f"staircase_{n}" / "demo.json")
    bad = str(tmp_path / "I" / "staircase" / "staircase_4" / "demo.json")
    concepts = ("tower", "staircase")
    strict = run_curriculum(tmp_path, "I", tmp_path / "a.json", CurriculumConfig(concepts=concepts))
    assert strict.records[0].ok and not strict.records[1].ok and bad in strict.records[1].message
    loose = run_curriculum(
        tmp_path, "I", tmp_path / "b.json", CurriculumConfig(LearnConfig(allow_outliers=1), concepts)
    )
    assert loose.records[1].ok and loose.records[1].outliers == (bad,)
    assert load_library(tmp_path / "b.json").get("staircase").provenance.outliers == (bad,)

"""What learning decides and whom it names: the right outlier, a gap, build orders, two sizes, ambiguity."""

from __future__ import annotations

from typing import Iterator

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.demos.schema import save_demonstration
from spg.demos.synthetic import lattice_demo
from spg.generalize import check_generalisation, generalize, program_accuracy
from spg.generalize.length import description_length
from spg.ground.demonstration import TaskSpec
from spg.lang import parse_program
from spg.library.learner import LearnConfig, LearningError, learn_concept
from spg.library.store import Library, LibraryEntry

EXTRA = """
def gap_row(n, objects):
    for _ in range(n - 1):
        keep_at_head(obj=objects)
        move_head('right')
    move_head('right')
    keep_at_head(obj=objects)


def wall(w, h, objects):
    for _ in range(h):
        row(w, objects)
        move_head('top')


def wall_by_columns(w, h, objects):
    for _ in range(w):
        tower(h, objects)
        move_head('right')


def towers(n, m, objects):
    for _ in range(m):
        store_head()
        tower(n, objects)
        reset_head()
        move_head('back')
"""


def _truth() -> dict:
    gt = paper_concepts()
    return {**gt, **{d.name: d for d in parse_program(EXTRA, known_concepts=gt)}}


def _save(tmp_path, demos, names) -> list[str]:
    paths = []
    for d, n in zip(demos, names):
        p = tmp_path / n / "demo.json"
        save_demonstration(d, p)
        paths.append(str(p))
    return paths


def _demo(truth, name, sizes, rng, program=None):
    return lattice_demo(truth, TaskSpec(name, sizes, "red", "cube"), rng, program=program)


def _towers_and_a_row(tmp_path):
    truth = _truth()
    rng = np.random.default_rng(0)
    demos = [
        _demo(truth, "tower", (3,), rng),
        _demo(truth, "tower", (4,), rng),
        _demo(truth, "tower", (5,), rng, "row"),
    ]
    return demos, _save(tmp_path, demos, ["tower_3_0", "tower_4_0", "tower_5_0"])


def test_the_refusal_names_the_row_labelled_tower_not_a_correct_tower(tmp_path) -> None:
    demos, paths = _towers_and_a_row(tmp_path)
    with pytest.raises(LearningError) as err:
        learn_concept(demos, Library(), LearnConfig(), sources=paths)
    msg = str(err.value)
    assert paths[2] in msg and paths[0] not in msg and paths[1] not in msg, msg
    assert "reproduces the most (2 of 3)" in msg and "--allow-outliers 1" in msg
    assert "1 of 5 blocks in the demonstration's cells" in msg


def test_allow_outliers_keeps_the_program_the_refusal_described(tmp_path) -> None:
    demos, paths = _towers_and_a_row(tmp_path)
    out = learn_concept(demos, Library(), LearnConfig(allow_outliers=1), sources=paths)
    truth = _truth()
    assert out.outliers == (paths[2],)
    assert program_accuracy(out.entry.concept, {}, truth["tower"], truth, seeds=(0,)).accuracy == 1.0
    assert out.verified[2].startswith(f"{paths[2]}: NOT reproduced")


def _rows_with_a_gap(tmp_path):
    truth = _truth()
    rng = np.random.default_rng(0)
    demos = [
        _demo(truth, "row", (10,), rng, "gap_row"),
        _demo(truth, "row", (3,), rng),
        _demo(truth, "row", (5,), rng),
    ]
    return demos, _save(tmp_path, demos, ["row_10_0", "row_3_0", "row_5_0"])


def test_a_gap_before_the_last_block_of_the_largest_row_is_refused_naming_it(tmp_path) -> None:
    demos, paths = _rows_with_a_gap(tmp_path)
    with pytest.raises(LearningError) as err:
        learn_concept(demos, Library(), LearnConfig(), sources=paths)
    msg = str(err.value)
    assert paths[0] in msg and paths[1] not in msg and paths[2] not in msg, msg
    assert "9 of 10 blocks in the demonstration's cells; missing (10, 0, 0); extra (9, 0, 0)" in msg, msg


def test_the_gap_row_allowed_to_disagree_gives_the_plain_row_and_names_it(tmp_path) -> None:
    demos, paths = _rows_with_a_gap(tmp_path)
    out = learn_concept(demos, Library(), LearnConfig(allow_outliers=1), sources=paths)
    truth = _truth()
    assert out.outliers == (paths[0],) and out.entry.provenance.outliers == (paths[0],)
    assert program_accuracy(out.entry.concept, {}, truth["row"], truth, seeds=(0,)).accuracy == 1.0
    assert out.scores[0] >= 0.9  # the similarity alone would have passed it


def _walls(programs, seed=3):
    truth = _truth()
    rng = np.random.default_rng(seed)
    sizes = [(3, 2), (4, 3), (2, 4)][: len(programs)]
    return [_demo(truth, "wall", s, rng, p) for s, p in zip(sizes, programs)]


@pytest.mark.parametrize("programs", [(None, "wall_by_columns", None), ("wall_by_columns", None)])
def test_one_wall_in_two_build_orders_is_learned_and_the_order_named(programs) -> None:
    truth = _truth()
    library = Library(tuple(LibraryEntry(truth[n]) for n in ("row", "tower")))
    sources = [f"wall_{i}" for i in range(len(programs))]
    out = learn_concept(_walls(programs), library, LearnConfig(), sources=sources)
    acc = program_accuracy(
        out.entry.concept, library.concepts(), truth["wall"], truth, sizes=range(1, 6), seeds=(0,)
    )
    assert acc.accuracy == 1.0, out.entry.concept.source
    assert out.other_order == ("wall_1",), out.verified
    assert "in another order (same final structure)" in out.verified[1]
    assert "in the same order" in out.verified[0]


def test_walls_in_one_order_report_no_order_difference() -> None:
    truth = _truth()
    library = Library(tuple(LibraryEntry(truth[n]) for n in ("row", "tower")))
    out = learn_concept(_walls((None, None, None)), library, LearnConfig())
    assert out.other_order == () and out.outliers == ()


def test_a_loop_over_a_learned_macro_in_store_reset_is_learned_as_the_nested_loop_from_three_size_pairs() -> (
    None
):
    truth = _truth()
    rng = np.random.default_rng(1)
    demos = [_demo(truth, "towers", s, rng) for s in ((3, 2), (4, 3), (2, 4))]
    library = Library(tuple(LibraryEntry(truth[n]) for n in ("row", "column", "tower")))
    out = learn_concept(demos, library, LearnConfig())
    source = out.entry.concept.source
    acc = program_accuracy(
        out.entry.concept, library.concepts(), truth["towers"], truth, sizes=range(1, 7), seeds=(0,)
    )
    assert acc.accuracy == 1.0, source
    assert "range(n2)" in source and "tower(n1, objects)" in source and len(source.splitlines()) <= 7, source
    assert len(out.unseen) == 6 * 6 - 3  # the guard ran every size pair up to max + 2


GAPPY = """
def f(w, h, objects):
    tower(h, objects)
    for _ in range((w - 2) * (h - 2) + 1):
        move_head('right')
    row(w, objects)
"""


def test_the_guard_runs_every_size_pair_and_finds_a_structure_in_pieces() -> None:
    (prog,) = parse_program(GAPPY, known_concepts=paper_concepts())
    report = check_generalisation(prog, paper_concepts(), [(2, 2), (3, 2), (2, 3)])
    builds = {b.sizes: b for b in report.builds}
    assert set(builds) == {(w, h) for w in range(1, 6) for h in range(1, 6)}
    # along w = 2 and along h = 2 (all a guard varying one size at a time would see) it holds together
    assert all(b.parts == 1 and not b.unsupported for sz, b in builds.items() if 2 in sz)
    # off those lines the row stands apart from the tower
    assert builds[(3, 3)].parts == 2 and builds[(1, 1)].parts == 2
    assert not report.ok and "w=1, h=1: 2 blocks in 2 separate pieces" in report.reason, report.reason


def test_the_guard_asks_every_size_to_grow_in_each_argument() -> None:
    (flat,) = parse_program(
        "def f(w, h, objects):\n    row(w + min(h, 3), objects)\n", known_concepts=paper_concepts()
    )
    report = check_generalisation(flat, paper_concepts(), [(2, 2), (3, 3)])
    assert not report.ok and "w=1, h=4" in report.reason and "no more than at w=1, h=3" in report.reason


class ListProposer:
    """Fixed candidate texts, in order."""

    def __init__(self, texts: list[str]) -> None:
        self.texts = texts

    def propose(self, sketch_name: object, names: object, demos: object, library: object) -> Iterator[str]:
        yield from self.texts


TOWER = "def tower(n, objects):\n    for _ in range(n):\n        keep_at_head(obj=objects)\n        move_head('top')\n"
TOWER_BUT_TALLER = (
    "def tower(n, objects):\n    for _ in range(n + max(0, n - 4)):\n"
    "        keep_at_head(obj=objects)\n        move_head('top')\n"
)
TOWER_SPELT_OUT = (
    "def tower(n, objects):\n    keep_at_head(obj=objects)\n    move_head('top')\n"
    "    for _ in range(n - 1):\n        keep_at_head(obj=objects)\n        move_head('top')\n"
)


def test_two_similar_programs_that_disagree_at_unseen_sizes_are_refused_asking_for_a_size() -> None:
    truth = _truth()
    rng = np.random.default_rng(4)
    tasks = [TaskSpec("tower", (n,), "red", "cube") for n in (3, 4)]
    demos = [lattice_demo(truth, t, rng, n_distractors=6) for t in tasks]
    result = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer([TOWER, TOWER_BUT_TALLER]))
    assert not result.passed and result.rival is not None, result.reason
    assert "n=5 (5 blocks against 6)" in result.reason and "demonstrate tower at n=5" in result.reason


def test_a_clearly_shorter_program_wins_without_ambiguity() -> None:
    truth = _truth()
    rng = np.random.default_rng(4)
    tasks = [TaskSpec("tower", (n,), "red", "cube") for n in (3, 4)]
    demos = [lattice_demo(truth, t, rng) for t in tasks]
    result = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer([TOWER_SPELT_OUT, TOWER]))
    assert result.passed and result.best.source.strip() == TOWER.strip() and result.rival is None
    strict = generalize(
        "tower",
        demos,
        [[], []],
        {},
        tasks,
        proposer=ListProposer([TOWER, TOWER_BUT_TALLER]),
        ambiguity_margin=0.0,
    )
    assert strict.passed and strict.best.source.strip() == TOWER.strip()


def test_description_length_charges_constant_loops_statements_and_large_coefficients() -> None:
    lib = paper_concepts()

    def dl(src: str) -> float:
        return description_length(parse_program(src, known_concepts=lib)[0])

    loop_n = (
        "def f(n, objects):\n    for _ in range(n):\n        tower(n, objects)\n        move_head('right')\n"
    )
    loop_3 = (
        "def f(n, objects):\n    for _ in range(3):\n        tower(n, objects)\n        move_head('right')\n"
    )
    moves_3 = (
        "def f(n, objects):\n    tower(n, objects)\n    for _ in range(3):\n        move_head('right')\n"
    )
    big = "def f(n, objects):\n    for _ in range(n):\n        tower(3 * n + 5, objects)\n        move_head('right')\n"
    assert dl(loop_n) == 3.0
    assert dl(loop_3) == 3.0 + 2.0 + 0.5  # the constant loop places blocks: charged, plus its literal
    assert dl(moves_3) == 3.0 + 0.5  # a constant loop of head moves only: just its literal
    assert dl(big) > dl(loop_n) + 1.0
    shifts_3 = "def f(n, objects):\n    for _ in range(3):\n        for _ in range(n):\n            move_head('right')\n"
    assert dl(shifts_3) == 3.0 + 0.5  # range() and head moves inside place nothing: not charged


def test_programs_rank_by_explaining_then_failures_sizes_length_calls_and_order() -> None:
    import dataclasses

    from spg.generalize import VerifiedProgram

    base = VerifiedProgram("t", "", (), (), 1.0, 1.0, (), 10, 0, True, 1, explains=True, length=3.0)
    worse = [
        dataclasses.replace(base, proposal_index=2),  # later proposal
        dataclasses.replace(base, library_calls=-1, proposal_index=0),  # fewer library calls
        dataclasses.replace(base, ast_nodes=11, proposal_index=0),
        dataclasses.replace(base, length=3.5, ast_nodes=1, proposal_index=0),  # longer description
        dataclasses.replace(base, uses_sizes=False, length=1.0, proposal_index=0),
        dataclasses.replace(base, failing=(0,), length=1.0, proposal_index=0),
        dataclasses.replace(base, explains=False, length=1.0, proposal_index=0),
    ]
    assert sorted(reversed(worse + [base]), key=VerifiedProgram.sort_key) == [base, *worse]


def test_without_a_guard_a_program_that_fails_unseen_sizes_is_accepted_and_with_it_refused() -> None:
    truth = _truth()
    rng = np.random.default_rng(6)
    tasks = [TaskSpec("tower", (n,), "red", "cube") for n in (3, 4)]
    demos = [lattice_demo(truth, t, rng) for t in tasks]
    capped = (
        "def tower(n, objects):\n    for _ in range(min(n, 4)):\n"
        "        keep_at_head(obj=objects)\n        move_head('top')\n"
    )
    loose = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer([capped]), guard=None)
    assert loose.passed and loose.guard is not None and loose.guard.builds == ()  # nothing was run
    strict = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer([capped]))
    assert (
        not strict.passed and strict.rejected_by_guard == 1 and "n=5: 4 blocks, no more than" in strict.reason
    )


def test_an_ambiguity_between_two_size_programs_names_both_sizes() -> None:
    truth = _truth()
    rng = np.random.default_rng(7)
    tasks = [TaskSpec("wall", s, "red", "cube") for s in ((3, 2), (2, 3))]
    demos = [lattice_demo(truth, t, rng) for t in tasks]
    wall = "def wall(w, h, objects):\n    for _ in range(h):\n        row(w, objects)\n        move_head('top')\n"
    taller = (
        "def wall(w, h, objects):\n    for _ in range(h + max(0, w + h - 5)):\n"
        "        row(w, objects)\n        move_head('top')\n"
    )
    lib = {"row": truth["row"]}
    result = generalize(
        "wall", demos, [[], []], lib, tasks, proposer=ListProposer([wall, taller]), size_params=("w", "h")
    )
    assert not result.passed and result.rival is not None, result.reason
    assert "w=3, h=3 (9 blocks against 12)" in result.reason, result.reason


class RecordingProposer:
    """Fixed candidates; remembers what it was asked with."""

    def __init__(self, cands: list) -> None:
        self.cands = cands
        self.asked: list = []

    def propose(self, sketch_name, names, demos, library):  # type: ignore[no-untyped-def]
        self.asked.append((sketch_name, tuple(names), list(demos)))
        yield from self.cands


def _tower_demos(sizes=(3, 4), seed=4):
    truth = _truth()
    rng = np.random.default_rng(seed)
    tasks = [TaskSpec("tower", (n,), "red", "cube") for n in sizes]
    return [lattice_demo(truth, t, rng) for t in tasks], tasks


def test_single_demonstration_fits_are_verified_only_when_nothing_else_explains() -> None:
    from spg.generalize import Candidate

    demos, tasks = _tower_demos()
    row = "def tower(n, objects):\n    for _ in range(n):\n        keep_at_head(obj=objects)\n        move_head('right')\n"
    good_first = generalize(
        "tower", demos, [[], []], {}, tasks,
        proposer=ListProposer([Candidate(TOWER, (), (0, 1)), Candidate(TOWER_SPELT_OUT, (), (0,))]),
    )  # fmt: skip
    assert good_first.passed and good_first.candidates_tried == 2 and good_first.candidates_valid == 1
    single_needed = generalize(
        "tower", demos, [[], []], {}, tasks,
        proposer=ListProposer([Candidate(row, (), (0, 1)), Candidate(TOWER_SPELT_OUT, (), (0,))]),
    )  # fmt: skip
    assert single_needed.passed and single_needed.candidates_valid == 2
    assert single_needed.best.source.strip() == TOWER_SPELT_OUT.strip()
    one_demo = generalize(
        "tower", demos[:1], [[]], {}, tasks[:1],
        proposer=ListProposer([Candidate(row, (), (0,)), Candidate(TOWER, (), (0,))]),
    )  # fmt: skip
    assert one_demo.passed and one_demo.candidates_valid == 2  # with one demonstration nothing is deferred


def test_generalize_tells_the_proposer_the_size_names_and_demonstrations_and_caps_the_candidates() -> None:
    demos, tasks = _tower_demos()
    rec = RecordingProposer([TOWER, TOWER_SPELT_OUT, TOWER_BUT_TALLER])
    result = generalize("tower", demos, [[], []], {}, tasks, proposer=rec, max_candidates=2)
    assert result.candidates_tried == 2 and rec.asked[0][:2] == ("tower", ("n",))
    assert [dp.demo for dp in rec.asked[0][2]] == demos and [dp.task for dp in rec.asked[0][2]] == tasks
    named = RecordingProposer([TOWER])
    generalize("tower", demos, [[], []], {}, tasks, proposer=named, size_params=("height",))
    assert named.asked[0][1] == ("height",)
    two = RecordingProposer([])
    wall_tasks = [TaskSpec("wall", s, "red", "cube") for s in ((3, 2), (2, 3))]
    generalize("wall", demos, [[], []], {}, wall_tasks, proposer=two)
    assert two.asked[0][1] == ("n1", "n2")
    with pytest.raises(ValueError, match="one task and one list of plans per demonstration"):
        generalize("tower", demos, [[]], {}, tasks)


def test_nothing_valid_is_a_result_with_every_field_said() -> None:
    demos, tasks = _tower_demos()
    result = generalize(
        "tower", demos, [[], []], {}, tasks, proposer=ListProposer(["def tower(:", "import os"])
    )
    assert (result.best, result.candidates_tried, result.candidates_valid, result.passed) == (
        None,
        2,
        0,
        False,
    )
    assert result.reason == "no valid candidate program was proposed" and result.outliers == ()


def test_validation_wants_exactly_the_one_concept() -> None:
    from spg.generalize.generalize import validate

    assert validate(TOWER, "tower", {}, 1) is not None
    assert validate(TOWER + "\n\n" + TOWER.replace("tower", "helper"), "tower", {}, 1) is None
    assert validate(TOWER.replace("tower", "helper"), "tower", {}, 1) is None


def test_the_result_keeps_the_five_best_and_the_guard_settings_given() -> None:
    from spg.generalize import GuardConfig

    demos, tasks = _tower_demos()
    texts = [TOWER.replace("range(n)", f"range(n + {k} - {k})") for k in range(7)]
    result = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer(texts))
    assert result.passed and len(result.ranked) == 5 and result.guard.reason == ""
    short = generalize(
        "tower", demos, [[], []], {}, tasks, proposer=ListProposer([TOWER]), guard=GuardConfig(beyond=1)
    )
    assert [b.sizes for b in short.guard.builds] == [(1,), (2,), (3,), (4,), (5,)]
    loose = generalize("tower", demos, [[], []], {}, tasks, proposer=ListProposer([TOWER]), guard=None)
    assert loose.guard.ok is True and loose.guard.reason == ""


FENCE = """
def fence(n, objects):
    for _ in range(n):
        keep_at_head(objects)
        move_head('right')
        move_head('right')
"""


def test_a_structure_demonstrated_in_pieces_is_not_held_to_one_piece() -> None:
    (prog,) = parse_program(FENCE, known_concepts=paper_concepts())
    report = check_generalisation(prog, paper_concepts(), [(2,), (3,), (4,)])
    assert report.ok, report.reason
    assert {b.sizes: b.parts for b in report.builds}[(7,)] == 7
    # the same pieces where the demonstrations held together are refused (GAPPY above)

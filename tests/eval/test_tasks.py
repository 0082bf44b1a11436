"""Test tasks: counts, naming, reproducibility, seeds disjoint from learning seeds."""

from __future__ import annotations

from spg.concepts import CURRICULUM, reversed_name
from spg.demos.generate import derive_seed
from spg.eval.tasks import (
    EVAL_SEED_BASE,
    all_tasks,
    dataset_tasks,
    is_eval_seed,
    lookup_concept,
    program_name,
    task_rng,
)
from spg.sketch import parse_instruction


def test_counts_and_sizes():
    i, iii = dataset_tasks("I"), dataset_tasks("III")
    assert len(i) == 15 * 3 * 2 and len(iii) == 15 * 5
    assert {t.size for t in i} == {3, 4, 5} and {t.size for t in iii} == {6, 7, 8, 9, 10}
    assert {t.paper_concept for t in i} == set(CURRICULUM)


def test_dataset_ii_reverses_names_and_instructions_parse_back():
    for t in dataset_tasks("II", per_size=1):
        assert t.task.concept == reversed_name(t.paper_concept)
        sk = parse_instruction(t.instruction)
        assert (sk.concept, sk.sizes, sk.color, sk.shape) == (
            t.task.concept,
            t.task.sizes,
            t.task.color,
            t.task.shape,
        )


def test_reproducible():
    assert all_tasks(per_size=2) == all_tasks(per_size=2)
    a, b = dataset_tasks("I")[0], dataset_tasks("I")[0]
    assert a.rng("layout").random() == b.rng("layout").random()
    assert dataset_tasks("I", base_seed=1) != dataset_tasks("I", base_seed=0)


def test_seeds_unique_and_disjoint_from_learning_seeds():
    tasks = all_tasks(per_size=3) + all_tasks(per_size=3, base_seed=7)
    seeds = [t.seed for t in tasks]
    assert len(set(seeds)) == len(seeds)
    assert all(s >= EVAL_SEED_BASE and is_eval_seed(s) for s in seeds)
    # the seeds `spg demos generate --seed S` gives its demonstrations are never evaluation seeds
    learning = [
        derive_seed(s, c, (n,), k) for s in (0, 1, 999) for c in CURRICULUM for n in (3, 6) for k in (0, 2)
    ]
    assert len(set(learning)) == len(learning) and not any(is_eval_seed(s) for s in learning)
    # the evaluation generators are seeded by a tagged sequence, never by the bare integer
    import numpy as np

    assert task_rng(seeds[0], "layout").random() != np.random.default_rng(seeds[0]).random()


def test_program_names_for_non_identifiers():
    assert program_name("rewot") == "rewot" and program_name("54_lanogaid") == "_54_lanogaid"
    assert lookup_concept("54_lanogaid", ["_54_lanogaid"]) == "_54_lanogaid"
    assert lookup_concept("tower", ["row"]) is None

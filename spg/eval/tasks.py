"""Test tasks of Datasets I, II and III (docs/design.md, "Datasets"): concept, size, blocks, instruction and seed.

Seed scheme. Every test task has an integer seed at or above ``EVAL_SEED_BASE`` (10**9):

    seed = EVAL_SEED_BASE + base_seed * 10**6 + dataset_index * 10**5 + concept_index * 10**3
           + size * 50 + k            (k < 50: the k-th scene of that concept and size)

and every random draw of a task (its blocks, its instruction, its scene) comes from
``np.random.default_rng([EVAL_STREAM, seed, purpose])``. Learning demonstrations are generated
with seeds from ``spg.demos.generate.derive_seed`` (always below 10**9) and untagged
generators, so test scenes are disjoint from learning scenes twice over: by the integer range
and by the seed-sequence entropy (a list, tagged ``EVAL_STREAM``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from spg.concepts import COMPLEX_CONCEPTS, CURRICULUM, SIMPLE_CONCEPTS, reversed_name
from spg.demos.generate import LEARNING_SEED_LIMIT
from spg.ground.demonstration import TaskSpec
from spg.lang.program import program_name
from spg.sketch import instruction_for
from spg.world.config import COLORS, SHAPES

DATASETS: tuple[str, ...] = ("I", "II", "III")
DATASET_SIZES: dict[str, tuple[int, ...]] = {"I": (3, 4, 5), "II": (3, 4, 5), "III": (6, 7, 8, 9, 10)}
DEFAULT_PER_SIZE: dict[str, int] = {"I": 2, "II": 2, "III": 1}
EVAL_SEED_BASE = LEARNING_SEED_LIMIT  # 10**9
EVAL_STREAM = 0x5E6E7A1  # tags every evaluation rng's seed sequence
MAX_PER_SIZE = 50
PURPOSES: tuple[str, ...] = ("task", "instruction", "layout", "physics")


class TaskError(ValueError):
    """A dataset name, size count or seed out of range."""


@dataclass(frozen=True)
class EvalTask:
    """One test task: what to build (named as in its dataset), the instruction, the seed."""

    dataset: str
    paper_concept: str
    task: TaskSpec
    instruction: str
    seed: int

    @property
    def kind(self) -> str:
        """'simple' or 'complex' (the paper's grouping)."""
        return concept_kind(self.paper_concept)

    @property
    def size(self) -> int:
        """The first size argument."""
        return self.task.sizes[0]

    def rng(self, purpose: str) -> np.random.Generator:
        """The task's generator for one purpose ('layout', 'instruction', ...)."""
        return task_rng(self.seed, purpose)

    def gold_task(self) -> TaskSpec:
        """The same task under the paper's concept name (the gold program's call)."""
        return TaskSpec(self.paper_concept, self.task.sizes, self.task.color, self.task.shape)

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form."""
        t = self.task
        return {
            "dataset": self.dataset,
            "paper_concept": self.paper_concept,
            "name": t.concept,
            "sizes": list(t.sizes),
            "color": t.color,
            "shape": t.shape,
            "instruction": self.instruction,
            "seed": self.seed,
            "kind": self.kind,
        }


def concept_kind(paper_concept: str) -> str:
    """'simple' for the paper's simple concepts, else 'complex'."""
    return "simple" if paper_concept in SIMPLE_CONCEPTS else "complex"


def dataset_name(dataset: str, paper_concept: str) -> str:
    """The concept's name in a dataset: reversed in Dataset II (tower -> rewot)."""
    return reversed_name(paper_concept) if dataset == "II" else paper_concept


def lookup_concept(name: str, names: Iterable[str]) -> str | None:
    """The library's name for a sketch concept: exact, else its program_name; None if absent."""
    known = set(names)
    for candidate in (name, program_name(name)):
        if candidate in known:
            return candidate
    return None


def task_rng(seed: int, purpose: str) -> np.random.Generator:
    """An evaluation generator: seed-sequence [EVAL_STREAM, seed, purpose index]."""
    return np.random.default_rng([EVAL_STREAM, seed, PURPOSES.index(purpose)])


def task_seed(dataset: str, concept_index: int, size: int, k: int, base_seed: int = 0) -> int:
    """The seed of the k-th scene of a concept and size in a dataset (module docstring)."""
    if not 0 <= k < MAX_PER_SIZE:
        raise TaskError(f"scene index {k} out of range (at most {MAX_PER_SIZE} scenes per size)")
    if not 0 <= base_seed < 1000 or not 0 <= concept_index < 100 or not 0 <= size < 20:
        raise TaskError("base seed must be in [0, 1000), concept index < 100, size < 20")
    return (
        EVAL_SEED_BASE
        + base_seed * 10**6
        + DATASETS.index(dataset) * 10**5
        + concept_index * 10**3
        + size * MAX_PER_SIZE
        + k
    )


def is_eval_seed(seed: int) -> bool:
    """Whether a seed lies in the evaluation range (learning seeds never do)."""
    return seed >= EVAL_SEED_BASE


def make_task(
    dataset: str, paper_concept: str, size: int, k: int, base_seed: int = 0, concept_index: int | None = None
) -> EvalTask:
    """One task: random block kind, and an instruction phrased by instruction_for."""
    index = CURRICULUM.index(paper_concept) if concept_index is None else concept_index
    seed = task_seed(dataset, index, size, k, base_seed)
    rng = task_rng(seed, "task")
    color, shape = str(COLORS[int(rng.integers(len(COLORS)))]), str(SHAPES[int(rng.integers(len(SHAPES)))])
    task = TaskSpec(dataset_name(dataset, paper_concept), (size,), color, shape)
    return EvalTask(dataset, paper_concept, task, instruction_for(task, task_rng(seed, "instruction")), seed)


def dataset_tasks(
    dataset: str,
    per_size: int | None = None,
    base_seed: int = 0,
    concepts: Iterable[str] = CURRICULUM,
    sizes: Sequence[int] | None = None,
) -> tuple[EvalTask, ...]:
    """Every concept x every size of the dataset x `per_size` fresh scenes (defaults per dataset)."""
    if dataset not in DATASETS:
        raise TaskError(f"unknown dataset {dataset!r} (expected one of: {', '.join(DATASETS)})")
    n = DEFAULT_PER_SIZE[dataset] if per_size is None else per_size
    if n < 1:
        raise TaskError(f"per_size must be at least 1, got {n}")
    out: list[EvalTask] = []
    for concept in concepts:
        for size in DATASET_SIZES[dataset] if sizes is None else sizes:
            out.extend(make_task(dataset, concept, size, k, base_seed) for k in range(n))
    return tuple(out)


def all_tasks(
    datasets: Iterable[str] = DATASETS,
    per_size: int | None = None,
    base_seed: int = 0,
    concepts: Iterable[str] = CURRICULUM,
    sizes: Sequence[int] | None = None,
) -> tuple[EvalTask, ...]:
    """Tasks of several datasets, in dataset order (`sizes`: None, each dataset's own)."""
    names = tuple(concepts)
    return tuple(t for d in datasets for t in dataset_tasks(d, per_size, base_seed, names, sizes))


def kind_concepts(kind: str) -> tuple[str, ...]:
    """The paper's concepts of one kind."""
    return SIMPLE_CONCEPTS if kind == "simple" else COMPLEX_CONCEPTS

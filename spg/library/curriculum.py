"""Continual learning of the paper's curriculum: simple concepts first, each reusing the ones before."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from spg.concepts import CURRICULUM, reversed_name
from spg.demos.schema import load_demonstration
from spg.ground.demonstration import Demonstration
from spg.lang.program import program_name
from spg.library.learner import LearnConfig, LearningError, LearnOutcome, find_demo_files, learn_concept
from spg.library.store import Library, load_library, save_library


@dataclass(frozen=True)
class ConceptRecord:
    """One curriculum step's result."""

    concept: str
    learned_as: str
    ok: bool
    source: str
    score: float
    seconds: float
    message: str = ""
    outliers: tuple[str, ...] = ()
    scores: tuple[float, ...] = ()


@dataclass(frozen=True)
class CurriculumReport:
    """All steps and the total time."""

    dataset: str
    records: tuple[ConceptRecord, ...]
    seconds: float
    library_path: str = ""


def dataset_names(dataset: str, names: Sequence[str] = CURRICULUM) -> list[tuple[str, str]]:
    """(paper concept, name used in the dataset) in curriculum order; Dataset II reverses names."""
    return [(n, reversed_name(n) if dataset.upper() == "II" else n) for n in names]


@dataclass(frozen=True)
class CurriculumConfig:
    """Options of a curriculum run."""

    learn: LearnConfig = field(default_factory=LearnConfig)
    concepts: tuple[str, ...] = CURRICULUM
    resume: bool = False


def run_curriculum(
    data_dir: Path,
    dataset: str,
    library_path: Path,
    config: CurriculumConfig = CurriculumConfig(),
    on_step: Callable[[ConceptRecord, int, int], None] | None = None,
    load: Callable[[Path], Demonstration] = load_demonstration,
) -> CurriculumReport:
    """Learn each concept in order from data_dir/<dataset>/<name>/; the library is saved after each.

    `load` reads one demonstration file (the default reads the simulator's scenes; an
    images-only dataset needs spg.perception.demos.demo_loader).

    The library file is rewritten atomically after every learned concept, so an interrupt
    (Ctrl-C) leaves a valid library holding the concepts learned so far.
    """
    t0 = time.perf_counter()
    library = load_library(library_path, missing_ok=True) if config.resume else Library()
    if not config.resume:
        save_library(library, library_path)
    records: list[ConceptRecord] = []
    steps = dataset_names(dataset, config.concepts)
    for i, (paper_name, name) in enumerate(steps):
        if program_name(name) in library.names:
            entry = library.get(program_name(name))
            rec = ConceptRecord(
                paper_name,
                name,
                True,
                entry.concept.source,
                entry.provenance.score or 0.0,
                0.0,
                "already in the library",
            )
        else:
            rec, library = _learn_one(
                data_dir / dataset / name, paper_name, name, library, config.learn, load
            )
            if rec.ok:
                save_library(library, library_path)
        records.append(rec)
        if on_step is not None:
            on_step(rec, i + 1, len(steps))
    return CurriculumReport(dataset, tuple(records), time.perf_counter() - t0, str(library_path))


def _learn_one(
    folder: Path,
    paper_name: str,
    name: str,
    library: Library,
    config: LearnConfig,
    load: Callable[[Path], Demonstration] = load_demonstration,
) -> tuple[ConceptRecord, Library]:
    """Learn one concept; failures become records, never exceptions (the curriculum goes on)."""
    t = time.perf_counter()
    try:
        files = find_demo_files([folder])
        demos = [load(f) for f in files]
        outcome: LearnOutcome = learn_concept(demos, library, config, sources=[str(f) for f in files])
    except LearningError as err:
        return ConceptRecord(paper_name, name, False, "", 0.0, time.perf_counter() - t, str(err)), library
    if outcome.entry.name != program_name(name):
        msg = f"the instructions name {outcome.entry.name!r}, expected {name!r}"
        return ConceptRecord(paper_name, name, False, "", 0.0, time.perf_counter() - t, msg), library
    library = library.with_entry(outcome.entry)
    return ConceptRecord(
        paper_name,
        name,
        True,
        outcome.entry.concept.source,
        outcome.score,
        outcome.seconds,
        outliers=outcome.outliers,
        scores=outcome.scores,
    ), library

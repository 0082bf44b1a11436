"""The main job's work that runs in worker processes (picklable jobs and their entry points).

While the neural modules pre-train on one thread, `run_alongside` writes the learning
demonstrations, loads the stored baseline models (training one only when none is stored) and scores
them, and makes the report sections that need neither the neural modules nor the learned libraries
(docs/design.md, "Scale"); `learn_curriculum` learns one dataset's curriculum.
`spg.pipeline.demo_job` schedules them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from spg.demos.datasets import write_datasets
from spg.eval.results import MeasuredBaseline
from spg.library.curriculum import CurriculumConfig, CurriculumReport, run_curriculum
from spg.parallel import ParallelConfig
from spg.pipeline.report import ExtraSection

Log = Callable[[str], None]
Section = Callable[[Path, Log], ExtraSection | None]
Baselines = Callable[[Path, Log], tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]]
# The step's name in the demo's step times: the demo loads the stored models and trains only as a fallback.
BASELINES_STEP = "baselines SD, SD+G (load the stored models, train one only if none is stored; evaluate)"


@dataclass(frozen=True)
class LearningData:
    """The learning demonstrations of Datasets I and II to write (picklable, for a worker).

    out_dir: the run's data folder. seed: the base seed. images: render RGB-D keyframes.
    parallel: where the (dataset, concept) jobs run.
    """

    out_dir: Path
    seed: int
    images: bool
    parallel: ParallelConfig
    progress: bool = True


def write_learning_data(job: LearningData) -> None:
    """Write Datasets I and II's learning demonstrations (physics, settled keyframes)."""
    write_datasets(
        job.out_dir, job.seed, ("I", "II"), render=job.images, parallel=job.parallel, progress=job.progress
    )


@dataclass(frozen=True)
class AlongsideJob:
    """What a second process runs while the neural modules pre-train (picklable).

    data: the learning demonstrations to write first (None: already there). run_dir: the run
    folder the baselines and sections read and write. baselines / sections: as in DemoConfig.
    stop_file: once this file exists, nothing new is started (the main process makes it when
    pre-training ends and does what is left itself, so neither waits long for the other).
    """

    data: LearningData | None
    run_dir: Path
    baselines: Baselines | None
    sections: tuple[Section, ...]
    stop_file: Path | None = None


@dataclass(frozen=True)
class AlongsideResult:
    """What the second process made: baseline rows and notes (None: not started), the sections it
    made (the first ones of the job's, in order), step times in seconds, and the messages it
    logged (printed by the main process when it collects them)."""

    baselines: tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]] | None
    sections: tuple[ExtraSection | None, ...]
    seconds: tuple[tuple[str, float], ...]
    log: tuple[str, ...]


def run_alongside(job: AlongsideJob) -> AlongsideResult:
    """The data, then the baselines, then each section, one after another in this process, until
    the stop file appears (the data are always written)."""
    lines: list[str] = []
    seconds: list[tuple[str, float]] = []

    def stopped() -> bool:
        return job.stop_file is not None and job.stop_file.exists()

    t = time.perf_counter()
    if job.data is not None:
        write_learning_data(job.data)
        seconds.append(("data generation (Datasets I and II learning demos)", time.perf_counter() - t))
    rows = None
    if job.baselines is not None and not stopped():
        t = time.perf_counter()
        rows = job.baselines(job.run_dir, lines.append)
        seconds.append((BASELINES_STEP, time.perf_counter() - t))
    sections = []
    for make in job.sections:
        if stopped():
            break
        t = time.perf_counter()
        section = make(job.run_dir, lines.append)
        sections.append(section)
        seconds.append((f"report section: {section_name(section, make)}", time.perf_counter() - t))
    return AlongsideResult(rows, tuple(sections), tuple(seconds), tuple(lines))


def section_name(section: ExtraSection | None, make: Section) -> str:
    """A section's title, or its maker's name when it made none."""
    return section.title if section is not None else getattr(make, "__name__", "section")


@dataclass(frozen=True)
class CurriculumJob:
    """One dataset's curriculum, learned in a worker (picklable): where its demonstrations are,
    which dataset, the library file it writes, and how it learns (the neural modules included)."""

    data_dir: Path
    dataset: str
    library_path: Path
    config: CurriculumConfig


def learn_curriculum(job: CurriculumJob) -> CurriculumReport:
    """A worker's entry point: learn one dataset's curriculum into its library file."""
    return run_curriculum(job.data_dir, job.dataset, job.library_path, job.config)

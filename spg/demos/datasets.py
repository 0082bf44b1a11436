"""The paper's evaluation datasets, physically simulated.

Dataset I: the 15 paper concepts, sizes 3-5, `count` demonstrations per size (default 1: three
per concept). Dataset II: the same scenes with reversed concept names (tower -> rewot).
Dataset III: sizes 6-10, for out-of-distribution tests. Layout:
``out_dir/<dataset>/<name>/<name>_<size>_<k>/demo.json`` (+ keyframe PNGs).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping, Sequence

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from spg.concepts import CURRICULUM, reversed_name
from spg.demos.generate import write_demo_set
from spg.demos.noise import NoiseConfig
from spg.parallel import ParallelConfig, run_all
from spg.world.config import WorldConfig

DATASET_SIZES: Mapping[str, tuple[int, ...]] = MappingProxyType(
    {"I": (3, 4, 5), "II": (3, 4, 5), "III": (6, 7, 8, 9, 10)}
)


def dataset_name(dataset: str, concept: str) -> str:
    """The name a concept goes by in a dataset (reversed in Dataset II)."""
    return reversed_name(concept) if dataset == "II" else concept


def _check(which: Sequence[str]) -> list[str]:
    """Upper-cased dataset names, with a clear error for unknown ones."""
    out = [w.strip().upper() for w in which]
    bad = [w for w in out if w not in DATASET_SIZES]
    if bad:
        raise ValueError(f"unknown dataset {bad[0]!r} (expected one of: {', '.join(DATASET_SIZES)})")
    return out


@dataclass(frozen=True)
class DatasetJob:
    """One concept of one dataset: the demonstrations a worker writes (picklable)."""

    dataset: str
    concept: str
    out_dir: Path
    seed: int
    count: int
    config: WorldConfig
    render: bool
    noise: NoiseConfig
    observations: str = "scene"


def write_dataset_job(job: DatasetJob) -> list[Path]:
    """A worker's entry point: write one concept's demonstrations of one dataset.

    Every demonstration's seed derives from (seed, concept, size, k), never from the worker.
    """
    name = dataset_name(job.dataset, job.concept)
    return write_demo_set(
        job.concept,
        None,
        name if name != job.concept else None,
        DATASET_SIZES[job.dataset],
        job.count,
        job.seed,
        job.out_dir / job.dataset / name,
        config=job.config,
        render=job.render,
        noise=job.noise,
        observations=job.observations,
    )


def write_datasets(
    out_dir: Path,
    seed: int,
    which: Sequence[str] = ("I", "II", "III"),
    count: int = 1,
    concepts: Sequence[str] = CURRICULUM,
    config: WorldConfig = WorldConfig(),
    render: bool = True,
    noise: NoiseConfig = NoiseConfig(),
    progress: bool = True,
    observations: str = "scene",
    parallel: ParallelConfig = ParallelConfig(),
) -> dict[str, list[Path]]:
    """Generate the chosen datasets under out_dir; the demo.json paths per dataset.

    Dataset II reuses Dataset I's seed, so its scenes are Dataset I's with the names reversed.
    `observations`: "scene" or "images" (images-only keyframes; see spg.demos.images_schema).
    `parallel` spreads the (dataset, concept) jobs over processes or Ray; the files are the same
    whatever the workers.
    """
    datasets = _check(which)
    jobs = [
        DatasetJob(d, c, out_dir, seed, count, config, render, noise, observations)
        for d in datasets
        for c in concepts
    ]
    columns = (
        TextColumn("{task.description}", markup=False),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
    )
    with Progress(*columns, console=Console(stderr=True), disable=not progress, transient=False) as bar:
        task = bar.add_task(f"demonstrations of Dataset {', '.join(datasets)}", total=len(jobs))
        written = run_all(write_dataset_job, jobs, parallel, on_done=lambda _i: bar.advance(task))
    out: dict[str, list[Path]] = {d: [] for d in datasets}
    for job, paths in zip(jobs, written):
        out[job.dataset] += paths
    return out

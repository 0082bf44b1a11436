"""The paper's evaluation datasets, physically simulated.

Dataset I: the 15 paper concepts, sizes 3-5, `count` demonstrations per size (default 1: three
per concept). Dataset II: the same scenes with reversed concept names (tower -> rewot).
Dataset III: sizes 6-10, for out-of-distribution tests. Layout:
``out_dir/<dataset>/<name>/<name>_<size>_<k>/demo.json`` (+ keyframe PNGs).
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType
from typing import Mapping, Sequence

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from spg.concepts import CURRICULUM, reversed_name
from spg.demos.generate import write_demo_set
from spg.demos.noise import NoiseConfig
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
) -> dict[str, list[Path]]:
    """Generate the chosen datasets under out_dir; the demo.json paths per dataset.

    Dataset II reuses Dataset I's seed, so its scenes are Dataset I's with the names reversed.
    `observations`: "scene" or "images" (images-only keyframes; see spg.demos.images_schema).
    """
    datasets = _check(which)
    total = sum(len(DATASET_SIZES[d]) * count * len(concepts) for d in datasets)
    out: dict[str, list[Path]] = {d: [] for d in datasets}
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=Console(stderr=True), disable=not progress, transient=False) as bar:
        job = bar.add_task("demonstrations", total=total)
        for d in datasets:
            for concept in concepts:
                name = dataset_name(d, concept)
                bar.update(job, description=f"Dataset {d}: {name}")
                out[d] += write_demo_set(
                    concept,
                    None,
                    name if name != concept else None,
                    DATASET_SIZES[d],
                    count,
                    seed,
                    out_dir / d / name,
                    config=config,
                    render=render,
                    noise=noise,
                    on_demo=lambda _p: bar.advance(job),
                    observations=observations,
                )
    return out

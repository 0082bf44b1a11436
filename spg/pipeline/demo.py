"""`spg demo`'s configuration: the main job with the baselines and every report section."""

from __future__ import annotations

from collections.abc import Collection

from spg.parallel import ParallelConfig
from spg.pipeline.demo_job import DemoConfig
from spg.pipeline.sections import SECTIONS, RunSettings
from spg.pipeline.sections.baselines import demo_baselines


def demo_config(seed: int, images: bool, parallel: ParallelConfig, skip: Collection[str] = ()) -> DemoConfig:
    """The main job of `spg demo`: measured baselines, then every section of SECTIONS not in `skip`,
    in report order; those marked alongside are made while the neural modules pre-train."""
    unknown = sorted(set(skip) - {s.name for s in SECTIONS})
    if unknown:
        raise ValueError(f"unknown report sections: {', '.join(unknown)}")
    cfg = DemoConfig(seed=seed, images=images, parallel=parallel, baselines=demo_baselines)
    run = RunSettings(seed=cfg.seed, neural_dir=cfg.neural_dir, neural=cfg.neural, parallel=cfg.parallel)
    made = [(entry, entry.maker(run)) for entry in SECTIONS if entry.name not in skip]
    return DemoConfig(
        seed=seed,
        images=images,
        parallel=parallel,
        baselines=demo_baselines,
        extra_sections=tuple(make for _, make in made),
        alongside=tuple(make for entry, make in made if entry.alongside),
    )

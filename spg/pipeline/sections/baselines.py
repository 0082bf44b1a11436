"""The baselines in `spg demo`: models trained on the run's learning demonstrations.

A model per dataset (spg.baselines.train.DEMO: the small architecture, its stopping rule, a
wall-clock budget each), trained while the neural modules pre-train, scored on the lattice on
SPG's test tasks, one scene per size (the demo's time). The physics rows are the stored
measurement of `benchmarks/bench_baseline.py`, shown in the data-scaling section.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable

from spg.baselines.evaluate import BaselineEvalConfig, baseline_notes, evaluate_baseline
from spg.baselines.train import DEMO, TrainConfig, load_demos, train_baseline
from spg.eval.results import EvalConfig, MeasuredBaseline

Log = Callable[[str], None]
# The lattice, one scene per size: scoring with physics here took ~2 min of the demo's critical path;
# the physics rows are the stored measurement of benchmarks/bench_baseline.py (the scaling section).
DEMO_EVAL = EvalConfig(physics=False, per_size=1, accuracy_seeds=(0,))
DEMO_OPTIONS = BaselineEvalConfig(accuracy_seeds=(0,), early_exit=True)


def demo_baselines(
    run_dir: Path, log: Log, config: TrainConfig = DEMO, seed: int = 0
) -> tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]:
    """Train a model on run_dir/data/I and one on run_dir/data/II; measure SD and SD+G rows."""
    cfg = dataclasses.replace(config, seed=seed)
    models = {}
    for ds in ("I", "II"):
        log(f"training the neural baseline (StructDiffusion-style) on Dataset {ds}'s learning demos")
        demos, files = load_demos([run_dir / "data" / ds])
        models[ds] = train_baseline(demos, cfg, "neural", lambda m: None, [str(f) for f in files])
    models["III"] = models["I"]
    log(
        "scoring the baselines SD and SD+G on the test tasks of Datasets I, II, III (lattice, one scene per size)"
    )
    rows = evaluate_baseline(models, ("I", "II", "III"), DEMO_EVAL, DEMO_OPTIONS)
    notes = [
        *baseline_notes(rows, models),
        f"demo: baseline models of width {cfg.d_model}, {cfg.diffusion_steps} diffusion steps, trained to their "
        f"stopping rule or {_budget(cfg)} each (see their notes for steps, time and fit); scored on the lattice, "
        "one scene per size, for the demo's time (the physics rows: the data-scaling section); "
        "`benchmarks/bench_baseline.py` trains the full model and measures the data-scaling curve",
    ]
    return rows, tuple(notes)


def _budget(cfg: TrainConfig) -> str:
    """'a 40 s budget' or 'no time budget'."""
    return f"a {cfg.max_seconds:.0f} s budget" if cfg.max_seconds else "no time budget"

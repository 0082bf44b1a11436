"""The baselines in `spg demo`: small models trained on the run's learning demonstrations.

Kept within a few seconds: a small model (spg.baselines.train.SMALL) per dataset, scored on the
lattice with one scene per size. `benchmarks/bench_baseline.py` trains the full model and scores
it with physics.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable

from spg.baselines.evaluate import BaselineEvalConfig, baseline_notes, evaluate_baseline
from spg.baselines.train import SMALL, TrainConfig, load_demos, train_baseline
from spg.eval.results import EvalConfig, MeasuredBaseline

Log = Callable[[str], None]
DEMO_EVAL = EvalConfig(physics=False, per_size=1, accuracy_seeds=(0,))
DEMO_OPTIONS = BaselineEvalConfig(accuracy_seeds=(0,), early_exit=True)


def demo_baselines(
    run_dir: Path, log: Log, config: TrainConfig = SMALL, seed: int = 0
) -> tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]:
    """Train a small model on run_dir/data/I and one on run_dir/data/II; measure SD and SD+G rows."""
    cfg = dataclasses.replace(config, seed=seed)
    models = {}
    for ds in ("I", "II"):
        log(f"training the small neural baseline (StructDiffusion-style) on Dataset {ds}'s learning demos")
        demos, files = load_demos([run_dir / "data" / ds])
        models[ds] = train_baseline(demos, cfg, "neural", lambda m: None, [str(f) for f in files])
    models["III"] = models["I"]
    log("scoring the baselines SD and SD+G on the test tasks of Datasets I, II, III (lattice)")
    rows = evaluate_baseline(models, ("I", "II", "III"), DEMO_EVAL, DEMO_OPTIONS)
    notes = [
        *baseline_notes(rows, models),
        f"demo: small baseline models ({cfg.steps} steps per network, width {cfg.d_model}); scored on the "
        "lattice (blocks put exactly at the predicted targets, nothing falls), one scene per size; "
        "`benchmarks/bench_baseline.py` trains the full model and scores it with physics",
    ]
    return rows, tuple(notes)

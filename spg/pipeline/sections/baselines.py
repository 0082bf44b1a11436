"""The baselines in `spg demo`: the stored models, re-measured on the run's learning demonstrations.

Training a baseline to its stopping rule takes ~12 min of a core; the demo has ~20 s per model
beside pre-training (0.6 edge per block on its training scenes at that budget). So the demo loads
the checkpoint trained once per learning dataset by `tools/train_demo_baselines.py`
(spg.baselines.demo_checkpoints: the `spg baseline train` command, seed, configuration and data digest
recorded next to it), re-measures its fit on this run's demonstrations of I and II (and says
whether they are the ones it learned from), and scores SD and SD+G on SPG's test tasks (on the
lattice, one scene per size: DEMO_EVAL). Without
a stored model (or with an unreadable one) it trains one within spg.baselines.train.DEMO's budget,
as before, and says so.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Callable

from spg.baselines.checkpoint import BaselineError, NeuralBaseline
from spg.baselines.demo_checkpoints import MODELS_DIR, load_stored
from spg.baselines.evaluate import BaselineEvalConfig, baseline_notes, evaluate_baseline
from spg.baselines.train import DEMO, TrainConfig, load_demos, train_baseline
from spg.eval.results import EvalConfig, MeasuredBaseline

Log = Callable[[str], None]
# The lattice, one scene per size, for the demo's time: with physics (the simulator of SPG's rows) the
# section took 141 s of CPU instead of ~30 (benchmarks/bench_baseline_section.py, 2026-12-23), about
# 70 s more on the demo's critical path than the 6 min it has; the physics rows of the same stored
# Dataset I model are the stored measurement of the data-scaling section (its 45-demonstration point).
DEMO_EVAL = EvalConfig(physics=False, per_size=1, accuracy_seeds=(0,))
DEMO_OPTIONS = BaselineEvalConfig(accuracy_seeds=(0,), early_exit=True)


def demo_model(
    dataset: str, run_dir: Path, log: Log, config: TrainConfig = DEMO, stored_dir: Path | None = MODELS_DIR
) -> tuple[NeuralBaseline, str]:
    """The model of a learning dataset and a note on it: the stored checkpoint with its fit
    re-measured on the run's demonstrations, or (none stored / unreadable) one trained here."""
    from spg.baselines.diagnostics import fit
    from spg.baselines.features import demo_example

    demos, files = load_demos([run_dir / "data" / dataset])
    if stored_dir is not None:
        try:
            stored = load_stored(dataset, stored_dir)
        except BaselineError as err:
            log(f"no usable stored baseline model for Dataset {dataset} ({err}); training one")
        else:
            now = fit(stored.model, demos, [demo_example(d) for d in demos])
            own = stored.trained_on(demos)
            training = {**stored.model.training, "demo_fit": {**now.to_dict(), "its_training_scenes": own}}
            rec = stored.record
            cmd = (rec.get("commands") or ["?"])[-1]
            whose = (
                "its own training scenes"
                if own
                else "NOT its training scenes (this run's seed differs from the model's data)"
            )
            note = (
                f"demo: baseline model for Dataset {dataset}: the stored checkpoint "
                f"spg/baselines/models/{stored.model.path.name if stored.model.path else '?'} (`{cmd}` on "
                f"{rec.get('demonstrations')} demonstrations, {rec.get('steps')} steps, {rec.get('seconds')} s; "
                "record: spg/baselines/models/demo_models.json); re-measured here on this run's "
                f"{len(demos)} learning demonstrations, {whose}: {now.error:.3f} edges/block, IoU {now.iou:.3f}"
            )
            log(note)
            return dataclasses.replace(stored.model, training=training), note
    model = train_baseline(demos, config, "neural", lambda m: None, [str(f) for f in files])
    tr = model.training["fit"]["training"]
    note = (
        f"demo: baseline model for Dataset {dataset} trained in this run (no stored model): width "
        f"{config.d_model}, {config.diffusion_steps} diffusion steps, {model.training['steps']} steps in "
        f"{model.training['seconds']} s ({_budget(config)}): training scenes {tr['error_edges']} edges/block, "
        f"IoU {tr['iou']}"
    )
    return model, note


def demo_baselines(
    run_dir: Path,
    log: Log,
    config: TrainConfig = DEMO,
    seed: int = 0,
    stored_dir: Path | None = MODELS_DIR,
    eval_config: EvalConfig = DEMO_EVAL,
) -> tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]:
    """A model for data/I (also Dataset III's) and one for data/II; measure SD and SD+G rows."""
    cfg = dataclasses.replace(config, seed=seed)
    models, notes = {}, []
    for ds in ("I", "II"):
        log(f"the neural baseline (StructDiffusion-style) of Dataset {ds}'s learning demos")
        models[ds], note = demo_model(ds, run_dir, log, cfg, stored_dir)
        notes.append(note)
    models["III"] = models["I"]
    where = "physics" if eval_config.physics else "the lattice"
    log(f"scoring the baselines SD and SD+G on the test tasks of Datasets I, II, III ({where})")
    rows = evaluate_baseline(models, ("I", "II", "III"), eval_config, DEMO_OPTIONS)
    scenes = f"{eval_config.per_size} scene(s) per size" if eval_config.per_size else "SPG's scenes"
    notes = [
        *baseline_notes(rows, models),
        *notes,
        f"demo: the baseline rows are scored {_how(rows[0].execution if rows else where)} on SPG's test tasks, "
        f"{scenes}, for the demo's time (SPG's rows: physics, 2 per size on I and II, 1 on III)"
        + (
            "; the physics rows of the same Dataset I model (spg/baselines/models/demo_I.pt, all of SPG's "
            "scenes) are the 45-demonstration point of the data-scaling section"
            if not eval_config.physics
            else ""
        )
        + "; `benchmarks/bench_baseline.py` measures them and the data-scaling curve",
    ]
    return rows, tuple(notes)


def _how(execution: str) -> str:
    """'with physics' or 'on the lattice'."""
    return "with physics" if execution == "physics" else "on the lattice"


def _budget(cfg: TrainConfig) -> str:
    """'a 40 s budget' or 'no time budget'."""
    return f"a {cfg.max_seconds:.0f} s budget" if cfg.max_seconds else "no time budget"

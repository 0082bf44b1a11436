"""Train the baseline models `spg demo` loads (spg.baselines.demo_checkpoints) and write their record.

One command from a fresh clone: the learning demonstrations of Datasets I and II that `spg demo
--seed 0` writes (`spg demos datasets --seed 0 --which I,II --no-images`), then per dataset the
model `spg baseline train --data DATA/<ds> --out spg/baselines/models/demo_<ds>.pt --seed 0
OPTIONS` trains (the default configuration and its stopping rule; OPTIONS: RECIPES below), then
spg/baselines/models/demo_models.json: the commands, seed, configuration, data digest and training
record of each. --record-only writes the record of checkpoints already there (trained by those
commands) without training.

    .venv/bin/python tools/train_demo_baselines.py [--data DIR] [--datasets I,II] [--seed 0]
        [--record-only]

Both have a wall-clock budget of 1 500 s of wall time on the shared 2-core machine (both denoisers
stopped by their rule within it, the selectors on their time share), so a re-run on another machine
stops at another step and gives close, not identical, weights; the record keeps the steps.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

from spg.baselines.checkpoint import load_baseline, save_baseline
from spg.baselines.demo_checkpoints import MODELS_DIR, checkpoint_name, record_entry, write_record
from spg.baselines.train import TrainConfig, load_demos, train_baseline

# Per dataset: the options of `spg baseline train` beyond --data, --out, --seed (TrainConfig fields).
RECIPES: dict[str, dict[str, float | int]] = {"I": {"max_seconds": 1500.0}, "II": {"max_seconds": 1500.0}}


def main() -> None:
    """Generate (or reuse) the data, train each dataset's model, write the record."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=None, help="a folder with I/ and II/ (default: generate)")
    ap.add_argument("--datasets", default="I,II")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=MODELS_DIR)
    ap.add_argument("--record-only", action="store_true", help="record the checkpoints already there")
    args = ap.parse_args()
    datasets = [d for d in args.datasets.split(",") if d]
    data = args.data
    data_cmd = f"spg demos datasets --out DATA --seed {args.seed} --which I,II --no-images"
    if data is None:
        from spg.demos.datasets import write_datasets

        data = Path(tempfile.mkdtemp(prefix="demo_baselines_"))
        write_datasets(data, args.seed, ("I", "II"), render=False, progress=False)
        print(f"learning demonstrations of I and II ({data_cmd}): {data}", flush=True)
    entries = {}
    for ds in datasets:
        recipe = RECIPES.get(ds, {})
        demos, files = load_demos([data / ds])
        path = args.out / checkpoint_name(ds)
        train_cmd = (
            f"spg baseline train --data DATA/{ds} --out spg/baselines/models/{path.name} "
            f"--seed {args.seed}" + "".join(f" --{k.replace('_', '-')} {v:g}" for k, v in recipe.items())
        )
        if not args.record_only:
            cfg = dataclasses.replace(TrainConfig(), seed=args.seed, **recipe)  # type: ignore[arg-type]
            model = train_baseline(
                demos, cfg, log=lambda m: print(f"  {m}", flush=True), sources=[str(f) for f in files]
            )
            save_baseline(model, path)
        model = load_baseline(path)
        entries[ds] = record_entry(model, demos, [data_cmd, train_cmd])
        fit = entries[ds]["fit"]["training"]
        print(
            f"Dataset {ds}: {path} - {entries[ds]['steps']} steps, {entries[ds]['seconds']} s, "
            f"training scenes {fit['error_edges']} edges/block, IoU {fit['iou']}",
            flush=True,
        )
    print(f"record: {write_record(entries, args.out)}")


if __name__ == "__main__":
    main()

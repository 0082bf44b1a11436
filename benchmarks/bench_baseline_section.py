"""Time the baseline section of `make demo` (spg.pipeline.sections.baselines.demo_baselines): its CPU and wall time.

The section loads the stored model of each learning dataset (spg.baselines.demo_checkpoints; without one it
trains one within spg.baselines.train.DEMO's budget), re-measures its fit on a run folder's
data/I and data/II (the learning demonstrations `make demo` generates) and scores SD and SD+G on
Datasets I, II, III (spg.pipeline.sections.baselines.DEMO_EVAL: the lattice, one scene per size). It
runs beside pre-training in `make demo`. Without --run, the learning demonstrations of I and II
are generated first (PyBullet, no images).

    .venv/bin/python benchmarks/bench_baseline_section.py [--run RUN_DIR] [--seed S]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Any

from spg.pipeline.sections.baselines import demo_baselines


def main() -> None:
    """Generate (or reuse) the data, run the section, print its times and rows."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", type=Path, default=None, help="a run folder holding data/I and data/II")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    run = args.run
    if run is None:
        from spg.demos.datasets import write_datasets

        run = Path(tempfile.mkdtemp(prefix="bench_baseline_section_"))
        t = time.perf_counter()
        write_datasets(run / "data", args.seed, ("I", "II"), render=False, progress=False)
        print(
            f"learning demonstrations of I and II generated in {time.perf_counter() - t:.1f} s: {run / 'data'}"
        )
    wall, cpu = time.perf_counter(), time.process_time()
    rows, _ = demo_baselines(run, lambda m: None, seed=args.seed)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"baseline section: {cpu:.1f} s CPU, {wall:.1f} s wall")
    for ds, rec in rows[0].training.items():
        record: dict[str, Any] = dict(rec)
        fit = record.get("fit", {}).get("training", {})
        now = record.get("demo_fit")
        again = (
            f"; re-measured on this run's demonstrations ({'its' if now['its_training_scenes'] else 'NOT its'} "
            f"training scenes): {now['error_edges']} edges/block, IoU {now['iou']}"
            if now
            else ""
        )
        print(
            f"  Dataset {ds} model: {record.get('demonstrations')} demonstrations, {record.get('steps')} "
            f"steps, {record.get('seconds')} s, training scenes {fit.get('error_edges')} edges/block, "
            f"IoU {fit.get('iou')}{again}"
        )
    for r in rows:
        cells = ", ".join(f"{s.dataset} {s.kind} IoU {s.iou.mean:.3f}" for s in r.summaries)
        print(f"  {r.model} ({r.execution}, {r.seconds:.1f} s): {cells}")


if __name__ == "__main__":
    main()

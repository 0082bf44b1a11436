"""Time the baseline section of `make demo` (spg.pipeline.sections.baselines.demo_baselines): its CPU and wall time.

The section trains the small model on a run folder's data/I and data/II (the learning
demonstrations `make demo` generates) and scores SD and SD+G on Datasets I, II, III (lattice).
Without --run, the learning demonstrations of I and II are generated first (PyBullet, no images),
as `make demo` does; the budget of a report section is about 20 s.

    .venv/bin/python benchmarks/bench_baseline_section.py [--run RUN_DIR] [--seed S]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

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
    print(f"baseline section: {cpu:.1f} s CPU, {wall:.1f} s wall (budget about 20 s)")
    for r in rows:
        cells = ", ".join(f"{s.dataset} {s.kind} IoU {s.iou.mean:.2f}" for s in r.summaries)
        print(f"  {r.model}: {cells}")


if __name__ == "__main__":
    main()

"""Cost curves: evaluation time against workers, learning time against library and demonstration size.

    python benchmarks/bench_scale.py [--workers 1,2] [--library-sizes 15,100,1000] [--demo-sizes 3,10,20]
                                     [--unpruned-max 100] [--datasets I,II,III] [--per-size 0]
                                     [--json OUT.json] [--png OUT.png]

1. `spg eval`'s work (the paper's programs as the learned library, Dataset I with physics) on
   1 and on N workers: seconds and the ratio (target on 2 cores: <= 0.6).
2. Learning `staircase` from three demonstrations with a library of 15, 100, 1 000 concepts (the
   9 simple paper concepts plus synthetic ones), with and without macro pruning
   (spg.plan.relevance): seconds, and whether it was learned.
3. Learning `row` from demonstrations of sizes around 3, 10 and 20 blocks.

The measuring lives in spg.eval.cost_curves (the `spg demo` report plots a small run of the same).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from spg.eval.cost_curves import CurvesConfig, measure, plot_curves


def _ints(text: str) -> tuple[int, ...]:
    return tuple(int(v) for v in text.split(","))


def main() -> None:
    """Run the three curves and print them."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--library-sizes", default="15,100,1000")
    ap.add_argument("--demo-sizes", default="3,10,20")
    ap.add_argument("--unpruned-max", type=int, default=100, help="Largest library also run without pruning.")
    ap.add_argument(
        "--datasets", default="I", help="Datasets evaluated (I,II,III: 255 tasks with --per-size 0)."
    )
    ap.add_argument(
        "--per-size",
        type=int,
        default=1,
        help="Evaluation tasks per concept and size (0: the datasets' defaults).",
    )
    ap.add_argument("--json", type=Path)
    ap.add_argument("--png", type=Path)
    args = ap.parse_args()
    config = CurvesConfig(
        workers=_ints(args.workers),
        eval_datasets=tuple(args.datasets.split(",")),
        eval_per_size=args.per_size or None,
        library_sizes=_ints(args.library_sizes),
        unpruned_max=args.unpruned_max,
        demo_sizes=_ints(args.demo_sizes),
    )
    curves = measure(config, log=print)
    print(json.dumps(curves.to_json(), indent=1))
    if args.json:
        args.json.write_text(json.dumps(curves.to_json(), indent=1))
    if args.png:
        plot_curves(curves, args.png)


if __name__ == "__main__":
    main()

"""Learning beside a large library, library load/save; and the cost curves of spg.scale.

    python benchmarks/bench_scale.py [--sizes 15,100,1000,10000] [--concepts castle,staircase]
                                     [--repeats 3] [--json OUT.json]
    python benchmarks/bench_scale.py --curves [spg.scale's options: see --help]

Library size (the default): for each size, the paper's 15 concepts plus synthetic ones
(spg.library.synthetic: loops of small towers and rows, walls, castle-like sequences, loops of
head moves; many fit parts of the demonstrations) are saved (with the library's index) and
loaded back, then each concept is learned from three lattice demonstrations beside the loaded
library, as `spg learn` would in a fresh process (the planner's remembered tables are dropped
before every run). Printed per size: save and load seconds, and per concept the median learn
seconds over the repeats, whether it was learned, and the ratio to the 15-concept time measured
in the same run (targets: <= 1.3 at 1 000, <= 2 at 10 000).

`--curves` runs the older curves instead: evaluation time against workers, learning staircase
against library size with and without pruning, and against demonstration size (spg.scale).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from spg.demos.types import Demonstration
from spg.eval.reference import paper_library
from spg.library.learner import LearnConfig, LearningError, learn_concept
from spg.library.store import Library, load_library, save_library
from spg.library.synthetic import scale_demos, with_synthetic
from spg.plan.api import forget_tables


def learn_seconds(demos: list[Demonstration], library: Library, repeats: int) -> tuple[float, bool, str]:
    """Median seconds to learn, whether every run learned, and the program of the last run."""
    times, ok, source = [], True, ""
    for _ in range(repeats):
        forget_tables()
        t = time.perf_counter()
        try:
            source = learn_concept(demos, library, LearnConfig()).entry.concept.source
        except LearningError as err:
            ok, source = False, str(err)
        times.append(time.perf_counter() - t)
    return statistics.median(times), ok, source


def library_scale(sizes: list[int], concepts: list[str], repeats: int) -> dict[str, object]:
    """Save/load and learn times per library size (see the module docstring)."""
    demos = {c: scale_demos(c) for c in concepts}
    rows: list[dict[str, object]] = []
    base: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for size in sizes:
            t = time.perf_counter()
            built = with_synthetic(paper_library("I"), max(0, size - 15))
            build_s = time.perf_counter() - t
            path = Path(tmp) / f"lib{size}.json"
            t = time.perf_counter()
            save_library(built, path)
            save_s = time.perf_counter() - t
            t = time.perf_counter()
            library = load_library(path)
            load_s = time.perf_counter() - t
            print(
                f"{len(library.names):6d} concepts: build {build_s:6.2f} s, save+index {save_s:6.2f} s, "
                f"load {load_s:6.2f} s",
                flush=True,
            )
            for c in concepts:
                s, ok, source = learn_seconds(demos[c], library, repeats)
                base.setdefault(c, s)
                ratio = s / base[c]
                print(f"    learn {c:10s} {s:6.2f} s  learned={ok}  x{ratio:.2f} of 15", flush=True)
                rows.append(
                    {
                        "concepts": len(library.names),
                        "concept": c,
                        "seconds": s,
                        "learned": ok,
                        "ratio_to_15": ratio,
                        "program": source,
                        "build_s": build_s,
                        "save_s": save_s,
                        "load_s": load_s,
                    }
                )
    return {"repeats": repeats, "rows": rows}


def main() -> None:
    """Run the library-size measurement (or, with --curves, spg.scale's curves)."""
    if "--curves" in sys.argv:
        sys.argv.remove("--curves")
        curves_main()
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="15,100,1000,10000")
    ap.add_argument("--concepts", default="castle,staircase")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()
    sizes = [int(v) for v in args.sizes.split(",")]
    if sizes[0] != 15:
        sizes = [15, *sizes]  # the baseline of the ratios, measured in the same run
    out = library_scale(sizes, [c.strip() for c in args.concepts.split(",")], args.repeats)
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


def curves_main() -> None:
    """spg.scale's three cost curves (evaluation workers, library and demonstration size)."""
    from spg.scale import CurvesConfig, measure, plot_curves

    def ints(text: str) -> tuple[int, ...]:
        return tuple(int(v) for v in text.split(","))

    ap = argparse.ArgumentParser(description="spg.scale's cost curves")
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--library-sizes", default="15,100,1000")
    ap.add_argument("--demo-sizes", default="3,10,20")
    ap.add_argument("--unpruned-max", type=int, default=100, help="Largest library also run without pruning.")
    ap.add_argument(
        "--datasets", default="I", help="Datasets evaluated (I,II,III: 255 tasks with --per-size 0)."
    )
    ap.add_argument(
        "--per-size", type=int, default=1, help="Evaluation tasks per concept and size (0: defaults)."
    )
    ap.add_argument("--json", type=Path)
    ap.add_argument("--png", type=Path)
    args = ap.parse_args()
    config = CurvesConfig(
        workers=ints(args.workers),
        eval_datasets=tuple(args.datasets.split(",")),
        eval_per_size=args.per_size or None,
        library_sizes=ints(args.library_sizes),
        unpruned_max=args.unpruned_max,
        demo_sizes=ints(args.demo_sizes),
    )
    curves = measure(config, log=print)
    print(json.dumps(curves.to_json(), indent=1))
    if args.json:
        args.json.write_text(json.dumps(curves.to_json(), indent=1))
    if args.png:
        plot_curves(curves, args.png)


if __name__ == "__main__":
    main()

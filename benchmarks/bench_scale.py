"""Learning beside a large library, library load/save; and the cost curves of spg.eval.cost_curves.

    python benchmarks/bench_scale.py [--sizes 15,100,1000,10000] [--concepts castle,staircase]
                                     [--repeats 3] [--json OUT.json]
    python benchmarks/bench_scale.py --curves [spg.eval.cost_curves' options: see --help]

Library size (the default): for each size, the paper's 15 concepts plus synthetic ones
(spg.library.synthetic: loops of small towers and rows, walls, castle-like sequences, loops of
head moves; many fit parts of the demonstrations) are saved (with the library's index) and
loaded back, then each concept is learned from three lattice demonstrations beside the loaded
library, as `spg learn` would in a fresh process (the planner's remembered tables are dropped
before every run). Printed per size: save and load seconds, and per concept the median learn
seconds over the repeats, whether it was learned, and the ratio to the 15-concept time measured
in the same run (targets: <= 1.3 at 1 000, <= 2 at 10 000).

`--curves` runs the older curves instead: evaluation time against workers, learning staircase
against library size with and without pruning, and against demonstration size
(spg.eval.cost_curves; the `spg demo` report plots a small run of the same).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

from spg.eval.reference import paper_library
from spg.ground.demonstration import Demonstration
from spg.library.learner import LearnConfig, LearningError, learn_concept
from spg.library.store import Library, load_library, save_library
from spg.library.synthetic import scale_demos, with_synthetic
from spg.plan.api import forget_tables


def learn_once(demos: list[Demonstration], library: Library) -> tuple[float, bool, str]:
    """Seconds to learn as a fresh `spg learn` would (no remembered tables), learned?, the program."""
    forget_tables()
    t = time.perf_counter()
    try:
        source = learn_concept(demos, library, LearnConfig()).entry.concept.source
        ok = True
    except LearningError as err:
        ok, source = False, str(err)
    return time.perf_counter() - t, ok, source


def library_scale(sizes: list[int], concepts: list[str], repeats: int) -> dict[str, object]:
    """Save/load and learn times per library size (see the module docstring).

    The runs are interleaved (every size once, then again ...), so that a change of the
    machine's load touches every size alike; the medians are compared.
    """
    demos = {c: scale_demos(c) for c in concepts}
    libraries: dict[int, Library] = {}
    io: dict[int, dict[str, float]] = {}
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
            libraries[size] = load_library(path)
            load_s = time.perf_counter() - t
            io[size] = {"build_s": build_s, "save_s": save_s, "load_s": load_s}
            print(
                f"{len(libraries[size].names):6d} concepts: build {build_s:6.2f} s, "
                f"save+index {save_s:6.2f} s, load {load_s:6.2f} s",
                flush=True,
            )
    runs: dict[tuple[int, str], list[tuple[float, bool, str]]] = {}
    for r in range(repeats):
        for size in sizes:
            for c in concepts:
                runs.setdefault((size, c), []).append(learn_once(demos[c], libraries[size]))
        print(f"  round {r + 1} of {repeats} done", flush=True)
    rows: list[dict[str, object]] = []
    for c in concepts:
        base = statistics.median(s for s, _, _ in runs[(sizes[0], c)])
        for size in sizes:
            got = runs[(size, c)]
            med = statistics.median(s for s, _, _ in got)
            ok = all(o for _, o, _ in got)
            print(
                f"  learn {c:10s} beside {len(libraries[size].names):6d}: {med:6.2f} s (median of "
                f"{repeats})  learned={ok}  x{med / base:.2f} of {sizes[0]}",
                flush=True,
            )
            rows.append(
                {
                    "concepts": len(libraries[size].names),
                    "concept": c,
                    "seconds": med,
                    "all_seconds": [s for s, _, _ in got],
                    "learned": ok,
                    "ratio_to_15": med / base,
                    "program": got[-1][2],
                    **io[size],
                }
            )
    return {"repeats": repeats, "rows": rows}


def main() -> None:
    """Run the library-size measurement (or, with --curves, spg.eval.cost_curves' curves)."""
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
    """spg.eval.cost_curves' three cost curves (evaluation workers, library and demonstration size)."""
    from spg.eval.cost_curves import CurvesConfig, measure, plot_curves

    def ints(text: str) -> tuple[int, ...]:
        return tuple(int(v) for v in text.split(","))

    ap = argparse.ArgumentParser(description="spg.eval.cost_curves' cost curves")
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

"""Cost curves: evaluation time against workers, learning time against library and demonstration size.

    python benchmarks/bench_scale.py [--workers 1,2] [--library-sizes 15,100,1000] [--demo-sizes 3,10,20]
                                     [--json OUT.json] [--png OUT.png]

1. `spg eval`'s work (the paper's programs as the learned library, Dataset I with physics) on
   1 and on N workers: seconds and the ratio (target on 2 cores: <= 0.6).
2. Learning `staircase` from three demonstrations with a library of 15, 100, 1 000 concepts (the
   9 simple paper concepts plus synthetic ones), with and without macro pruning
   (spg.plan.relevance): seconds, and macros the search offered.
3. Learning `row` from demonstrations of sizes around 3, 10 and 20 blocks.
"""

from __future__ import annotations

import argparse
import itertools
import json
import time
from pathlib import Path

import numpy as np

from spg.concepts import SIMPLE_CONCEPTS, paper_concepts
from spg.demos.synthetic import lattice_demo
from spg.demos.types import TaskSpec
from spg.eval.evaluate import evaluate
from spg.eval.reference import paper_library
from spg.eval.results import EvalConfig
from spg.library.learner import LearnConfig, learn_concept
from spg.library.store import Library, Provenance, add_program
from spg.parallel import ParallelConfig
from spg.plan.abstract_model import ModelLimits
from spg.plan.api import PlanConfig

DIRS = ("right", "left", "back", "front", "top")


def synthetic_program(k: int) -> str:
    """The k-th synthetic concept: a loop placing one block, then a distinct sequence of head moves."""
    patterns = itertools.chain.from_iterable(itertools.product(DIRS, repeat=n) for n in range(1, 6))
    moves = next(itertools.islice(patterns, k, None))
    body = "".join(f"        move_head(dir='{d}')\n" for d in moves)
    return f"def syn_{k:04d}(n, objects):\n    for _ in range(n):\n        keep_at_head(obj=objects)\n{body}"


def library_of(size: int) -> Library:
    """The 9 simple paper concepts plus synthetic ones, `size` concepts in all."""
    lib = paper_library("I").restricted(SIMPLE_CONCEPTS)
    extra = "\n\n".join(synthetic_program(k) for k in range(max(0, size - len(lib.names))))
    return add_program(lib, extra, "<synthetic>", Provenance(origin="hand-written")) if extra else lib


def demos_of(concept: str, sizes: tuple[int, ...], seed: int = 0) -> list:
    """Lattice demonstrations of the paper's concept at the sizes."""
    gold = paper_concepts()
    return [
        lattice_demo(gold, TaskSpec(concept, (s,), "red", "cube"), np.random.default_rng([seed, s]))
        for s in sizes
    ]


def time_learning(demos: list, library: Library, prune: bool) -> tuple[float, bool]:
    """Seconds to learn the demonstrations' concept, and whether it was learned."""
    cfg = LearnConfig(plan=PlanConfig(limits=ModelLimits(prune_macros=prune)))
    t = time.perf_counter()
    try:
        learn_concept(demos, library, cfg)
        ok = True
    except Exception:  # noqa: BLE001 - a failure is a data point here
        ok = False
    return time.perf_counter() - t, ok


def main() -> None:
    """Run the three curves and print them."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", default="1,2")
    ap.add_argument("--library-sizes", default="15,100,1000")
    ap.add_argument("--demo-sizes", default="3,10,20")
    ap.add_argument("--unpruned-max", type=int, default=100, help="Largest library also run without pruning.")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--png", type=Path)
    args = ap.parse_args()
    out: dict[str, list[dict[str, object]]] = {"eval": [], "library": [], "demo_size": []}

    print("== evaluation time against workers (Dataset I, physics, the paper's programs) ==")
    lib = paper_library("I")
    cfg = EvalConfig(physics=True, fast_path=False, per_size=1)
    base = None
    for n in (int(w) for w in args.workers.split(",")):
        t = time.perf_counter()
        rep = evaluate(lib, ("I",), cfg, progress=False, parallel=ParallelConfig(workers=n))
        s = time.perf_counter() - t
        base = base or s
        out["eval"].append({"workers": n, "seconds": s, "tasks": len(rep.tasks), "ratio": s / base})
        print(f"workers {n}: {s:6.1f} s for {len(rep.tasks)} tasks  (x{s / base:.2f} of 1 worker)")

    print("\n== learning staircase (3 demos, sizes 3-5) against library size ==")
    demos = demos_of("staircase", (3, 4, 5))
    for size in (int(v) for v in args.library_sizes.split(",")):
        library = library_of(size)
        for prune in (True, False):
            if not prune and size > args.unpruned_max:
                continue
            s, ok = time_learning(demos, library, prune)
            out["library"].append({"concepts": size, "pruned": prune, "seconds": s, "learned": ok})
            print(f"{size:5d} concepts, {'pruned  ' if prune else 'unpruned'}: {s:7.2f} s  learned={ok}")

    print("\n== learning row against demonstration size (3 demos) ==")
    for n in (int(v) for v in args.demo_sizes.split(",")):
        sizes = (max(1, n - 1), n, n + 1) if n > 3 else (3, 4, 5)
        s, ok = time_learning(demos_of("row", sizes), Library(), True)
        out["demo_size"].append({"blocks": n, "sizes": list(sizes), "seconds": s, "learned": ok})
        print(f"row sizes {sizes}: {s:6.2f} s  learned={ok}")

    if args.json:
        args.json.write_text(json.dumps(out, indent=1))
    if args.png:
        plot(out, args.png)


def plot(data: dict[str, list[dict[str, object]]], path: Path) -> Path:
    """The three curves side by side."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12, 3.6), dpi=100)
    FigureCanvasAgg(fig)
    a, b, c = fig.subplots(1, 3)
    a.plot([r["workers"] for r in data["eval"]], [r["seconds"] for r in data["eval"]], "o-")
    a.set(xlabel="workers", ylabel="seconds", title="evaluation (Dataset I, physics)")
    for prune, style in ((True, "o-"), (False, "s--")):
        rows = [r for r in data["library"] if r["pruned"] is prune]
        b.plot(
            [r["concepts"] for r in rows],
            [r["seconds"] for r in rows],
            style,
            label="pruned" if prune else "all macros",
        )
    b.set(xscale="log", xlabel="library concepts", ylabel="seconds", title="learning staircase")
    b.legend()
    c.plot([r["blocks"] for r in data["demo_size"]], [r["seconds"] for r in data["demo_size"]], "o-")
    c.set(xlabel="blocks per demonstration", ylabel="seconds", title="learning row")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


if __name__ == "__main__":
    main()

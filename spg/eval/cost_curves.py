"""Measure the three cost curves (docs/design.md, "Scale").

1. `spg eval`'s work (the paper's programs as the learned library, physics) on 1 and on N
   workers: seconds, and the ratio to one worker.
2. Learning `staircase` from three demonstrations with a library of 15, 100, 1 000 concepts (the
   9 simple paper concepts plus synthetic ones), with and without macro pruning
   (spg.plan.relevance): seconds, and whether it was learned.
3. Learning `row` from three demonstrations of about 3, 10 and 20 blocks.

`benchmarks/bench_scale.py` runs the full sizes; the `spg demo` report a small run of the same.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from spg.concepts import CURRICULUM, SIMPLE_CONCEPTS, paper_concepts
from spg.demos.synthetic import lattice_demo
from spg.eval.evaluate import evaluate
from spg.eval.reference import paper_library
from spg.eval.results import EvalConfig
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.library.learner import LearnConfig, learn_concept
from spg.library.store import Library, Provenance, add_program
from spg.parallel import ParallelConfig
from spg.plan.abstract_model import ModelLimits
from spg.plan.api import PlanConfig

DIRS = ("right", "left", "back", "front", "top")
Log = Callable[[str], None]


@dataclass(frozen=True)
class CurvesConfig:
    """What to measure.

    workers: worker counts of the evaluation curve (the first is the baseline of the ratio).
    eval_datasets: the datasets whose test tasks are evaluated (III is learned as I).
    eval_concepts: the paper concepts whose test tasks are evaluated (() = all 15).
    eval_per_size: test tasks per concept and size (None: each dataset's default, 255 tasks
        for I, II and III).
    library_sizes: concepts in the library when learning staircase.
    unpruned_max: the largest library also learned with every macro offered (no pruning).
    demo_sizes: about how many blocks each demonstration of `row` has.
    """

    workers: tuple[int, ...] = (1, 2)
    eval_datasets: tuple[str, ...] = ("I",)
    eval_concepts: tuple[str, ...] = ()
    eval_per_size: int | None = 1
    library_sizes: tuple[int, ...] = (15, 100, 1000)
    unpruned_max: int = 100
    demo_sizes: tuple[int, ...] = (3, 10, 20)


@dataclass(frozen=True)
class EvalPoint:
    """Evaluation on `workers` processes: wall seconds, tasks, ratio to the first point."""

    workers: int
    seconds: float
    tasks: int
    ratio: float


@dataclass(frozen=True)
class LibraryPoint:
    """Learning staircase with `concepts` in the library: seconds, pruned or not, learned or not."""

    concepts: int
    pruned: bool
    seconds: float
    learned: bool


@dataclass(frozen=True)
class DemoSizePoint:
    """Learning row from demonstrations of `sizes` (about `blocks` blocks each): seconds, learned."""

    blocks: int
    sizes: tuple[int, ...]
    seconds: float
    learned: bool


@dataclass(frozen=True)
class CostCurves:
    """The three curves."""

    eval: tuple[EvalPoint, ...]
    library: tuple[LibraryPoint, ...]
    demo_size: tuple[DemoSizePoint, ...]

    def to_json(self) -> dict[str, list[dict[str, object]]]:
        """JSON-serialisable form: one list of points per curve."""
        return {
            "eval": [asdict(p) for p in self.eval],
            "library": [asdict(p) for p in self.library],
            "demo_size": [{**asdict(p), "sizes": list(p.sizes)} for p in self.demo_size],
        }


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


def demos_of(concept: str, sizes: Sequence[int], seed: int = 0) -> list[Demonstration]:
    """Lattice demonstrations of the paper's concept at the sizes (red cubes)."""
    gold = paper_concepts()
    return [
        lattice_demo(gold, TaskSpec(concept, (s,), "red", "cube"), np.random.default_rng([seed, s]))
        for s in sizes
    ]


def time_learning(demos: list[Demonstration], library: Library, prune: bool) -> tuple[float, bool]:
    """Seconds to learn the demonstrations' concept, and whether it was learned."""
    cfg = LearnConfig(plan=PlanConfig(limits=ModelLimits(prune_macros=prune)))
    t = time.perf_counter()
    try:
        learn_concept(demos, library, cfg)
        ok = True
    except Exception:  # noqa: BLE001 - a failure is a data point here
        ok = False
    return time.perf_counter() - t, ok


def eval_curve(config: CurvesConfig, log: Log) -> tuple[EvalPoint, ...]:
    """The test tasks (physics, no fast path; the paper's programs) evaluated on each worker count."""
    lib = {"I": paper_library("I"), "II": paper_library("II")}
    cfg = EvalConfig(
        physics=True, fast_path=False, per_size=config.eval_per_size, concepts=config.eval_concepts
    )
    points: list[EvalPoint] = []
    for n in config.workers:
        t = time.perf_counter()
        rep = evaluate(lib, config.eval_datasets, cfg, progress=False, parallel=ParallelConfig(workers=n))
        s = time.perf_counter() - t
        base = points[0].seconds if points else s
        points.append(EvalPoint(n, s, len(rep.tasks), s / base))
        log(
            f"workers {n}: {s:6.1f} s for {len(rep.tasks)} tasks  (x{s / base:.2f} of {config.workers[0]} worker)"
        )
    return tuple(points)


def library_curve(config: CurvesConfig, log: Log) -> tuple[LibraryPoint, ...]:
    """Learning staircase (3 demonstrations, sizes 3-5) against the library's size."""
    demos = demos_of("staircase", (3, 4, 5))
    points = []
    for size in config.library_sizes:
        library = library_of(size)
        for prune in (True, False):
            if not prune and size > config.unpruned_max:
                continue
            s, ok = time_learning(demos, library, prune)
            points.append(LibraryPoint(size, prune, s, ok))
            log(f"{size:5d} concepts, {'pruned  ' if prune else 'unpruned'}: {s:7.2f} s  learned={ok}")
    return tuple(points)


def demo_size_curve(config: CurvesConfig, log: Log) -> tuple[DemoSizePoint, ...]:
    """Learning row from three demonstrations of about n blocks each (n-1, n, n+1; 3-5 for n <= 3)."""
    points = []
    for n in config.demo_sizes:
        sizes = (max(1, n - 1), n, n + 1) if n > 3 else (3, 4, 5)
        s, ok = time_learning(demos_of("row", sizes), Library(), True)
        points.append(DemoSizePoint(n, sizes, s, ok))
        log(f"row sizes {sizes}: {s:6.2f} s  learned={ok}")
    return tuple(points)


def measure(config: CurvesConfig = CurvesConfig(), log: Log = print) -> CostCurves:
    """The three curves, each point printed through `log` as it is measured."""
    names = config.eval_concepts or CURRICULUM
    which = ", ".join(config.eval_datasets)
    log(
        f"== evaluation time against workers (Dataset {which}: {len(names)} concepts, physics, paper programs) =="
    )
    ev = eval_curve(config, log)
    log("== learning staircase (3 demos, sizes 3-5) against library size ==")
    lib = library_curve(config, log)
    log("== learning row against demonstration size (3 demos) ==")
    return CostCurves(ev, lib, demo_size_curve(config, log))


def plot_curves(curves: CostCurves, path: Path) -> Path:
    """Write the curves to `path` (PNG; folders created); returns the path."""
    fig = Figure(figsize=(12, 3.6), dpi=100)
    FigureCanvasAgg(fig)
    a, b, c = fig.subplots(1, 3)
    a.plot([p.workers for p in curves.eval], [p.seconds for p in curves.eval], "o-")
    tasks = curves.eval[0].tasks if curves.eval else 0
    a.set(xlabel="workers", ylabel="seconds", title=f"evaluation ({tasks} tasks, physics)")
    a.set_xticks([p.workers for p in curves.eval])
    a.set_ylim(bottom=0)
    for prune, style in ((True, "o-"), (False, "s--")):
        rows = [p for p in curves.library if p.pruned is prune]
        if rows:
            b.plot(
                [p.concepts for p in rows],
                [p.seconds for p in rows],
                style,
                label="macros pruned" if prune else "every macro offered",
            )
    b.set(xscale="log", xlabel="library concepts", ylabel="seconds", title="learning staircase")
    b.legend()
    c.plot([p.blocks for p in curves.demo_size], [p.seconds for p in curves.demo_size], "o-")
    c.set(xlabel="blocks per demonstration", ylabel="seconds", title="learning row")
    c.set_ylim(bottom=0)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path

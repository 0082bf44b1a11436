"""MCTS variants (paper figure "MCTS Variants"; docs/design.md, "Measuring"): program accuracy vs expansion budget.

For every variant and budget the whole curriculum is learned from primitives, each concept on
top of what that run learned before; the aggregated program accuracy is the share of the 15
concepts whose learned program builds the paper's structure at every size 1..10.
"""

from __future__ import annotations

import functools
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, Mapping

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from spg.concepts import CURRICULUM, paper_concepts
from spg.core.movers import HeadMover, PrimitivePolicy
from spg.demos.schema import load_demonstration
from spg.eval.paper_numbers import MCTS_VARIANTS
from spg.eval.results import EvalConfig
from spg.eval.scoring import concept_accuracy
from spg.eval.tasks import dataset_name, lookup_concept
from spg.ground.demonstration import Demonstration
from spg.lang import ConceptDef
from spg.lang.program import program_name
from spg.library.curriculum import dataset_names
from spg.library.learner import (
    LearnConfig,
    LearningError,
    attempt_concept,
    entry_of,
    find_demo_files,
    sketches_of,
)
from spg.library.store import Library, save_library
from spg.parallel import ParallelConfig, run_all
from spg.plan.api import PlanConfig
from spg.plan.instruction import sketch_instruction
from spg.plan.macros import MacroTable
from spg.plan.mcts import VARIANTS
from spg.sketch.types import Sketch

Log = Callable[[str], None]
LABELS: Mapping[str, str] = MappingProxyType(
    {"mcts+l+p": "MCTS+L+P", "mcts+l-p": "MCTS+L−P", "mcts-l+p": "MCTS−L+P"}
)
COLOURS: Mapping[str, str] = MappingProxyType(
    {"mcts+l+p": "#1f77b4", "mcts+l-p": "#d62728", "mcts-l+p": "#2ca02c"}
)


@dataclass(frozen=True)
class VariantsConfig:
    """Budgets (expansions per demonstration search), variants, dataset, seed; optional per-variant budget caps."""

    budgets: tuple[int, ...] = (10, 30, 100, 300, 1000, 3000, 10000)
    variants: tuple[str, ...] = VARIANTS
    dataset: str = "I"
    seed: int = 0
    threshold: float = LearnConfig().threshold
    caps: tuple[tuple[str, int], ...] = ()

    def budgets_for(self, variant: str) -> tuple[int, ...]:
        """The budgets run for one variant (those above its cap are skipped)."""
        cap = dict(self.caps).get(variant)
        return tuple(b for b in self.budgets if cap is None or b <= cap)


@dataclass(frozen=True)
class CurvePoint:
    """One (variant, budget) run: accuracy, per-concept correctness, wall time, expansions used."""

    variant: str
    budget: int
    accuracy: float
    correct: tuple[tuple[str, bool], ...]
    seconds: float
    expansions: int
    learned: int

    def to_json(self) -> dict[str, Any]:
        """JSON-serialisable form."""
        return {**asdict(self), "correct": dict(self.correct)}

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> CurvePoint:
        """Inverse of to_json."""
        return cls(**{**d, "correct": tuple((k, bool(v)) for k, v in d["correct"].items())})


@dataclass(frozen=True)
class VariantsCurve:
    """All points of the figure, with how they were made."""

    dataset: str
    seed: int
    modules: str
    points: tuple[CurvePoint, ...]
    seconds: float

    def series(self, variant: str) -> tuple[CurvePoint, ...]:
        """One variant's points, by budget."""
        return tuple(sorted((p for p in self.points if p.variant == variant), key=lambda p: p.budget))

    @property
    def variants(self) -> tuple[str, ...]:
        """Variants present, in first-seen order."""
        return tuple(dict.fromkeys(p.variant for p in self.points))

    def to_json(self) -> dict[str, Any]:
        """JSON-serialisable form (with the paper's numbers and each variant's first budget at best)."""
        return {
            "dataset": self.dataset,
            "seed": self.seed,
            "modules": self.modules,
            "seconds": self.seconds,
            "points": [p.to_json() for p in self.points],
            "first_budget_at_best": {v: first_budget_at_best(self, v) for v in self.variants},
            "paper": {v: {"budget": b, "accuracy": a} for v, (b, a) in MCTS_VARIANTS.items()},
        }

    @classmethod
    def from_json(cls, d: Mapping[str, Any]) -> VariantsCurve:
        """Inverse of to_json (derived fields are recomputed)."""
        return cls(
            d["dataset"],
            int(d["seed"]),
            d["modules"],
            tuple(CurvePoint.from_json(p) for p in d["points"]),
            float(d["seconds"]),
        )


def first_budget_at_best(curve: VariantsCurve, variant: str) -> int | None:
    """The smallest budget at which the variant reaches its best accuracy (None without points)."""
    pts = curve.series(variant)
    if not pts:
        return None
    best = max(p.accuracy for p in pts)
    return next(p.budget for p in pts if p.accuracy >= best - 1e-9)


_TableKey = tuple[tuple[tuple[str, str], ...], float]  # (concept names and sources, block edge)
_AccuracyKey = tuple[
    str, tuple[tuple[str, str], ...]
]  # (paper concept, its learned closure's names and sources)
_Loaded = tuple[list[Path], list[Demonstration], list[Sketch]] | None  # files, demos, their sketches


def _macro_table(
    tables: dict[_TableKey, MacroTable], concepts: Mapping[str, ConceptDef], edge: float
) -> MacroTable:
    """A footprint cache shared by every search over the same library (across budgets and variants)."""
    key: _TableKey = (tuple((n, c.source) for n, c in concepts.items()), edge)
    if key not in tables:
        tables[key] = MacroTable(concepts, edge)
    return tables[key]


def _load(folder: Path, cache: dict[Path, _Loaded]) -> _Loaded:
    """(files, demos, sketches) of one concept folder, or None when they cannot be read (cached: budget-independent)."""

    if folder not in cache:
        try:
            files = find_demo_files([folder])
            demos = [load_demonstration(f) for f in files]
            cache[folder] = (files, demos, sketches_of(demos, [str(f) for f in files]))
        except LearningError:
            cache[folder] = None
    return cache[folder]


def _learn_step(
    loaded: _Loaded,
    shown: str,
    library: Library,
    plan: PlanConfig,
    threshold: float,
    tables: dict[_TableKey, MacroTable],
) -> tuple[Library, int]:
    """One curriculum step through the learner, counting expansions; a failure keeps the library."""

    if loaded is None:
        return library, 0
    files, demos, sketches = loaded
    config = LearnConfig(plan=plan, threshold=threshold)
    name = program_name(sketches[0].concept)
    others = {k: v for k, v in library.concepts().items() if k != name and name not in v.calls()}
    attempt = attempt_concept(demos, sketches, library, config, _macro_table(tables, others, demos[0].edge))
    if not attempt.passed(threshold) or attempt.name != program_name(shown):
        return library, attempt.expansions
    return library.with_entry(entry_of(attempt, [str(f) for f in files], config)), attempt.expansions


def _closure(name: str | None, concepts: Mapping[str, ConceptDef]) -> tuple[tuple[str, str], ...]:
    """(name, source) of a concept and of every concept it calls, directly or not, sorted."""
    seen: dict[str, str] = {}
    todo = [name] if name is not None else []
    while todo:
        n = todo.pop()
        if n in concepts and n not in seen:
            seen[n] = concepts[n].source
            todo.extend(concepts[n].calls())
    return tuple(sorted(seen.items()))


def _accuracy(dataset: str, paper: str, library: Library, cache: dict[_AccuracyKey, bool]) -> bool:
    """Whether the learned concept matches the paper's program at every size 1..10.

    Cached on what the check executes: the learned concept and the concepts it calls (the same
    program learned at several budgets or by several variants is checked once).
    """

    concepts = library.concepts()
    key: _AccuracyKey = (paper, _closure(lookup_concept(dataset_name(dataset, paper), concepts), concepts))
    if key not in cache:
        cache[key] = concept_accuracy(
            dataset, paper, library, paper_concepts(), EvalConfig(physics=False)
        ).correct
    return cache[key]


@dataclass(frozen=True)
class VariantJob:
    """One (variant, budget) point of the figure, sent to a worker (picklable).

    head_mover / policy: the neural modules the planner uses (None: analytic).
    """

    data_dir: Path
    config: VariantsConfig
    variant: str
    budget: int
    head_mover: HeadMover | None = None
    policy: PrimitivePolicy | None = None


# Per-process memo shared by the jobs a process runs: budget- and variant-independent work.
_MEMO: dict[str, dict[Any, Any]] = {"tables": {}, "accuracy": {}, "demos": {}}
_sketch = functools.lru_cache(maxsize=None)(sketch_instruction)


def run_variant_job(job: VariantJob) -> CurvePoint:
    """A worker's entry point: learn the curriculum from primitives at one budget, measure it."""

    config = job.config
    steps = dataset_names(config.dataset, CURRICULUM)
    plan = PlanConfig(
        variant=job.variant,
        expansions=job.budget,
        seed=config.seed,
        head_mover=job.head_mover,
        policy=job.policy,
        sketch=_sketch,
    )
    library, used, t = Library(), 0, time.perf_counter()
    for _paper, shown in steps:
        loaded = _load(Path(job.data_dir) / config.dataset / shown, _MEMO["demos"])
        library, n = _learn_step(loaded, shown, library, plan, config.threshold, _MEMO["tables"])
        used += n
    seconds = time.perf_counter() - t
    with tempfile.TemporaryDirectory(prefix="spg-variants-") as tmp:
        save_library(library, Path(tmp) / f"{job.variant}_{job.budget}.json")  # what was learned must save
    correct = tuple(
        (paper, _accuracy(config.dataset, paper, library, _MEMO["accuracy"])) for paper, _ in steps
    )
    acc = sum(ok for _, ok in correct) / len(correct)
    return CurvePoint(job.variant, job.budget, acc, correct, round(seconds, 3), used, len(library.entries))


def variants_curve(
    data_dir: Path,
    config: VariantsConfig = VariantsConfig(),
    head_mover: HeadMover | None = None,
    policy: PrimitivePolicy | None = None,
    progress: bool = True,
    parallel: ParallelConfig = ParallelConfig(),
) -> VariantsCurve:
    """Learn the curriculum once per (variant, budget) and measure the program accuracy of each run.

    The points are independent: `parallel` runs them on several processes (same curve).
    """

    t0 = time.perf_counter()
    jobs = [
        VariantJob(Path(data_dir), config, variant, budget, head_mover, policy)
        for variant in config.variants
        for budget in config.budgets_for(variant)
    ]
    cols = (
        TextColumn("mcts variants", style="bold"),
        TextColumn("{task.description}", markup=False),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
    )
    with Progress(*cols, console=Console(stderr=True), disable=not progress, transient=False) as bar:
        task = bar.add_task("(variant, budget) curricula", total=len(jobs))
        # The largest budgets first, so the workers finish together (points come back in job order).
        order = sorted(range(len(jobs)), key=lambda i: jobs[i].budget, reverse=True)
        ran = run_all(
            run_variant_job, [jobs[i] for i in order], parallel, on_done=lambda _i: bar.advance(task)
        )
        points = [ran[0]] * len(jobs)
        for k, i in enumerate(order):
            points[i] = ran[k]
    modules = "analytic" if head_mover is None and policy is None else "neural"
    return VariantsCurve(
        config.dataset, config.seed, modules, tuple(points), round(time.perf_counter() - t0, 3)
    )


def plot_curve(curve: VariantsCurve, out_png: Path) -> Path:
    """Accuracy vs budget (log x), one line per variant, the paper's points as hollow markers."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.4), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for variant, marker in zip(curve.variants, "osD^v"):
        pts = curve.series(variant)
        ax.plot(
            [p.budget for p in pts],
            [p.accuracy for p in pts],
            marker=marker,
            color=COLOURS.get(variant),
            label=f"{LABELS.get(variant, variant)} (ours)",
        )
    for variant, (budget, acc) in MCTS_VARIANTS.items():
        ax.plot(
            [budget],
            [acc],
            linestyle="none",
            marker="*",
            markersize=15,
            markerfacecolor="none",
            markeredgewidth=1.6,
            color=COLOURS.get(variant),
            label=f"{LABELS.get(variant, variant)} paper ({budget:,})",
        )
        ax.annotate(
            "paper",
            (budget, acc),
            textcoords="offset points",
            xytext=(0, -16),
            ha="center",
            fontsize=8,
            color=COLOURS.get(variant),
        )
    ax.set_xscale("log")
    ax.set_ylim(-0.03, 1.05)
    ax.set_xlabel("Num. of expansion steps in search (log scale)")
    ax.set_ylabel("Program accuracy")
    ax.set_title(f"MCTS variants — Dataset {curve.dataset}, {curve.modules} modules")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    out_png = Path(out_png)
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png)
    return out_png


def summary_rows(curve: VariantsCurve) -> list[tuple[str, str, str, str]]:
    """(variant, first budget at its best, that accuracy, the paper's number) per variant."""
    rows = []
    for v in curve.variants:
        first = first_budget_at_best(curve, v)
        acc = next((p.accuracy for p in curve.series(v) if p.budget == first), 0.0)
        paper = MCTS_VARIANTS.get(v)
        ref = f"{paper[1]:.3f} at {paper[0]:,}" if paper else "flat (greedy, budget-independent)"
        rows.append((LABELS.get(v, v), f"{first:,}" if first is not None else "—", f"{acc:.3f}", ref))
    return rows


def summary_text(curve: VariantsCurve, caps: tuple[tuple[str, int], ...] = ()) -> str:
    """The summary table and the accuracy-per-budget grid as fixed-width text."""
    head = ("variant", "first budget at best", "accuracy", "paper")
    rows = [head, *summary_rows(curve)]
    w = [max(len(r[i]) for r in rows) for i in range(4)]
    lines = ["  ".join(c.ljust(w[i]) for i, c in enumerate(r)) for r in rows]
    budgets = sorted({p.budget for p in curve.points})
    lines += [
        "",
        "accuracy per budget (expansions per demonstration search; 3 demonstrations per concept)",
        "variant".ljust(10) + "".join(f"{b:>8,}" for b in budgets),
    ]
    for v in curve.variants:
        acc = {p.budget: p.accuracy for p in curve.series(v)}
        lines.append(
            LABELS.get(v, v).ljust(10)
            + "".join(f"{acc[b]:8.3f}" if b in acc else f"{'—':>8}" for b in budgets)
        )
    lines += [
        "",
        f"Dataset {curve.dataset}, {curve.modules} move_head / pi_neural, {len(curve.points)} curricula "
        f"in {curve.seconds:.0f} s.",
    ]
    lines += [f"{LABELS.get(v, v)} capped at {c:,} expansions to keep the main job short." for v, c in caps]
    return "\n".join(lines)

"""Evaluation results: per-task records, per-concept accuracy, per-dataset/kind summaries (JSON-able)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Iterable

from spg.eval.metrics import MeanSE, mean_se, relative_decrease
from spg.world.config import WorldConfig

CONCEPT_KINDS: tuple[str, ...] = ("simple", "complex")


@dataclass(frozen=True)
class EvalConfig:
    """Options of an evaluation run (see spg.eval.tasks for the seed scheme)."""

    physics: bool = True
    per_size: int | None = None  # None: the dataset's default (I, II: 2; III: 1)
    seed: int = 0  # base seed of the test tasks, in [0, 1000)
    n_distractors: int = 6
    fast_path: bool = True  # skip physics when both lattice traces are identical
    neural_execution: bool = False  # learned programs execute with the neural move_head (gold: analytic)
    perception: bool = (
        False  # learned programs' filter grounded on rendered images (grounding_dir/grounding.pt)
    )
    grounding_dir: str = ""
    accuracy_sizes: tuple[int, ...] = tuple(range(1, 11))
    accuracy_seeds: tuple[int, ...] = (0, 1)
    concepts: tuple[str, ...] = ()  # () -> the paper's 15, in curriculum order
    sizes: tuple[int, ...] = ()  # () -> each dataset's sizes (I, II: 3-5; III: 6-10)
    world: WorldConfig = field(default_factory=WorldConfig)
    robot: str = (
        "teleport"  # what places blocks in physics (spg.robot.registry); panda: scenes within its reach
    )

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form (the world config abbreviated to its edge)."""
        d = {k: v for k, v in asdict(self).items() if k != "world"}
        d["edge"] = self.world.edge
        return {k: list(v) if isinstance(v, tuple) else v for k, v in d.items()}


@dataclass(frozen=True)
class TaskRecord:
    """One task's outcome: the call run, the gold call, IoU/MSE, and what happened."""

    dataset: str
    paper_concept: str
    kind: str
    name: str
    sizes: tuple[int, ...]
    instruction: str
    seed: int
    call: str
    gold_call: str
    iou: float | None
    mse_e3: float | None
    n_objects: int = 0
    execution: str = "lattice"  # 'lattice' | 'physics' | 'fast-path' | 'none'
    missing: bool = False  # the learned library has no such concept / no sketch
    learned_error: str = ""
    gold_error: str = ""
    note: str = ""
    seconds: float = 0.0

    @property
    def scored(self) -> bool:
        """Whether the task counts in the means (False only for a gold-side failure)."""
        return self.iou is not None

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form."""
        d = asdict(self)
        d["sizes"] = list(self.sizes)
        return d


@dataclass(frozen=True)
class ConceptAccuracy:
    """Program accuracy of one concept: fraction of sizes 1..10 matched; correct when all match."""

    dataset: str
    paper_concept: str
    kind: str
    name: str
    accuracy: float
    failed_sizes: tuple[int, ...] = ()
    note: str = ""

    @property
    def correct(self) -> bool:
        """The paper's binary program accuracy: every size builds the gold structure."""
        return self.accuracy >= 1.0 - 1e-12

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form."""
        d = asdict(self)
        d["failed_sizes"] = list(self.failed_sizes)
        d["correct"] = self.correct
        return d


@dataclass(frozen=True)
class GroupSummary:
    """One dataset x kind: program accuracy (binary, mean over concepts), IoU and MSE mean ± s.e."""

    dataset: str
    kind: str
    accuracy: float | None
    size_accuracy: float | None
    iou: MeanSE
    mse_e3: MeanSE
    n_tasks: int
    n_missing: int

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form (NaN -> None)."""

        def clean(x: float | None) -> float | None:
            """NaN as None."""
            return None if x is None or (isinstance(x, float) and math.isnan(x)) else x

        return {
            "dataset": self.dataset,
            "kind": self.kind,
            "accuracy": clean(self.accuracy),
            "size_accuracy": clean(self.size_accuracy),
            "iou": {"mean": clean(self.iou.mean), "se": clean(self.iou.se), "n": self.iou.n},
            "mse_e3": {"mean": clean(self.mse_e3.mean), "se": clean(self.mse_e3.se), "n": self.mse_e3.n},
            "n_tasks": self.n_tasks,
            "n_missing": self.n_missing,
        }


@dataclass(frozen=True)
class MeasuredBaseline:
    """A baseline measured on the same tasks: its per-dataset/kind summaries and how it was made.

    `accuracy_label` says what its accuracy column holds (a baseline without a program cannot
    have program accuracy); `training` maps dataset -> the model's training record (data size,
    seconds ...); `execution` is 'physics' or 'lattice'.
    """

    model: str
    description: str
    summaries: tuple[GroupSummary, ...]
    tasks: tuple[TaskRecord, ...]
    accuracies: tuple[ConceptAccuracy, ...]
    accuracy_label: str
    training: dict[str, dict[str, object]]
    seconds: float
    execution: str

    def summary(self, dataset: str, kind: str) -> GroupSummary | None:
        """The summary of one dataset and kind, if evaluated."""
        return next((s for s in self.summaries if s.dataset == dataset and s.kind == kind), None)

    def relative_decrease(self, kind: str) -> float | None:
        """R.D.% of IoU from Dataset I to Dataset III for one kind, if both were evaluated."""
        a, b = self.summary("I", kind), self.summary("III", kind)
        if a is None or b is None or a.iou.n == 0 or b.iou.n == 0:
            return None
        return relative_decrease(a.iou.mean, b.iou.mean)

    def summaries_json(self) -> list[dict[str, object]]:
        """Its summaries shaped like EvalReport.summaries, each tagged with the model and 'measured'."""
        return [
            {
                **s.to_json(),
                "model": self.model,
                "source": "measured",
                "accuracy_meaning": self.accuracy_label,
            }
            for s in self.summaries
        ]


@dataclass(frozen=True)
class EvalReport:
    """Everything an evaluation measured."""

    config: EvalConfig
    datasets: tuple[str, ...]
    tasks: tuple[TaskRecord, ...]
    accuracies: tuple[ConceptAccuracy, ...]
    summaries: tuple[GroupSummary, ...]
    physics_used: bool
    seconds: float
    notes: tuple[str, ...] = ()
    baselines: tuple[MeasuredBaseline, ...] = ()

    def summary(self, dataset: str, kind: str) -> GroupSummary | None:
        """The summary of one dataset and kind, if evaluated."""
        return next((s for s in self.summaries if s.dataset == dataset and s.kind == kind), None)

    def relative_decrease(self, kind: str) -> float | None:
        """R.D.% of IoU from Dataset I to Dataset III for one kind, if both were evaluated."""
        a, b = self.summary("I", kind), self.summary("III", kind)
        if a is None or b is None or a.iou.n == 0 or b.iou.n == 0:
            return None
        return relative_decrease(a.iou.mean, b.iou.mean)

    def to_json(self) -> dict[str, object]:
        """JSON-serialisable form of the whole report."""
        rd = {k: self.relative_decrease(k) for k in CONCEPT_KINDS}
        return {
            "config": self.config.to_json(),
            "datasets": list(self.datasets),
            "physics_used": self.physics_used,
            "seconds": self.seconds,
            "notes": list(self.notes),
            "summaries": [s.to_json() for s in self.summaries],
            "relative_decrease_iou_percent": {
                k: (None if v is None or math.isnan(v) else v) for k, v in rd.items()
            },
            "accuracies": [a.to_json() for a in self.accuracies],
            "tasks": [t.to_json() for t in self.tasks],
            "baselines": [row for b in self.baselines for row in b.summaries_json()],
            "baseline_runs": [
                {
                    "model": b.model,
                    "description": b.description,
                    "source": "measured",
                    "execution": b.execution,
                    "seconds": b.seconds,
                    "accuracy_meaning": b.accuracy_label,
                    "training": b.training,
                }
                for b in self.baselines
            ],
        }


def summarise(
    dataset: str, kind: str, tasks: Iterable[TaskRecord], accuracies: Iterable[ConceptAccuracy]
) -> GroupSummary:
    """Aggregate one dataset x kind."""
    ts = [t for t in tasks if t.dataset == dataset and t.kind == kind]
    scored = [t for t in ts if t.scored]
    accs = [a for a in accuracies if a.dataset == dataset and a.kind == kind]
    acc = sum(a.correct for a in accs) / len(accs) if accs else None
    size_acc = sum(a.accuracy for a in accs) / len(accs) if accs else None
    return GroupSummary(
        dataset,
        kind,
        acc,
        size_acc,
        mean_se(t.iou for t in scored if t.iou is not None),
        mean_se(t.mse_e3 for t in scored if t.mse_e3 is not None),
        len(ts),
        sum(1 for t in ts if t.missing),
    )

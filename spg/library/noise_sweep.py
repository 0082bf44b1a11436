"""Learning from noisy demonstrations: program accuracy against box jitter, with and without snapping.

Each point learns a few concepts from three exact lattice demonstrations (sizes 3, 4, 5) whose
placed boxes are shifted uniformly by up to a fraction of their size (depth: of the block edge),
then measures program accuracy (`spg.generalize.program_accuracy`, sizes 1–10) against the
paper's program. `benchmarks/bench_noise.py` prints the full sweep;
`spg.pipeline.sections.noise` puts a small one, with a plot (matplotlib), into the `spg demo` report.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from spg.concepts import CURRICULUM, paper_concepts
from spg.core.types import Box, Scene
from spg.demos.synthetic import lattice_demo
from spg.generalize import program_accuracy
from spg.ground.alignment import moved_objects
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.library.learner import LearnConfig, LearningError, learn_concept
from spg.library.store import Library, LibraryEntry


def _shifted(box: Box, frac: float, edge: float, rng: np.random.Generator) -> Box:
    """The box moved by up to `frac` of its width/height and its depth by up to `frac` edges."""
    w, h = box.x2 - box.x1, box.y2 - box.y1
    dx, dy = rng.uniform(-frac, frac) * w, rng.uniform(-frac, frac) * h
    dd = rng.uniform(-frac, frac) * edge
    return Box(box.x1 + dx, box.y1 + dy, box.x2 + dx, box.y2 + dy, box.d + dd)


def jitter_within(demo: Demonstration, frac: float, rng: np.random.Generator) -> Demonstration:
    """Every placed block's box, in every keyframe, shifted by up to `frac` (0-1) of an edge."""
    if frac <= 0:
        return demo
    frames = [demo.keyframes[0]]
    for frame in demo.keyframes[1:]:
        moved = set(moved_objects(demo.initial, frame, demo.edge))
        frames.append(
            Scene(
                tuple(
                    dataclasses.replace(o, box=_shifted(o.box, frac, demo.edge, rng)) if o.id in moved else o
                    for o in frame.objects
                )
            )
        )
    return dataclasses.replace(demo, keyframes=tuple(frames))


@dataclass(frozen=True)
class NoiseSweepConfig:
    """The sweep: jitter levels (fractions of an edge), concepts, demonstration sizes, seeds.

    `snap`: the settings of `LearnConfig.snap` to compare (lattice snapping on / off).
    `kind`: "uniform" — exact lattice demonstrations, every placed box shifted by up to the level
    (a bound); "physics" — demonstrations recorded in PyBullet with the generator's own jitter
    (`spg demos generate --noise jitter=LEVEL`: each box side moved by N(0, LEVEL · size)).
    Each concept is learned with the paper's concepts before it in the curriculum as library.
    """

    levels: tuple[float, ...] = (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4)
    concepts: tuple[str, ...] = ("tower", "staircase", "pyramid", "boundary")
    sizes: tuple[int, ...] = (3, 4, 5)
    seeds: tuple[int, ...] = (0,)
    snap: tuple[bool, ...] = (True, False)
    expansions: int = 2000
    kind: str = "uniform"


@dataclass(frozen=True)
class NoisePoint:
    """Program accuracy at one jitter level with snapping on or off (mean over concepts and seeds)."""

    jitter: float
    snap: bool
    accuracy: float
    learned: int
    tried: int
    seconds: float


def _learn_accuracy(name: str, frac: float, snap: bool, seed: int, config: NoiseSweepConfig) -> float | None:
    """Program accuracy of `name` learned from jittered demonstrations (None when refused)."""
    from spg.plan.api import PlanConfig

    truth = paper_concepts()
    before = CURRICULUM[: CURRICULUM.index(name)] if name in CURRICULUM else ()
    library = Library(tuple(LibraryEntry(truth[n]) for n in before))
    rng = np.random.default_rng([seed, CURRICULUM.index(name), int(frac * 1000)])
    tasks = [TaskSpec(name, (n,), "red", "cube") for n in config.sizes]
    if config.kind == "physics":
        from spg.demos.generate import generate_demonstration
        from spg.demos.noise import NoiseConfig

        noise = NoiseConfig(box_jitter=frac)
        demos = [
            generate_demonstration(truth, t, int(rng.integers(1 << 30)), render=False, noise=noise)
            for t in tasks
        ]
    else:
        demos = [jitter_within(lattice_demo(truth, t, rng), frac, rng) for t in tasks]
    learn = LearnConfig(plan=PlanConfig(expansions=config.expansions), snap=snap)
    try:
        outcome = learn_concept(demos, library, learn)
    except LearningError:
        return None
    report = program_accuracy(outcome.entry.concept, library.concepts(), truth[name], truth, seeds=(0,))
    return report.accuracy


def run_noise_sweep(
    config: NoiseSweepConfig = NoiseSweepConfig(), log: Callable[[str], None] | None = None
) -> list[NoisePoint]:
    """Program accuracy at every jitter level, with and without snapping (a refusal counts 0)."""
    points = []
    for snap in config.snap:
        for frac in config.levels:
            t0 = time.perf_counter()
            accs = [
                _learn_accuracy(name, frac, snap, seed, config)
                for name in config.concepts
                for seed in config.seeds
            ]
            got = [a for a in accs if a is not None]
            point = NoisePoint(
                frac, snap, sum(got) / len(accs), len(got), len(accs), time.perf_counter() - t0
            )
            points.append(point)
            if log is not None:
                log(format_point(point))
    return points


def format_point(p: NoisePoint) -> str:
    """One line of the sweep table."""
    mode = "snap" if p.snap else "raw "
    return (
        f"jitter {p.jitter:4.2f}  {mode}  program accuracy {p.accuracy:.3f}  "
        f"learned {p.learned}/{p.tried}  {p.seconds:5.1f} s"
    )


def plot_sweep(points: Sequence[NoisePoint], path: Path) -> Path:
    """Program accuracy against jitter, one line per snapping setting, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.0, 3.2), dpi=110)
    for snap in sorted({p.snap for p in points}, reverse=True):
        pts = sorted((p for p in points if p.snap == snap), key=lambda p: p.jitter)
        ax.plot(
            [100 * p.jitter for p in pts],
            [p.accuracy for p in pts],
            marker="o",
            label="lattice snapping" if snap else "raw boxes",
        )
    ax.set_xlabel("box jitter (% of a block edge, uniform bound)")
    ax.set_ylabel("program accuracy")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


REPORT_SWEEP = NoiseSweepConfig(
    levels=(0.0, 0.2, 0.3, 0.4), concepts=("staircase",), seeds=(0,), expansions=1000
)

"""`pretrain`: build (or load) the twin-tower corpus, train the four modules, save, report."""

from __future__ import annotations

import io
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Callable, TypeVar

import numpy as np
import torch
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TaskID, TextColumn, TimeElapsedColumn
from rich.table import Table

from spg.neural import datasets as ds
from spg.neural.checkpoints import save_module
from spg.neural.corpus import CorpusConfig, CorpusError, TwinTowerCorpus, build_corpus, load_corpus
from spg.neural.evaluate import (
    ClassifierMetrics,
    PolicyMetrics,
    SimulatorMetrics,
    VAEMetrics,
    eval_classifier,
    eval_policy,
    eval_simulator,
    eval_vae,
)
from spg.neural.fitting import FitConfig, fit_classifier, fit_policy, fit_simulator, fit_vae
from spg.parallel import ParallelConfig


@dataclass(frozen=True)
class PretrainConfig:
    """Everything pre-training depends on; seeds fix the result.

    `threads` caps every module's `FitConfig.threads`; `all_directions` adds all five moves
    from every cell the demos visit to move_head's training set; `policy_pairs` adds every pair
    of placed blocks of a demo to pi_neural's (labelled by the lattice rule).
    """

    corpus: CorpusConfig = CorpusConfig()
    corpus_path: str | None = None
    seed: int = 0
    held_out: float = 0.1
    threads: int = 2
    hidden_size: int = 256
    all_directions: bool = True
    policy_pairs: bool = True
    policy_jitter: float = 0.1
    vae_latent_dim: int = 4
    vae_beta: float = 1.0
    vae_samples_per_scene: int = 4
    simulator: FitConfig = FitConfig(epochs=6, batch_size=512, lr=3e-3)
    policy: FitConfig = FitConfig(epochs=4, batch_size=512, lr=1e-3)
    classifier: FitConfig = FitConfig(epochs=10, batch_size=512, lr=1e-2)
    vae: FitConfig = FitConfig(epochs=5, batch_size=512, lr=1e-3)


@dataclass(frozen=True)
class PretrainReport:
    """Held-out accuracies of the four modules, timings and where the checkpoints went."""

    out_dir: str
    corpus_source: str
    n_demos: int
    n_train_demos: int
    n_test_demos: int
    simulator: SimulatorMetrics
    policy: PolicyMetrics
    classifier: ClassifierMetrics
    vae: VAEMetrics
    seconds: tuple[tuple[str, float], ...] = field(default_factory=tuple)
    checkpoints: tuple[str, ...] = field(default_factory=tuple)

    @property
    def total_seconds(self) -> float:
        """Wall-clock time of the whole pre-training."""
        return sum(s for _, s in self.seconds)

    def table(self) -> Table:
        """A rich table of the held-out metrics."""
        t = Table(
            title=f"Pre-training: {self.n_demos} twin towers ({self.corpus_source}), "
            f"{self.n_test_demos} held out, {self.total_seconds:.0f} s"
        )
        t.add_column("module")
        t.add_column("held-out metric")
        t.add_column("value", justify="right")
        s, p, c, v = self.simulator, self.policy, self.classifier, self.vae
        rows = [
            ("move_head", "IoU mean / share >= 0.9", f"{s.mean_iou:.3f} / {s.share_iou_90:.3f}"),
            ("", "identity baseline IoU", f"{s.identity_mean_iou:.3f}"),
            ("", "depth MAE (mm)", f"{s.depth_mae_mm:.2f}"),
            (
                "",
                "all 5 dirs: IoU / >= 0.9",
                f"{s.all_directions_mean_iou:.3f} / {s.all_directions_share_iou_90:.3f}",
            ),
            ("", "levels 6-10: IoU / >= 0.9", f"{s.tall_mean_iou:.3f} / {s.tall_share_iou_90:.3f}"),
            (
                "pi_neural",
                "acc steps / jittered / +pairs",
                f"{p.step_accuracy:.3f} / {p.jittered_accuracy:.3f} / {p.accuracy:.3f}",
            ),
            (
                "",
                "acc off-corpus: 1 move / any",
                f"{p.random_adjacent_accuracy:.3f} / {p.random_offset_accuracy:.3f}",
            ),
            ("", "majority-class baseline", f"{p.majority_baseline:.3f}"),
            ("on-table", "acc all / corpus scenes", f"{c.accuracy:.3f} / {c.corpus_accuracy:.3f}"),
            (
                "place-random VAE",
                "on table / free / both",
                f"{v.share_on_table:.3f} / {v.share_free:.3f} / {v.share_free_on_table:.3f}",
            ),
            ("", "uniform positions: free", f"{v.uniform_share_free:.3f}"),
        ]
        for r in rows:
            t.add_row(*r)
        return t

    def __str__(self) -> str:
        buffer = io.StringIO()
        Console(width=110, file=buffer).print(self.table())
        return buffer.getvalue()


_M = TypeVar("_M")


def _corpus(config: PretrainConfig, parallel: ParallelConfig) -> TwinTowerCorpus:
    """Load the corpus at `corpus_path` when it matches the config, else build it (and save it there)."""
    if config.corpus_path:
        path = Path(config.corpus_path)
        if path.is_file():
            try:
                corpus = load_corpus(path)
            except CorpusError:
                corpus = None  # unreadable or of another version: rebuild and overwrite it
            if corpus is not None and corpus.config == config.corpus:
                return corpus
        corpus = build_corpus(config.corpus, parallel)
        corpus.save(path)
        return corpus
    return build_corpus(config.corpus, parallel)


def _progress(enabled: bool) -> Progress:
    """The rich progress display (disabled when `enabled` is false)."""
    return Progress(
        TextColumn("{task.description:<44}", markup=False),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        disable=not enabled,
        transient=False,
        console=Console(stderr=True),
    )


def pretrain(
    out_dir: str | Path,
    config: PretrainConfig = PretrainConfig(),
    progress: bool = True,
    parallel: ParallelConfig = ParallelConfig(),
) -> PretrainReport:
    """Train ActionSimulator, ReactivePolicy, TableClassifier and VAE; save checkpoints; report held-out accuracy.

    `parallel` replays a simulated corpus (`--corpus-source sim`) on several processes.
    """
    out_dir = Path(out_dir)
    threads = torch.get_num_threads()
    torch.set_num_threads(config.threads)
    try:
        with torch.random.fork_rng(devices=[]), _progress(progress) as bar:
            torch.manual_seed(config.seed)
            return _pretrain(out_dir, config, bar, progress, parallel)
    finally:
        torch.set_num_threads(threads)


@dataclass(frozen=True, eq=False)
class _Run:
    """What every module's training step shares: corpus, split, seeds, output, progress."""

    corpus: TwinTowerCorpus
    train: np.ndarray
    test: np.ndarray
    config: PretrainConfig
    out_dir: Path
    bar: Progress
    rng: np.random.Generator
    gen: torch.Generator

    def fit_config(self, fit: FitConfig) -> FitConfig:
        """The module's fit settings with its thread count capped by the run's."""
        return replace(fit, threads=max(1, min(fit.threads, self.config.threads)))

    def save(
        self,
        name: str,
        model: torch.nn.Module,
        model_config: dict[str, int],
        metrics: SimulatorMetrics | PolicyMetrics | ClassifierMetrics | VAEMetrics,
        fit: FitConfig,
        **extra: object,
    ) -> str:
        """Checkpoint one module with its metrics and training settings."""
        training = {
            "seed": self.config.seed,
            "n_demos": self.corpus.n_demos,
            "n_train_demos": len(self.train),
            "corpus_source": self.corpus.config.source,
            **asdict(fit),
            **extra,
        }
        return str(
            save_module(
                self.out_dir, name, model, model_config, self.corpus.config.world, asdict(metrics), training
            )
        )


def _train_simulator(run: _Run, task: TaskID) -> tuple[SimulatorMetrics, str]:
    """move_head: fit, evaluate on held-out demos, save."""
    c, cfg = run.corpus, run.config
    model, _ = fit_simulator(
        ds.transitions(c, run.train, cfg.all_directions),
        cfg.hidden_size,
        run.fit_config(cfg.simulator),
        run.gen,
        run.bar,
        task,
    )
    metrics = eval_simulator(
        model,
        ds.transitions(c, run.test, False),
        ds.transitions(c, run.test, True),
        ds.tall_transitions(c, run.test, range(5, 10), run.rng),
    )
    return metrics, run.save(
        "action_simulator",
        model,
        {"hidden_size": cfg.hidden_size},
        metrics,
        cfg.simulator,
        all_directions=cfg.all_directions,
    )


def _train_policy(run: _Run, task: TaskID) -> tuple[PolicyMetrics, str]:
    """pi_neural: fit, evaluate on held-out demos and off-corpus pairs, save."""
    c, cfg, world = run.corpus, run.config, run.corpus.config.world
    model, _ = fit_policy(
        ds.policy_samples(c, run.train, cfg.policy_pairs),
        cfg.hidden_size,
        cfg.policy_jitter,
        world.edge,
        run.fit_config(cfg.policy),
        run.gen,
        run.bar,
        task,
    )
    metrics = eval_policy(
        model,
        ds.policy_samples(c, run.test, False),
        ds.policy_samples(c, run.test, True),
        ds.random_policy_samples(world, run.rng, 5000, adjacent=True),
        ds.random_policy_samples(world, run.rng, 5000, adjacent=False),
        cfg.policy_jitter,
        world.edge,
        cfg.seed + 2,
    )
    return metrics, run.save(
        "reactive_policy",
        model,
        {"action_space": model.action_space, "hidden_size": cfg.hidden_size},
        metrics,
        cfg.policy,
        pairs=cfg.policy_pairs,
        jitter=cfg.policy_jitter,
    )


def _train_classifier(run: _Run, task: TaskID) -> tuple[ClassifierMetrics, str]:
    """On-table classifier: fit, evaluate against analytic labels, save."""
    cfg = run.config
    model, _ = fit_classifier(
        ds.table_samples(run.corpus, run.train, run.rng),
        run.fit_config(cfg.classifier),
        run.gen,
        run.bar,
        task,
    )
    metrics = eval_classifier(model, ds.table_samples(run.corpus, run.test, run.rng))
    return metrics, run.save("table_classifier", model, {}, metrics, cfg.classifier)


def _train_vae(run: _Run, task: TaskID) -> tuple[VAEMetrics, str]:
    """place-random VAE: fit on initial-scene boxes, sample against held-out scenes, save."""
    c, cfg = run.corpus, run.config
    model, _ = fit_vae(
        ds.vae_samples(c, run.train),
        cfg.vae_latent_dim,
        cfg.vae_beta,
        run.fit_config(cfg.vae),
        run.gen,
        run.bar,
        task,
    )
    scenes = [ds.scene_boxes(c, f) for f in c.initial_frames(run.test)]
    metrics = eval_vae(model, scenes, c.config.world, cfg.vae_samples_per_scene, cfg.seed + 3)
    return metrics, run.save(
        "vae", model, {"input_dim": 5, "latent_dim": cfg.vae_latent_dim}, metrics, cfg.vae, beta=cfg.vae_beta
    )


def _pretrain(
    out_dir: Path, config: PretrainConfig, bar: Progress, verbose: bool, parallel: ParallelConfig
) -> PretrainReport:
    """The body of `pretrain`, inside a forked torch RNG and a progress display."""
    tasks = {
        k: bar.add_task(k, total=None, start=k == "corpus")
        for k in ("corpus", "move_head", "pi_neural", "on-table", "VAE")
    }
    t0 = time.perf_counter()
    corpus = _corpus(config, parallel)
    bar.update(tasks["corpus"], total=1, completed=1, description=f"corpus · {corpus.n_demos} demos")
    timings = [("corpus", time.perf_counter() - t0)]
    train, test = corpus.split(config.held_out, config.seed)
    run = _Run(
        corpus,
        train,
        test,
        config,
        out_dir,
        bar,
        np.random.default_rng(config.seed + 1),
        torch.Generator().manual_seed(config.seed),
    )

    def timed(name: str, step: Callable[[_Run, TaskID], tuple[_M, str]]) -> tuple[_M, str]:
        """Run one module's training step, recording its wall time (s)."""
        t0 = time.perf_counter()
        out = step(run, tasks[name])
        timings.append((name, time.perf_counter() - t0))
        return out

    simulator = timed("move_head", _train_simulator)
    policy = timed("pi_neural", _train_policy)
    classifier = timed("on-table", _train_classifier)
    vae = timed("VAE", _train_vae)
    report = PretrainReport(
        out_dir=str(out_dir),
        corpus_source=corpus.config.source,
        n_demos=corpus.n_demos,
        n_train_demos=len(train),
        n_test_demos=len(test),
        simulator=simulator[0],
        policy=policy[0],
        classifier=classifier[0],
        vae=vae[0],
        seconds=tuple(timings),
        checkpoints=(simulator[1], policy[1], classifier[1], vae[1]),
    )
    if verbose:
        bar.console.print(report.table())
    return report

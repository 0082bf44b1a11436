"""Held-out accuracy of each neural module against the analytic ground truth."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from spg.neural.boxes import analytic_on_table, boxes_of_blocks, overlaps_any, paired_iou, positions_of_boxes
from spg.neural.datasets import PolicySamples, TableSamples, Transitions
from spg.neural.fitting import jitter_scale, tensor
from spg.neural.models import VAE, ActionSimulator, ReactivePolicy, TableClassifier
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

IOU_GOOD = 0.9


@dataclass(frozen=True)
class SimulatorMetrics:
    """move_head: IoU of predicted vs lattice-true next head boxes on held-out demos."""

    mean_iou: float
    share_iou_90: float
    depth_mae_mm: float
    identity_mean_iou: float
    all_directions_mean_iou: float
    all_directions_share_iou_90: float
    tall_mean_iou: float
    tall_share_iou_90: float
    n_test: int


@dataclass(frozen=True)
class PolicyMetrics:
    """pi_neural: accuracy on held-out steps (clean, jittered, plus block pairs), off-corpus cases, baseline."""

    accuracy: float
    step_accuracy: float
    jittered_accuracy: float
    random_adjacent_accuracy: float
    random_offset_accuracy: float
    majority_baseline: float
    n_test: int


@dataclass(frozen=True)
class ClassifierMetrics:
    """On-table classifier: accuracy vs the analytic label (all held-out samples; corpus scenes only)."""

    accuracy: float
    corpus_accuracy: float
    positive_share: float
    n_test: int


@dataclass(frozen=True)
class VAEMetrics:
    """place-random VAE: share of samples on the table, free in a held-out scene, both; uniform baseline."""

    share_on_table: float
    share_free: float
    share_free_on_table: float
    uniform_share_free: float
    n_samples: int


@torch.no_grad()
def simulate(model: ActionSimulator, boxes: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Predicted next boxes (n, 5) as float64."""
    model.eval()
    return model(tensor(boxes), tensor(directions, torch.long)).double().numpy()


def _iou_stats(model: ActionSimulator, t: Transitions) -> tuple[float, float, np.ndarray]:
    """Mean IoU, share with IoU >= 0.9, and predictions."""
    pred = simulate(model, t.boxes, t.directions)
    iou = paired_iou(pred, t.next_boxes)
    return float(iou.mean()), float((iou >= IOU_GOOD).mean()), pred


def eval_simulator(
    model: ActionSimulator, own: Transitions, every: Transitions, tall: Transitions
) -> SimulatorMetrics:
    """IoU metrics on the demos' own steps, all directions from visited cells, and taller towers."""
    mean, share, pred = _iou_stats(model, own)
    all_mean, all_share, _ = _iou_stats(model, every)
    tall_mean, tall_share, _ = _iou_stats(model, tall)
    return SimulatorMetrics(
        mean_iou=mean,
        share_iou_90=share,
        depth_mae_mm=float(np.abs(pred[:, 4] - own.next_boxes[:, 4]).mean() * 1e3),
        identity_mean_iou=float(paired_iou(own.boxes, own.next_boxes).mean()),
        all_directions_mean_iou=all_mean,
        all_directions_share_iou_90=all_share,
        tall_mean_iou=tall_mean,
        tall_share_iou_90=tall_share,
        n_test=len(own.boxes),
    )


@torch.no_grad()
def policy_actions(model: ReactivePolicy, head: np.ndarray, next_box: np.ndarray) -> np.ndarray:
    """Argmax action indices (n,)."""
    model.eval()
    return model(tensor(head), tensor(next_box)).argmax(-1).numpy()


def _accuracy(model: ReactivePolicy, data: PolicySamples) -> float:
    """Share of samples whose argmax action is the label."""
    return float((policy_actions(model, data.head, data.next_box) == data.action).mean())


def eval_policy(
    model: ReactivePolicy,
    steps: PolicySamples,
    full: PolicySamples,
    adjacent: PolicySamples,
    offsets: PolicySamples,
    jitter: float,
    edge: float,
    seed: int,
) -> PolicyMetrics:
    """Accuracy on clean / jittered steps, steps plus pairs, and random off-corpus head/next pairs."""
    g = torch.Generator().manual_seed(seed)
    nx = tensor(steps.next_box)
    noisy = (nx + torch.randn(nx.shape, generator=g) * jitter_scale(nx, edge) * jitter).numpy()
    counts = np.bincount(full.action, minlength=model.action_space)
    return PolicyMetrics(
        accuracy=_accuracy(model, full),
        step_accuracy=_accuracy(model, steps),
        jittered_accuracy=float((policy_actions(model, steps.head, noisy) == steps.action).mean()),
        random_adjacent_accuracy=_accuracy(model, adjacent),
        random_offset_accuracy=_accuracy(model, offsets),
        majority_baseline=float(counts.max() / counts.sum()),
        n_test=len(full.action),
    )


@torch.no_grad()
def eval_classifier(model: TableClassifier, data: TableSamples) -> ClassifierMetrics:
    """Accuracy of P(on table) > 0.5 against the analytic labels."""
    model.eval()
    pred = (model.probability(tensor(data.boxes)) > 0.5).numpy()
    right = pred == data.labels
    return ClassifierMetrics(
        accuracy=float(right.mean()),
        corpus_accuracy=float(right[data.from_corpus].mean()),
        positive_share=float(data.labels.mean()),
        n_test=len(right),
    )


@torch.no_grad()
def eval_vae(
    model: VAE, scenes: list[np.ndarray], world: WorldConfig, per_scene: int, seed: int
) -> VAEMetrics:
    """Draw `per_scene` samples for each held-out scene; check table support and overlap analytically."""
    model.eval()
    g = torch.Generator().manual_seed(seed)
    samples = model.sample(len(scenes) * per_scene, generator=g).double().numpy()
    pos = positions_of_boxes(Camera(world.camera), samples, world.edge)
    on = analytic_on_table(pos, world)
    free = _free(samples, scenes, per_scene)
    e, rng = world.edge, np.random.default_rng(seed)
    lim = np.array([world.table_half_x, world.table_half_y]) - e / 2
    uniform = np.c_[rng.uniform(-lim, lim, (len(samples), 2)), np.full(len(samples), world.block_z)]
    uniform_free = _free(boxes_of_blocks(Camera(world.camera), uniform, e), scenes, per_scene)
    return VAEMetrics(
        share_on_table=float(on.mean()),
        share_free=float(free.mean()),
        share_free_on_table=float((on & free).mean()),
        uniform_share_free=float(uniform_free.mean()),
        n_samples=len(samples),
    )


def _free(boxes: np.ndarray, scenes: list[np.ndarray], per_scene: int) -> np.ndarray:
    """(n,) bool: box k overlaps none of the blocks of scene k // per_scene."""
    return np.concatenate(
        [~overlaps_any(boxes[i * per_scene : (i + 1) * per_scene], s) for i, s in enumerate(scenes)]
    )

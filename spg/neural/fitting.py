"""Fitting one module: normalisation from the training split, a seeded mini-batch loop, metrics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
from rich.progress import Progress, TaskID

from spg.neural.datasets import PolicySamples, TableSamples, Transitions
from spg.neural.models import VAE, ActionSimulator, ReactivePolicy, TableClassifier


@dataclass(frozen=True)
class FitConfig:
    """Optimisation of one module: epochs, batch size, peak learning rate (one-cycle), CPU threads.

    One thread by default: measured on the 2-core target, intra-op threading gains at most
    ~20% on the 512-wide VAE and slows every module 5-30x whenever another process holds a core.
    """

    epochs: int
    batch_size: int
    lr: float
    weight_decay: float = 0.0
    threads: int = 1


def tensor(a: np.ndarray, dtype: torch.dtype = torch.float32) -> torch.Tensor:
    """A numpy array as a CPU tensor."""
    return torch.as_tensor(np.ascontiguousarray(a), dtype=dtype)


def _set(buffer: torch.Tensor, value: np.ndarray) -> None:
    """Copy fitted normalisation statistics into a module buffer."""
    buffer.copy_(tensor(value))


def _std(a: np.ndarray) -> np.ndarray:
    """Per-column standard deviation, never zero."""
    return np.maximum(a.std(axis=0), 1e-6)


def fit(
    model: nn.Module,
    n: int,
    step_loss: Callable[[torch.Tensor], torch.Tensor],
    cfg: FitConfig,
    generator: torch.Generator,
    progress: Progress,
    task: TaskID,
) -> float:
    """Minimise `step_loss(batch_indices)` with Adam + cosine decay; returns the last epoch's mean loss."""
    torch.set_num_threads(max(1, cfg.threads))
    steps_per_epoch = max(1, n // cfg.batch_size)
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    sched = torch.optim.lr_scheduler.OneCycleLR(
        opt, max_lr=cfg.lr, total_steps=cfg.epochs * steps_per_epoch, pct_start=0.1, final_div_factor=100.0
    )
    progress.update(task, total=cfg.epochs * steps_per_epoch, completed=0)
    progress.start_task(task)
    model.train()
    last = float("nan")
    for _ in range(cfg.epochs):
        order = torch.randperm(n, generator=generator)
        total = 0.0
        for s in range(steps_per_epoch):
            loss = step_loss(order[s * cfg.batch_size : (s + 1) * cfg.batch_size])
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss.detach())
            progress.advance(task)
        last = total / steps_per_epoch
        progress.update(
            task, description=f"{progress.tasks[task].description.split(' ·')[0]} · loss {last:.4g}"
        )
    model.eval()
    return last


def fit_simulator(
    data: Transitions, hidden: int, cfg: FitConfig, gen: torch.Generator, progress: Progress, task: TaskID
) -> tuple[ActionSimulator, float]:
    """Train the action simulator on (box, direction) -> next box."""
    model = ActionSimulator(hidden)
    delta = data.next_boxes - data.boxes
    _set(model.box_mean, data.boxes.mean(0))
    _set(model.box_std, _std(data.boxes))
    _set(model.delta_scale, np.maximum(np.abs(delta).max(0) * 1.25, 1e-6))
    b, d = tensor(data.boxes), tensor(data.directions, torch.long)
    target = tensor(delta) / model.delta_scale

    def loss(idx: torch.Tensor) -> torch.Tensor:
        """Squared error of the normalised delta on one batch."""
        return F.mse_loss(model.normalised_delta(b[idx], d[idx]), target[idx])

    return model, fit(model, len(b), loss, cfg, gen, progress, task)


def jitter_scale(boxes: torch.Tensor, edge_depth: float) -> torch.Tensor:
    """Per-coordinate noise unit for boxes: width, height, width, height, one edge of depth."""
    w, h = boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1]
    return torch.stack([w, h, w, h, torch.full_like(w, edge_depth)], dim=1)


def fit_policy(
    data: PolicySamples,
    hidden: int,
    jitter: float,
    edge: float,
    cfg: FitConfig,
    gen: torch.Generator,
    progress: Progress,
    task: TaskID,
) -> tuple[ReactivePolicy, float]:
    """Train pi_neural with cross-entropy; the next expected box is jittered (settling noise)."""
    model = ReactivePolicy(hidden_size=hidden)
    _set(model.box_mean, data.head.mean(0))
    _set(model.box_std, _std(data.head))
    _set(model.diff_scale, _std(data.next_box - data.head))
    h, nx, a = tensor(data.head), tensor(data.next_box), tensor(data.action, torch.long)
    unit = jitter_scale(nx, edge) * jitter

    def loss(idx: torch.Tensor) -> torch.Tensor:
        """Cross-entropy on one batch with jittered next boxes."""
        noise = torch.randn(len(idx), 5, generator=gen) * unit[idx]
        return F.cross_entropy(model(h[idx], nx[idx] + noise), a[idx])

    return model, fit(model, len(h), loss, cfg, gen, progress, task)


def fit_classifier(
    data: TableSamples, cfg: FitConfig, gen: torch.Generator, progress: Progress, task: TaskID
) -> tuple[TableClassifier, float]:
    """Train the on-table classifier with class-balanced binary cross-entropy."""
    model = TableClassifier()
    _set(model.box_mean, data.boxes.mean(0))
    _set(model.box_std, _std(data.boxes))
    x, y = tensor(data.boxes), tensor(data.labels.astype(np.float32))
    pos_weight = torch.tensor(float((~data.labels).sum()) / max(1.0, float(data.labels.sum())))

    def loss(idx: torch.Tensor) -> torch.Tensor:
        """Weighted binary cross-entropy on one batch."""
        return F.binary_cross_entropy_with_logits(model(x[idx]), y[idx], pos_weight=pos_weight)

    return model, fit(model, len(x), loss, cfg, gen, progress, task)


def fit_vae(
    boxes: np.ndarray,
    latent: int,
    beta: float,
    cfg: FitConfig,
    gen: torch.Generator,
    progress: Progress,
    task: TaskID,
) -> tuple[VAE, float]:
    """Train the VAE: reconstruction (normalised squared error) + beta * KL."""
    model = VAE(5, latent)
    _set(model.box_mean, boxes.mean(0))
    _set(model.box_std, _std(boxes))
    x = tensor(boxes)
    xn = (x - model.box_mean) / model.box_std

    def loss(idx: torch.Tensor) -> torch.Tensor:
        """Negative ELBO (beta-weighted KL) on one batch."""
        recon, mu, logvar = model(x[idx])
        rec = ((recon - xn[idx]) ** 2).sum(1).mean()
        kl = (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp()).sum(1)).mean()
        return rec + beta * kl

    return model, fit(model, len(x), loss, cfg, gen, progress, task)

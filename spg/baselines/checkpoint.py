"""Baseline checkpoints: one versioned file (format, version, kind, vocabulary, configs, weights).

Written atomically (spg.core.files.atomic_target); every loading problem is a BaselineError
naming the file, so the CLI prints one line instead of a traceback.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch

from spg.baselines.discriminator import DiscriminatorConfig, StructureDiscriminator
from spg.baselines.model import ModelConfig, StructTransformer
from spg.baselines.registry import BASELINE_KINDS
from spg.core.errors import BadInputError
from spg.core.files import atomic_target

CHECKPOINT_FORMAT = "spg-baseline-checkpoint"
CHECKPOINT_VERSION = 2  # 2: + the SD+G discriminator; version 1 files load without one
READABLE_VERSIONS = (1, 2)


class BaselineError(BadInputError):
    """A baseline model file or its training data cannot be used (exit 2)."""


@dataclass(frozen=True, eq=False)
class NeuralBaseline:
    """A trained baseline: selector, denoiser, vocabulary, diffusion steps, and how it was trained."""

    kind: str
    vocab: tuple[str, ...]
    selector: StructTransformer
    denoiser: StructTransformer
    diffusion_steps: int
    training: dict[str, Any]
    path: Path | None = None
    objective: str = "diffusion"  # "diffusion": denoiser predicts noise; "diffusion-x0": the clean targets
    # (DDPM); "regression": the targets directly
    discriminator: StructureDiscriminator | None = None  # the learned SD+G check (None: not trained)


def save_baseline(model: NeuralBaseline, path: str | Path) -> Path:
    """Write the checkpoint atomically; returns its path."""
    payload = {
        "format": CHECKPOINT_FORMAT,
        "version": CHECKPOINT_VERSION,
        "kind": model.kind,
        "vocab": list(model.vocab),
        "diffusion_steps": model.diffusion_steps,
        "objective": model.objective,
        "selector_config": model.selector.config.to_dict(),
        "denoiser_config": model.denoiser.config.to_dict(),
        "selector": model.selector.state_dict(),
        "denoiser": model.denoiser.state_dict(),
        "training": dict(model.training),
        "discriminator_config": model.discriminator.config.to_dict() if model.discriminator else None,
        "discriminator": model.discriminator.state_dict() if model.discriminator else None,
    }
    path = Path(path)
    with atomic_target(path) as tmp:
        torch.save(payload, tmp)
    return path


def load_baseline(path: str | Path) -> NeuralBaseline:
    """Read a checkpoint written by save_baseline, or BaselineError naming the file and problem."""
    path = Path(path)
    if not path.is_file():
        raise BaselineError(f"{path}: no such baseline model (train one with `spg baseline train`)")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # noqa: BLE001 - torch raises many types for foreign files
        raise BaselineError(f"{path}: corrupt or unreadable baseline model ({type(exc).__name__})") from None
    if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT:
        raise BaselineError(
            f"{path}: field format: not an SPG baseline model (expected {CHECKPOINT_FORMAT!r})"
        )
    if payload.get("version") not in READABLE_VERSIONS:
        raise BaselineError(
            f"{path}: field version: {payload.get('version')!r}, this SPG reads versions "
            f"{', '.join(map(str, READABLE_VERSIONS))}; re-train with `spg baseline train`"
        )
    try:
        sel = StructTransformer(ModelConfig(**payload["selector_config"]))
        den = StructTransformer(ModelConfig(**payload["denoiser_config"]))
        sel.load_state_dict(payload["selector"])
        den.load_state_dict(payload["denoiser"])
        vocab = tuple(str(w) for w in payload["vocab"])
        steps = int(payload["diffusion_steps"])
        kind = str(payload["kind"])
        training = dict(payload.get("training") or {})
        objective = str(payload.get("objective", "diffusion"))
        disc = None
        if payload.get("discriminator") is not None:
            disc = StructureDiscriminator(DiscriminatorConfig(**payload["discriminator_config"]))
            disc.load_state_dict(payload["discriminator"])
            disc.eval()
    except Exception as exc:  # noqa: BLE001 - any mismatch is a bad file
        first = str(exc).splitlines()[0][:200] if str(exc) else ""
        raise BaselineError(
            f"{path}: weights do not fit the baseline ({type(exc).__name__}: {first})"
        ) from None
    if kind not in BASELINE_KINDS:
        raise BaselineError(
            f"{path}: field kind: unknown baseline kind {kind!r} (known: {', '.join(BASELINE_KINDS)})"
        )
    sel.eval()
    den.eval()
    return NeuralBaseline(kind, vocab, sel, den, steps, training, path, objective, disc)

"""Versioned checkpoints: one file per module (format, version, config, metrics, weights).

Written atomically (temp file + os.replace). Loading never leaks a raw traceback: every
problem (missing, corrupt, wrong format or version, mismatched weights) is a CheckpointError
naming the file and what is wrong, so callers can tell the user to re-run `spg pretrain`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, TypeVar

import torch
import torch.nn as nn

from spg.core.files import atomic_target
from spg.neural.corpus import world_from_dict
from spg.neural.models import VAE, ActionSimulator, ReactivePolicy, TableClassifier
from spg.world.config import WorldConfig

CHECKPOINT_FORMAT = "spg-neural-checkpoint"
CHECKPOINT_VERSION = 1
FILES: dict[str, str] = {
    "action_simulator": "action_simulator.pt",
    "reactive_policy": "reactive_policy.pt",
    "table_classifier": "table_classifier.pt",
    "vae": "vae.pt",
}
_BUILDERS: dict[str, type[nn.Module]] = {
    "action_simulator": ActionSimulator,
    "reactive_policy": ReactivePolicy,
    "table_classifier": TableClassifier,
    "vae": VAE,
}


class CheckpointError(RuntimeError):
    """A checkpoint cannot be used: the message names the file and the problem."""


@dataclass(frozen=True, eq=False)
class NeuralModules:
    """The four pre-trained modules (in eval mode), the world they were trained in, and their metrics."""

    action_simulator: ActionSimulator
    reactive_policy: ReactivePolicy
    table_classifier: TableClassifier
    vae: VAE
    world: WorldConfig
    metrics: dict[str, dict[str, Any]]
    directory: Path


def save_module(
    directory: str | Path,
    name: str,
    model: nn.Module,
    model_config: dict[str, Any],
    world: WorldConfig,
    metrics: dict[str, Any],
    training: dict[str, Any],
) -> Path:
    """Write one module's checkpoint atomically; returns its path."""
    if name not in FILES:
        raise ValueError(f"unknown module {name!r} (expected one of: {', '.join(FILES)})")
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / FILES[name]
    payload = {
        "format": CHECKPOINT_FORMAT,
        "version": CHECKPOINT_VERSION,
        "module": name,
        "config": dict(model_config),
        "world": asdict(world),
        "metrics": dict(metrics),
        "training": dict(training),
        "state_dict": model.state_dict(),
    }
    with atomic_target(path) as tmp:
        torch.save(payload, tmp)
    return path


def _read(path: Path, name: str) -> dict[str, Any]:
    """Read and validate one checkpoint's payload."""
    if not path.is_file():
        raise CheckpointError(f"{path}: checkpoint missing (run `spg pretrain` to create it)")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for truncated / foreign files
        raise CheckpointError(
            f"{path}: corrupt or unreadable checkpoint ({type(exc).__name__}); re-run `spg pretrain`"
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError(f"{path}: not an SPG neural checkpoint (expected format {CHECKPOINT_FORMAT!r})")
    if payload.get("version") != CHECKPOINT_VERSION:
        raise CheckpointError(
            f"{path}: checkpoint format version {payload.get('version')!r}, this SPG reads "
            f"version {CHECKPOINT_VERSION}; re-run `spg pretrain`"
        )
    if payload.get("module") != name:
        raise CheckpointError(f"{path}: holds module {payload.get('module')!r}, expected {name!r}")
    for key in ("config", "world", "metrics", "state_dict"):
        if not isinstance(payload.get(key), dict):
            raise CheckpointError(f"{path}: checkpoint lacks its {key!r} section")
    return payload


def load_module(path: str | Path, name: str) -> tuple[nn.Module, dict[str, Any]]:
    """One module (eval mode) and its payload, or CheckpointError."""
    path = Path(path)
    payload = _read(path, name)
    try:
        model = _BUILDERS[name](**payload["config"])
        model.load_state_dict(payload["state_dict"])
    except Exception as exc:
        raise CheckpointError(
            f"{path}: weights do not fit the {name} architecture ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0][:200]})"
        ) from None
    model.eval()
    return model, payload


def load_modules(directory: str | Path) -> NeuralModules:
    """All four modules from a pretrain output directory, or CheckpointError."""
    directory = Path(directory)
    if not directory.is_dir():
        raise CheckpointError(
            f"{directory}: checkpoint directory not found (run `spg pretrain` to create it)"
        )
    loaded = {name: load_module(directory / file, name) for name, file in FILES.items()}
    worlds = {repr(p["world"]) for _, p in loaded.values()}
    if len(worlds) != 1:
        raise CheckpointError(
            f"{directory}: checkpoints were trained in different worlds; re-run `spg pretrain`"
        )
    try:
        world = world_from_dict(next(iter(loaded.values()))[1]["world"])
    except Exception as exc:
        raise CheckpointError(
            f"{directory}: unreadable world configuration ({type(exc).__name__}: {exc})"
        ) from None
    return NeuralModules(
        world=world,
        directory=directory,
        metrics={name: dict(p["metrics"]) for name, (_, p) in loaded.items()},
        action_simulator=_expect(loaded["action_simulator"][0], ActionSimulator, directory),
        reactive_policy=_expect(loaded["reactive_policy"][0], ReactivePolicy, directory),
        table_classifier=_expect(loaded["table_classifier"][0], TableClassifier, directory),
        vae=_expect(loaded["vae"][0], VAE, directory),
    )


_T = TypeVar("_T", bound=nn.Module)


def _expect(model: nn.Module, cls: type[_T], directory: Path) -> _T:
    """The loaded module as the class its name promises, or CheckpointError."""
    if not isinstance(model, cls):
        raise CheckpointError(f"{directory}: expected a {cls.__name__}, got {type(model).__name__}")
    return model

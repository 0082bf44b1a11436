"""The stored baseline models `spg demo` loads: one checkpoint per learning dataset (I, II).

Training the baseline to its stopping rule takes ~20 min here (Dataset I's model: 5 800
denoiser steps to 0.056 edge per block on its training scenes); the demo has ~20 s per model beside
pre-training, which reaches ~0.6 edge. So the demo loads a checkpoint trained once, by the
commands in models/README.md, on exactly the learning demonstrations `spg demo --seed 0` writes
(`spg demos datasets --seed 0`): models/demo_models.json records, per dataset, the commands, the
seed, the configuration, the training record and a digest of the demonstrations it learned from.
The demo re-measures the fit on its own run's demonstrations and says whether they are the ones
the model learned from (same digest) or not (another seed: then it is the fit on unseen scenes).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from spg.baselines.checkpoint import BaselineError, NeuralBaseline, load_baseline
from spg.baselines.features import demo_example
from spg.core.files import atomic_target
from spg.ground.demonstration import Demonstration

MODELS_DIR = Path(__file__).resolve().parent / "models"
RECORD_NAME = "demo_models.json"
DATASETS: tuple[str, ...] = ("I", "II")


def checkpoint_name(dataset: str) -> str:
    """The stored checkpoint's file name of a learning dataset ("demo_I.pt")."""
    return f"demo_{dataset}.pt"


def demos_digest(demos: Sequence[Demonstration]) -> str:
    """A digest of what the baseline learns from (instruction, initial positions, targets of every
    demonstration; order-free), to tell whether a run's demonstrations are a model's training data."""
    parts = []
    for d in demos:
        e = demo_example(d)
        blob = json.dumps(
            [e.instruction, np.round(e.positions, 3).tolist(), np.round(e.targets, 3).tolist()],
            separators=(",", ":"),
        )
        parts.append(hashlib.sha256(blob.encode()).hexdigest())
    return hashlib.sha256("".join(sorted(parts)).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class StoredModel:
    """A stored demo checkpoint and its record (commands, seed, data digest, training summary)."""

    dataset: str
    model: NeuralBaseline
    record: dict[str, Any]

    def trained_on(self, demos: Sequence[Demonstration]) -> bool:
        """Whether `demos` are the demonstrations the model learned from (same digest)."""
        return bool(self.record.get("data_digest")) and self.record["data_digest"] == demos_digest(demos)


def load_record(directory: Path = MODELS_DIR) -> dict[str, Any]:
    """The record file (BaselineError naming the file and field when it is unusable)."""
    path = directory / RECORD_NAME
    if not path.is_file():
        raise BaselineError(f"{path}: no such record of the stored baseline models")
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as err:
        raise BaselineError(f"{path}: unreadable record ({type(err).__name__})") from None
    if not isinstance(data, dict) or not isinstance(data.get("models"), dict):
        raise BaselineError(f"{path}: field models: missing or not an object")
    return data


def load_stored(dataset: str, directory: Path = MODELS_DIR) -> StoredModel:
    """The stored checkpoint of a learning dataset and its record (BaselineError: missing or bad)."""
    record = load_record(directory)
    entry = record["models"].get(dataset)
    if not isinstance(entry, dict):
        raise BaselineError(f"{directory / RECORD_NAME}: field models.{dataset}: no stored model")
    model = load_baseline(directory / checkpoint_name(dataset))
    return StoredModel(dataset, model, entry)


def record_entry(
    model: NeuralBaseline, demos: Sequence[Demonstration], commands: Sequence[str]
) -> dict[str, Any]:
    """A dataset's record: the commands that made it, its seed and configuration, its data's digest
    and the numbers of its training record (data size, steps, time, stopping, fit)."""
    t = model.training
    config = dict(t.get("config") or {})
    return {
        "file": model.path.name if model.path else None,
        "commands": list(commands),
        "seed": config.get("seed"),
        "config": config,
        "data_digest": demos_digest(demos),
        "demonstrations": t.get("demonstrations"),
        "steps": t.get("steps"),
        "seconds": t.get("seconds"),
        "stopping": {
            n: [r.get("best_step"), r.get("stopped_by")] for n, r in (t.get("networks") or {}).items()
        },
        "fit": t.get("fit"),
        "discriminator": (t.get("discriminator") or {}).get("held_out_accuracy"),
    }


def write_record(entries: dict[str, dict[str, Any]], directory: Path = MODELS_DIR) -> Path:
    """Write (merge) the record file atomically; returns its path."""
    path = directory / RECORD_NAME
    data = load_record(directory) if path.is_file() else {"models": {}}
    data["models"].update(entries)
    with atomic_target(path) as tmp:
        Path(tmp).write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    return path

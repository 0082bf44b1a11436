"""Neural modules pre-trained on the twin-tower corpus (paper App. "Architecture for neural modules").

`pretrain(out_dir, PretrainConfig())` trains move_head's action simulator, the reactive policy
pi_neural, the on-table classifier and the place-random VAE; `load_modules(out_dir)` reads them
back (or raises CheckpointError); the adapters put them behind the planner's interfaces.
Importing this package does not import torch; the names below load lazily.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "CorpusConfig": "corpus",
    "CorpusError": "corpus",
    "TwinTowerCorpus": "corpus",
    "build_corpus": "corpus",
    "load_corpus": "corpus",
    "PretrainConfig": "train",
    "PretrainReport": "train",
    "pretrain": "train",
    "FitConfig": "fitting",
    "CheckpointError": "checkpoints",
    "NeuralModules": "checkpoints",
    "load_modules": "checkpoints",
    "AnalyticHeadMover": "adapters",
    "AnalyticOnTable": "adapters",
    "NeuralFreeSpaceSampler": "adapters",
    "NeuralHeadMover": "adapters",
    "NeuralOnTable": "adapters",
    "NeuralPolicy": "adapters",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    """Import the submodule that defines `name` on first use."""
    if name not in _EXPORTS:
        raise AttributeError(f"module 'spg.neural' has no attribute {name!r}")
    return getattr(importlib.import_module(f"spg.neural.{_EXPORTS[name]}"), name)

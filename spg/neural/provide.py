"""Neural modules for the planner: load the checkpoints, or retrain when they are missing or corrupt."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Callable

Log = Callable[[str], None]


def default_dir() -> Path:
    """Where checkpoints live: $SPG_NEURAL_DIR, else .spg/neural under the working folder."""
    return Path(os.environ.get("SPG_NEURAL_DIR", ".spg/neural"))


def ensure_modules(
    directory: Path | None = None, log: Log = print, config: Any = None, progress: bool = True
) -> Any:
    """Load the pre-trained modules; on a CheckpointError say why and pre-train them afresh."""
    from spg.neural.checkpoints import CheckpointError, load_modules
    from spg.neural.train import PretrainConfig, pretrain

    d = directory or default_dir()
    try:
        return load_modules(d)
    except CheckpointError as err:
        log(f"{err} -> pre-training the neural modules now")
    report = pretrain(d, config or PretrainConfig(), progress=progress)
    log(f"pre-trained in {report.total_seconds:.0f} s -> {d}")
    return load_modules(d)


def planner_parts(modules: Any) -> tuple[Any, Any]:
    """The neural move_head and pi_neural behind the planner's HeadMover / PrimitivePolicy interfaces."""
    from spg.neural.adapters import NeuralHeadMover, NeuralPolicy

    return NeuralHeadMover.from_modules(modules), NeuralPolicy.from_modules(modules)

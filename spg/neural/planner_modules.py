"""Neural modules for the planner: load the checkpoints, or retrain when they are missing or corrupt.

Registers the neural move_head and pi_neural as "neural" in the planner's part registries
(spg.plan.part_registry); importing this module does not import torch.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from spg.core.movers import HeadMover, PrimitivePolicy
from spg.plan.part_registry import HEAD_MOVERS, POLICIES, PartsContext

if TYPE_CHECKING:
    from spg.neural.checkpoints import NeuralModules
    from spg.neural.train import PretrainConfig

Log = Callable[[str], None]


def default_dir() -> Path:
    """Where checkpoints live: $SPG_NEURAL_DIR, else .spg/neural under the working folder."""
    return Path(os.environ.get("SPG_NEURAL_DIR", ".spg/neural"))


def ensure_modules(
    directory: Path | None = None,
    log: Log = print,
    config: PretrainConfig | None = None,
    progress: bool = True,
) -> NeuralModules:
    """Load the pre-trained modules; on a CheckpointError say why and pre-train them afresh.

    directory: the checkpoint folder (None: `default_dir()`). log: where to say so.
    config: the pre-training settings if training is needed (None: the defaults).
    """
    # torch is imported only here, when modules are wanted (the CLI starts without it)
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


def planner_parts(modules: NeuralModules) -> tuple[HeadMover, PrimitivePolicy]:
    """The neural move_head and pi_neural behind the planner's HeadMover / PrimitivePolicy interfaces."""
    from spg.neural.adapters import NeuralHeadMover, NeuralPolicy

    return NeuralHeadMover.from_modules(modules), NeuralPolicy.from_modules(modules)


@HEAD_MOVERS.register("neural")
def neural_mover(ctx: PartsContext) -> HeadMover:
    """move_head by the pre-trained action simulator."""
    return planner_parts(ensure_modules(ctx.neural_dir, log=ctx.log))[0]


@POLICIES.register("neural")
def neural_policy(ctx: PartsContext) -> PrimitivePolicy:
    """pi_neural, the pre-trained reactive policy."""
    return planner_parts(ensure_modules(ctx.neural_dir, log=ctx.log))[1]

"""The planner's pluggable parts by name: head movers (move_head) and primitive policies (pi).

Each registry holds factories `PartsContext -> part`. The analytic parts are registered here; the
neural ones by `spg.neural.planner_modules` (importing it does not import torch; the factories load the
checkpoints when called). The CLI picks its parts from these registries by name.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from spg.core.movers import AnalyticHeadMover, HeadMover, PrimitivePolicy
from spg.core.registry import Registry
from spg.plan.pruning import OraclePolicyStandIn
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

Log = Callable[[str], None]


@dataclass(frozen=True)
class PartsContext:
    """What a part's factory may need.

    world: the world the planner acts in (block edge in metres, camera).
    neural_dir: the folder of pre-trained checkpoints (None: the default, $SPG_NEURAL_DIR or .spg/neural).
    log: where a factory reports slow work (e.g. pre-training missing checkpoints).
    """

    world: WorldConfig = WorldConfig()
    neural_dir: Path | None = None
    log: Log = print


HeadMoverFactory = Callable[[PartsContext], HeadMover]
PolicyFactory = Callable[[PartsContext], PrimitivePolicy]

HEAD_MOVERS: Registry[HeadMoverFactory] = Registry("head mover")
POLICIES: Registry[PolicyFactory] = Registry("primitive policy")


@HEAD_MOVERS.register("analytic")
def analytic_mover(ctx: PartsContext) -> HeadMover:
    """move_head as one exact block edge."""
    return AnalyticHeadMover(ctx.world.edge)


@POLICIES.register("oracle-stand-in")
def oracle_policy(ctx: PartsContext) -> PrimitivePolicy:
    """The analytic stand-in for pi_neural (reads the same boxes, answers geometrically)."""
    return OraclePolicyStandIn(Camera(ctx.world.camera), ctx.world.edge)

"""Plan: MCTS over grounded actions (primitives and library macros) guided by a demonstration."""

from spg.core.movers import AnalyticHeadMover
from spg.plan.abstract_model import AbstractModel, ModelLimits, Outcome, State
from spg.plan.api import PlanConfig, PlanResult, plan_demonstration
from spg.plan.macros import MacroTable
from spg.plan.mcts import MCTS, VARIANTS, SearchConfig
from spg.plan.pruning import OraclePolicyStandIn
from spg.plan.targets import DemoTargets

__all__ = [
    "AbstractModel",
    "AnalyticHeadMover",
    "DemoTargets",
    "MCTS",
    "MacroTable",
    "ModelLimits",
    "OraclePolicyStandIn",
    "Outcome",
    "PlanConfig",
    "PlanResult",
    "SearchConfig",
    "State",
    "VARIANTS",
    "plan_demonstration",
]

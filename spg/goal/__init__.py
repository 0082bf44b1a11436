"""Goal-conditioned planning from the scene as it is (paper App. "Goal-conditioned Planning with
Learnt Concepts"): reuse the blocks that stand right, unstack and restack to replace a wrong one,
clear the cells the structure needs, leave everything else alone.

    goal = goal_from_call(concepts, "tower(3, filter('red', 'cube'))", edge)
    plan = plan_to_goal(scene_blocks, goal, GoalConfig())
    report = execute_plan(env, plan)        # env: a TabletopEnv reset to the scene
"""

from spg.goal.execute import ExecutedMove, ExecutionReport, check_goal, execute_plan
from spg.goal.free_cells import GROUNDINGS, AnalyticGrounding, Grounding, NeuralGrounding, make_grounding
from spg.goal.from_program import goal_from_call
from spg.goal.planner import plan_to_goal
from spg.goal.search import HEURISTICS
from spg.goal.types import Goal, GoalConfig, GoalPlan, PlannedMove, Relation, Slot

__all__ = [
    "GROUNDINGS",
    "HEURISTICS",
    "AnalyticGrounding",
    "ExecutedMove",
    "ExecutionReport",
    "Goal",
    "GoalConfig",
    "GoalPlan",
    "Grounding",
    "NeuralGrounding",
    "PlannedMove",
    "Relation",
    "Slot",
    "check_goal",
    "execute_plan",
    "goal_from_call",
    "make_grounding",
    "plan_to_goal",
]

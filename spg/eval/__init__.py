"""Evaluation (measurement only): the paper's test tasks, metrics, Tables 1-4 side by side, results,
cost curves. The report that shows them is spg.pipeline's."""

from spg.eval.evaluate import evaluate
from spg.eval.metrics import MeanSE, StateScore, mean_se, relative_decrease, score_state
from spg.eval.reference import paper_library
from spg.eval.results import ConceptAccuracy, EvalConfig, EvalReport, GroupSummary, TaskRecord
from spg.eval.scoring import EvalError, physics_available, run_task
from spg.eval.tables import PaperTable, markdown_table, paper_tables, rich_table, tables_json
from spg.eval.tasks import EvalTask, all_tasks, dataset_tasks

__all__ = [
    "ConceptAccuracy",
    "EvalConfig",
    "EvalError",
    "EvalReport",
    "EvalTask",
    "GroupSummary",
    "MeanSE",
    "PaperTable",
    "StateScore",
    "TaskRecord",
    "all_tasks",
    "dataset_tasks",
    "evaluate",
    "markdown_table",
    "mean_se",
    "paper_library",
    "paper_tables",
    "physics_available",
    "relative_decrease",
    "rich_table",
    "run_task",
    "score_state",
    "tables_json",
]

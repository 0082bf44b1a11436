"""The evaluation's worker side: picklable jobs, each process's simulator, neural move_head and
grounding network (made once per process), the jobs' entry points and their order.

`spg.eval.evaluate` schedules these jobs on a runner (spg.parallel); each job scores with
`spg.eval.scoring`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import spg.neural.planner_modules  # noqa: F401  (registers the neural head mover)
from spg.concepts import paper_concepts
from spg.core.movers import HeadMover
from spg.eval.results import ConceptAccuracy, EvalConfig, TaskRecord
from spg.eval.scoring import Concepts, Setting, concept_accuracy, physics_available, run_task_settings
from spg.eval.tasks import (
    EvalTask,
)
from spg.lang.interpreter import Selector
from spg.library import Library
from spg.plan.part_registry import HEAD_MOVERS, PartsContext
from spg.robot.registry import make_robot
from spg.world.tabletop import TabletopEnv

if TYPE_CHECKING:
    from spg.perception.grounding_net import Grounder


def _open_env(config: EvalConfig) -> TabletopEnv | None:
    """A TabletopEnv reused by every physics episode, or None when physics is off/unavailable."""
    if not config.physics or not physics_available():
        return None
    return TabletopEnv(config.world, placer=make_robot(config.robot).placer)


@dataclass(frozen=True)
class TaskJob:
    """One test task with what it needs, sent to a worker (picklable): scored under each config."""

    task: EvalTask
    learned: Library
    configs: tuple[EvalConfig, ...]


@dataclass(frozen=True)
class AccuracyJob:
    """One program-accuracy check, sent to a worker (picklable)."""

    dataset: str
    paper_concept: str
    learned: Library
    config: EvalConfig


# This process's simulator and neural move_head (one PyBullet client per process), under "env"/"mover".
_WORKER_ENV: dict[str, TabletopEnv | None] = {}
_WORKER_MOVER: dict[str, HeadMover | None] = {}
_WORKER_GROUNDER: dict[str, Grounder] = {}
_GOLD: dict[str, Concepts] = {}


def _gold() -> Concepts:
    """The paper's programs, parsed once per process (every task of a worker reads the same)."""
    if "paper" not in _GOLD:
        _GOLD["paper"] = paper_concepts()
    return _GOLD["paper"]


def _worker_env(configs: Sequence[EvalConfig]) -> TabletopEnv | None:
    """This process's simulator (one PyBullet client per process, opened on first use), with the
    neural move_head and the grounding network when one of the configs executes with them."""
    if "env" not in _WORKER_ENV:
        env = _WORKER_ENV["env"] = _open_env(configs[0])
        neural = any(c.neural_execution for c in configs)
        _WORKER_MOVER["mover"] = _neural_mover() if neural and env is not None else None
        grounded = [c for c in configs if c.perception]
        if grounded and env is not None:
            _WORKER_GROUNDER["grounder"] = _load_grounder(Path(grounded[0].grounding_dir))
    return _WORKER_ENV["env"]


def _load_grounder(directory: Path) -> Grounder:
    """The visual grounding network of `directory`.

    spg.perception (and torch, 2 s of every worker's start-up) is imported only here, when an
    evaluation grounds its programs on images.
    """
    from spg.perception.models import DEFAULT_GROUNDER, GROUNDERS

    return GROUNDERS.get(DEFAULT_GROUNDER).load(directory)


def _grounded_selectors(grounder: Grounder) -> Callable[[TabletopEnv], Selector]:
    """The learned programs' `filter`, grounded by `grounder` on each environment's images."""
    from spg.perception.selector import GroundedSelector

    return lambda env: GroundedSelector(env, grounder)


def close_worker_env() -> None:
    """Close this process's simulator (the in-process run closes it at the end)."""
    env = _WORKER_ENV.pop("env", None)
    _WORKER_MOVER.pop("mover", None)
    _WORKER_GROUNDER.pop("grounder", None)
    if env is not None:
        env.close()


def run_task_job(job: TaskJob) -> list[TaskRecord]:
    """A worker's entry point for one test task, one record per config (randomness: the task's seed)."""
    env = _worker_env(job.configs)
    mover = _WORKER_MOVER.get("mover")
    grounder = _WORKER_GROUNDER.get("grounder")
    selector_for = None if grounder is None else _grounded_selectors(grounder)
    settings = [
        Setting(c, mover if c.neural_execution else None, selector_for if c.perception else None)
        for c in job.configs
    ]
    return run_task_settings(job.task, job.learned.concepts(), _gold(), settings, env)


def run_eval_job(job: AccuracyJob | TaskJob) -> ConceptAccuracy | list[TaskRecord]:
    """A worker's entry point for either kind of evaluation job."""
    return run_accuracy_job(job) if isinstance(job, AccuracyJob) else run_task_job(job)


def run_accuracy_job(job: AccuracyJob) -> ConceptAccuracy:
    """A worker's entry point for one program-accuracy check."""
    return concept_accuracy(job.dataset, job.paper_concept, job.learned, _gold(), job.config)


def job_cost(job: AccuracyJob | TaskJob) -> tuple[int, int]:
    """A job's expected cost, for ordering only: its largest size, complex concepts first.

    A task's physics time grows with its blocks (a pyramid or arch bridge of size 10 takes
    seconds, a tower of 3 a tenth of that); a program-accuracy check is a few lattice runs.
    """
    if isinstance(job, AccuracyJob):
        return (0, 0)
    return (max(job.task.task.sizes), int(job.task.kind == "complex"))


def longest_first(jobs: list[AccuracyJob | TaskJob]) -> list[int]:
    """Job indices, the most expensive first (stable): workers finish together, no long tail."""
    return sorted(range(len(jobs)), key=lambda i: job_cost(jobs[i]), reverse=True)


def _neural_mover() -> HeadMover:
    """The pre-trained neural move_head (trained first if no checkpoint exists)."""
    return HEAD_MOVERS.get("neural")(PartsContext(log=lambda m: None))

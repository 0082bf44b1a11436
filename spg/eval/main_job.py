"""The main job (`spg demo`): data -> curriculum I and II -> evaluation -> pictures -> report."""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Callable

from spg.concepts import CURRICULUM
from spg.demos.datasets import write_datasets
from spg.eval.evaluate import evaluate
from spg.eval.pictures import concept_pictures
from spg.eval.report import ExtraSection, write_report
from spg.eval.results import EvalConfig, EvalReport, MeasuredBaseline
from spg.eval.tables import paper_tables, tables_json
from spg.library.curriculum import ConceptRecord, CurriculumConfig, CurriculumReport, run_curriculum
from spg.library.store import load_library
from spg.neural.checkpoints import FILES as CHECKPOINT_FILES
from spg.neural.provide import default_dir, ensure_modules, planner_parts
from spg.parallel import ParallelConfig, default_workers, in_background, warm_up

Log = Callable[[str], None]
# The modules of the demo's process pools' tasks (data, evaluation, sweep, corpus), imported once in
# the fork server its workers are forked from.
POOL_MODULES = (
    "spg.eval.main_job",
    "spg.demos.datasets",
    "spg.eval.evaluate",
    "spg.eval.mcts_variants",
    "spg.neural.checkpoints",  # torch, for the neural move_head the workers load
)


@dataclass(frozen=True)
class DemoConfig:
    """What the main job runs; defaults reproduce the paper's setting on this machine."""

    seed: int = 0
    images: bool = True
    physics_eval: bool = True
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    picture_sizes: tuple[int, int] = (4, 8)
    neural: bool = True
    neural_dir: Path | None = None
    extra_sections: tuple[Callable[[Path, Log], ExtraSection | None], ...] = ()
    parallel: ParallelConfig = field(default_factory=lambda: ParallelConfig(workers=default_workers()))
    # measured baseline rows for Tables 1-4 (and report notes), from the run folder's data
    baselines: Callable[[Path, Log], tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]] | None = None


@dataclass(frozen=True)
class LearningData:
    """The learning demonstrations of Datasets I and II to write (picklable, for a worker).

    out_dir: the run's data folder. seed: the base seed. images: render RGB-D keyframes.
    parallel: where the (dataset, concept) jobs run.
    """

    out_dir: Path
    seed: int
    images: bool
    parallel: ParallelConfig
    progress: bool = True


def write_learning_data(job: LearningData) -> None:
    """Write Datasets I and II's learning demonstrations (physics, settled keyframes)."""
    write_datasets(
        job.out_dir, job.seed, ("I", "II"), render=job.images, parallel=job.parallel, progress=job.progress
    )


def checkpoints_present(directory: Path) -> bool:
    """Whether every neural module's checkpoint file is there (a corrupt one is found on loading)."""
    return all((directory / name).is_file() for name in CHECKPOINT_FILES.values())


def new_run_dir(root: Path = Path("runs")) -> Path:
    """runs/<timestamp>/ (a suffix keeps two runs in the same second apart)."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    run = root / stamp
    k = 1
    while run.exists():
        run = root / f"{stamp}-{k}"
        k += 1
    run.mkdir(parents=True)
    return run


def run_main_job(
    run_dir: Path,
    config: DemoConfig = DemoConfig(),
    log: Log = print,
    on_step: Callable[[ConceptRecord, int, int], None] | None = None,
) -> Path:
    """Run everything end to end into run_dir; return the report's path."""

    timings: dict[str, float] = {}
    extras: list[ExtraSection] = []
    curriculum = config.curriculum

    def took(what: str, since: float) -> None:
        """Record a step's wall time for the report's Timings table, and say it in the log."""
        seconds = timings[f"{what}, s"] = time.perf_counter() - since
        log(f"  {what}: {seconds:.1f} s")

    processes = config.parallel.workers > 1 and config.parallel.backend == "processes"
    if processes:
        # The fork server imports torch, PyBullet and spg while the neural modules load; every
        # pool below (data, evaluations, sweeps) then forks its workers from it in milliseconds.
        warm_up(POOL_MODULES)
    data = run_dir / "data"
    job = LearningData(data, config.seed, config.images, config.parallel)
    background = None
    if config.neural and processes and not checkpoints_present(config.neural_dir or default_dir()):
        # Pre-training trains on one thread: the learning demonstrations are generated meanwhile
        # in one other process (the same files: every demonstration's seed is its own).
        log("generating the learning demonstrations of Datasets I and II in the background")
        background = in_background(
            write_learning_data, dataclasses.replace(job, parallel=ParallelConfig(), progress=False)
        )
    t = time.perf_counter()
    if config.neural:
        try:
            curriculum, neural_section = _with_neural(curriculum, config.neural_dir, log)
        except BaseException:
            if background is not None:
                background.stop()
            raise
        extras.append(neural_section)
        took("neural modules (load, or pre-train when missing)", t)
    t = time.perf_counter()
    if background is not None:
        background.result()
        took("data generation: waited for after pre-training (it ran alongside)", t)
    else:
        log("generating the learning demonstrations of Datasets I and II (physics, settled keyframes)")
        write_learning_data(job)
        took("data generation (Datasets I and II learning demos)", t)

    reports: dict[str, CurriculumReport] = {}
    libs = {}
    for ds in ("I", "II"):
        t = time.perf_counter()
        log(f"learning the curriculum of Dataset {ds} from primitives only")
        path = run_dir / f"library_{ds}.json"
        reports[ds] = run_curriculum(data, ds, path, curriculum, on_step)
        took(f"curriculum Dataset {ds} (15 concepts)", t)
        libs[ds] = load_library(path)
    libs["III"] = libs["I"]

    t = time.perf_counter()
    log("evaluating on the test tasks of Datasets I, II, III")
    report = evaluate(
        libs,
        ("I", "II", "III"),
        EvalConfig(physics=config.physics_eval, fast_path=False),
        parallel=config.parallel,
    )
    took("evaluation (I, II, III)", t)
    if config.baselines is not None:
        t = time.perf_counter()
        rows, notes = config.baselines(run_dir, log)
        report = dataclasses.replace(report, baselines=rows, notes=(*report.notes, *notes))
        took("baselines SD, SD+G (train small models, evaluate)", t)
    if config.neural:
        t = time.perf_counter()
        log("evaluating again, the learned programs executing with the neural move_head")
        neural_report = evaluate(
            libs,
            ("I", "II", "III"),
            EvalConfig(physics=config.physics_eval, fast_path=False, neural_execution=True),
            parallel=config.parallel,
        )
        took("evaluation with neural move_head execution (I, II, III)", t)
        extras.append(_tables_section(neural_report))

    t = time.perf_counter()
    log("rendering each learned concept at an in-distribution and an out-of-distribution size")
    names = [n for n in CURRICULUM if n in libs["I"].names]
    pictures = concept_pictures(libs["I"].concepts(), names, run_dir / "pictures", sizes=config.picture_sizes)
    took("pictures", t)

    for make in config.extra_sections:
        t = time.perf_counter()
        section = make(run_dir, log)
        took(f"report section: {section.title if section is not None else make.__name__}", t)
        if section is not None:
            extras.append(section)
    records = [r for ds in ("I", "II") for r in reports[ds].records]
    return write_report(
        run_dir,
        eval_report=report,
        library={"I": libs["I"], "II": libs["II"]},
        curriculum_records=records,
        timings=timings,
        pictures=pictures,
        extra_sections=extras,
    )


def _with_neural(
    curriculum: CurriculumConfig, directory: Path | None, log: Log
) -> tuple[CurriculumConfig, ExtraSection]:
    """The curriculum config with the neural move_head and pi_neural, and a report section on them."""

    log("loading the neural modules (pre-training them if no checkpoint exists)")
    modules = ensure_modules(directory, log=log)
    mover, policy = planner_parts(modules)
    plan = dataclasses.replace(curriculum.learn.plan, head_mover=mover, policy=policy)
    learn = dataclasses.replace(curriculum.learn, plan=plan)
    lines = [
        "Pre-trained on the twin-towers corpus; held-out numbers against the analytic ground truth.",
        "The curriculum searched its plans with this neural move_head and pi_neural pruning.",
        "",
    ]
    for module, metrics in modules.metrics.items():
        nums = ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in metrics.items())
        lines.append(f"{module}: {nums}")
    section = ExtraSection(
        "Neural modules", "\n".join(lines), data=json.loads(json.dumps(modules.metrics)), preformatted=True
    )
    return dataclasses.replace(curriculum, learn=learn), section


def _tables_section(report: EvalReport) -> ExtraSection:
    """The paper's tables for an evaluation in which learned programs ran with the neural move_head."""
    text = (
        "The same test tasks, with every learned program executed through the pre-trained neural "
        "move_head (the paper's inference setting; gold programs stay analytic). Its small errors in "
        "head position make the IoU fall below 1."
    )
    return ExtraSection(
        "Evaluation with the neural move_head at execution",
        text,
        data=tables_json(report),
        tables=tuple(paper_tables(report)),
    )

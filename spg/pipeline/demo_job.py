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
from spg.eval.evaluate import evaluate_settings
from spg.eval.llm_rows import with_llm_rows
from spg.eval.results import EvalConfig, EvalReport
from spg.eval.tables import paper_tables, tables_json
from spg.library.curriculum import ConceptRecord, CurriculumConfig, CurriculumReport
from spg.library.store import load_library
from spg.neural.checkpoints import FILES as CHECKPOINT_FILES
from spg.neural.planner_modules import default_dir, ensure_modules, planner_parts
from spg.parallel import ParallelConfig, default_workers, in_background, run_all, warm_up
from spg.pipeline.jobs import (
    BASELINES_STEP,
    AlongsideJob,
    AlongsideResult,
    Baselines,
    CurriculumJob,
    LearningData,
    Log,
    Section,
    learn_curriculum,
    run_alongside,
    section_name,
    write_learning_data,
)
from spg.pipeline.pictures import concept_pictures
from spg.pipeline.report import ExtraSection, write_report

# The modules of the demo's process pools' tasks (data, evaluation, sweep, corpus), imported once in
# the fork server its workers are forked from.
POOL_MODULES = (
    "spg.pipeline.demo_job",
    "spg.pipeline.jobs",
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
    extra_sections: tuple[Section, ...] = ()
    parallel: ParallelConfig = field(default_factory=lambda: ParallelConfig(workers=default_workers()))
    # measured baseline rows for Tables 1-4 (and report notes), from the run folder's data only
    baselines: Baselines | None = None
    # Those of extra_sections that read neither the neural modules nor the learned libraries (only
    # the run folder and their own scenes): while the neural modules pre-train on one core, they
    # and the baselines run on the other, after the learning demonstrations (picklable makers).
    alongside: tuple[Section, ...] = ()

    def __post_init__(self) -> None:
        stray = [getattr(m, "__name__", repr(m)) for m in self.alongside if m not in self.extra_sections]
        if stray:
            raise ValueError(f"alongside sections must also be in extra_sections: {', '.join(stray)}")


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
    stop_file = run_dir / ".pre-trained"
    if config.neural and processes and not checkpoints_present(config.neural_dir or default_dir()):
        # Pre-training trains on one thread: the learning demonstrations, then the baselines and
        # the sections that need neither the neural modules nor the libraries, are made meanwhile
        # in one other process (the same files: every demonstration's seed is its own).
        log(
            "generating the learning demonstrations of Datasets I and II in the background, then "
            f"the baselines and {len(config.alongside)} report sections"
        )
        background = in_background(
            run_alongside,
            AlongsideJob(
                dataclasses.replace(job, parallel=ParallelConfig(), progress=False),
                run_dir,
                config.baselines,
                config.alongside,
                stop_file,
            ),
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
    alongside: AlongsideResult | None = None
    if background is not None:
        t = time.perf_counter()
        stop_file.touch()  # the other process starts nothing new; what it has not begun runs here
        try:
            alongside = background.result()
        finally:
            stop_file.unlink(missing_ok=True)
        took("waited for the work alongside pre-training", t)
        for line in alongside.log:
            log(f"  (alongside) {line}")
        for what, seconds in alongside.seconds:
            timings[f"{what} (alongside pre-training), s"] = seconds
            log(f"  {what} (alongside pre-training): {seconds:.1f} s")
    else:
        t = time.perf_counter()
        log("generating the learning demonstrations of Datasets I and II (physics, settled keyframes)")
        write_learning_data(job)
        took("data generation (Datasets I and II learning demos)", t)

    t = time.perf_counter()
    log("learning the curricula of Datasets I and II from primitives only, one process each")
    jobs = [CurriculumJob(data, ds, run_dir / f"library_{ds}.json", curriculum) for ds in ("I", "II")]
    reports: dict[str, CurriculumReport] = {}
    for ds, rep in zip(("I", "II"), run_all(learn_curriculum, jobs, config.parallel)):
        reports[ds] = rep
        log(f"  Dataset {ds}: {sum(r.ok for r in rep.records)}/{len(rep.records)} concepts learned")
        if on_step is not None:
            for i, rec in enumerate(rep.records, 1):
                on_step(rec, i, len(rep.records))
    took("curricula of Datasets I and II (15 concepts each)", t)
    libs = {ds: load_library(job.library_path) for ds, job in zip(("I", "II"), jobs)}
    libs["III"] = libs["I"]

    t = time.perf_counter()
    analytic = EvalConfig(physics=config.physics_eval, fast_path=False)
    settings = [analytic]
    if config.neural:
        settings.append(dataclasses.replace(analytic, neural_execution=True))
    log(
        "evaluating on the test tasks of Datasets I, II, III"
        + (", the learned programs executing analytic and with the neural move_head" if config.neural else "")
    )
    # One pass: each task's layout and gold runs serve both settings.
    report, *neural_report = evaluate_settings(libs, ("I", "II", "III"), settings, parallel=config.parallel)
    took("evaluation (I, II, III)" + (", analytic and neural move_head" if config.neural else ""), t)
    if neural_report:
        extras.append(_tables_section(neural_report[0]))
    if alongside is not None and alongside.baselines is not None:
        rows, notes = alongside.baselines
        report = dataclasses.replace(report, baselines=rows, notes=(*report.notes, *notes))
    elif config.baselines is not None:
        t = time.perf_counter()
        rows, notes = config.baselines(run_dir, log)
        report = dataclasses.replace(report, baselines=rows, notes=(*report.notes, *notes))
        took(BASELINES_STEP, t)
    report = with_llm_rows(report)  # the LLM rows measured by benchmarks/bench_llm.py, when committed

    t = time.perf_counter()
    log("rendering each learned concept at an in-distribution and an out-of-distribution size")
    names = [n for n in CURRICULUM if n in libs["I"].names]
    pictures = concept_pictures(libs["I"].concepts(), names, run_dir / "pictures", sizes=config.picture_sizes)
    took("pictures", t)

    made = dict(zip(config.alongside, alongside.sections)) if alongside is not None else {}
    for make in config.extra_sections:
        if make in made:
            section = made[make]
        else:
            t = time.perf_counter()
            section = make(run_dir, log)
            took(f"report section: {section_name(section, make)}", t)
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
